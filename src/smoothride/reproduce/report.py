"""``smoothride reproduce``: run the sections, write index.html, PNGs, CSVs and summary.json."""

from __future__ import annotations

import csv
import functools
import json
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

from smoothride.errors import ParameterError
from smoothride.report.reproduce import write_index
from smoothride.report.text import strict
from smoothride.reproduce import appendices, chapter2, chapter3
from smoothride.reproduce.base import Claim, Section

#: every section in report order: key -> function(quick) -> Section
SECTIONS: dict[str, Callable[[bool], Section]] = {
    "fig5_6": chapter2.figures_5_6,
    "fig7_8": chapter2.figures_7_8,
    "fig9": chapter2.figure_9,
    "fig10": chapter2.figure_10,
    "fig28": chapter2.figure_28,
    "fig30_31": chapter3.half_car,
    "table1_2": chapter3.tables_1_2,
    "table4": chapter3.table_4,
    "fig13_14": chapter3.figures_13_14,
    "eq2_14": chapter3.eq_2_14_accuracy,
    "chapter1": appendices.comfort_indices,
    "appendixA": appendices.jerk_meter_section,
    "appendixB": appendices.comfort_cams,
}


def select(only: str | None) -> list[str]:
    """Section keys from the comma list ``only`` (``--only``; all when ``None``).

    Parameters
    ----------
    only : str or None
        Comma-separated section keys.

    Returns
    -------
    list of str
        The keys as given; every section's, in the report's order, when ``only`` is empty.

    Raises
    ------
    ParameterError
        When a key names no section.
    """
    if not only:
        return list(SECTIONS)
    keys = [k.strip() for k in only.split(",") if k.strip()]
    unknown = [k for k in keys if k not in SECTIONS]
    if unknown:
        raise ParameterError(f"only: unknown section {unknown[0]!r}; choose from {', '.join(SECTIONS)}",
                             parameter="only")
    return keys


def _files(entry: dict) -> list[str]:
    """The file names a summary entry lists (its PNGs and CSVs)."""
    return [*entry.get("figures", []), *entry.get("tables", [])]


def _earlier_sections(out: Path) -> dict:
    """The sections an earlier run wrote into ``out`` (its summary.json), ``{}`` if none or unreadable.

    Only files a summary lists are ever removed or reused: a user's own files in the folder are left alone.
    """
    try:
        sections = json.loads((out / "summary.json").read_text()).get("sections", {})
    except (OSError, ValueError, AttributeError):
        return {}
    return {k: v for k, v in sections.items() if isinstance(v, dict) and (k in SECTIONS or k == "design_study")}


def _section_from_files(out: Path, key: str, entry: dict) -> Section:
    """A section of an earlier run, rebuilt from its summary entry and the files it wrote (missing ones skipped)."""
    figures = {n: (out / n).read_bytes() for n in entry.get("figures", []) if (out / n).is_file()}
    tables = {}
    for name in entry.get("tables", []):
        if (out / name).is_file():
            with (out / name).open(newline="") as fh:
                rows = list(csv.reader(fh))
            if rows:
                tables[name] = (rows[0], rows[1:])
    claims = [Claim.from_dict(c) for c in entry.get("claims", []) if isinstance(c, dict)]
    return Section(key=key, title=entry.get("title", key), claim=entry.get("claim", ""),
                   findings=list(entry.get("findings", [])), numbers=entry.get("numbers", {}), figures=figures,
                   tables=tables, claims=claims, captions=dict(entry.get("captions", {})),
                   convention=entry.get("convention", ""))


def _write_section(out: Path, sec: Section) -> None:
    for name, data in sec.figures.items():
        (out / name).write_bytes(data)
    for name, (header, rows) in sec.tables.items():
        with (out / name).open("w", newline="") as fh:
            w = csv.writer(fh)
            w.writerow(header)
            w.writerows(rows)


def summary_entry(sec: Section, seconds: float) -> dict:
    """The summary.json entry of one section.

    Parameters
    ----------
    sec : Section
        A reproduced section.
    seconds : float
        How long it took [s].

    Returns
    -------
    dict
        Its title, claim, verdict (derived from its claims), claims (each: ``claim``, ``thesis``,
        ``ours``, ``unit``, ``tolerance`` with its rule, accepted interval and origin, ``holds``),
        convention, findings, numbers, the names of its figures and tables, their captions, and its
        run time [s].
    """
    return {"title": sec.title, "claim": sec.claim, "verdict": sec.verdict,
            "claims": strict([c.as_dict() for c in sec.claims]), "convention": sec.convention,
            "findings": sec.findings, "numbers": strict(sec.numbers), "figures": list(sec.figures),
            "captions": dict(sec.captions), "tables": list(sec.tables), "seconds": round(seconds, 2)}


def reproduce(out: Path, keys: list[str], quick: bool = False, progress=None, study: Path | None = None) -> dict:
    """Run the sections ``keys`` and write the report into ``out``; returns the summary.

    With ``study`` (a folder written by ``smoothride thesis-study --out``)
    holding ``report.json``, a section on the redone design study is added.

    Each section's PNGs and CSVs are written as soon as it finishes, and summary.json is
    rewritten after each, so an interrupted run keeps what it had done.

    Parameters
    ----------
    out : Path
        The report's folder.
    keys : list of str
        The sections to run (:func:`select`).
    quick : bool
        Coarser grids, for a fast check.
    progress : callable or None
        Called with each section's key before it runs.
    study : Path or None
        A folder of the redone design study, for its section.

    Returns
    -------
    dict
        The summary (as summary.json): each section's entry and the count of each verdict.
    """
    out.mkdir(parents=True, exist_ok=True)
    earlier = _earlier_sections(out)
    summary: dict[str, Any] = {"quick": quick, "sections": dict(earlier)}
    done: dict[str, Section] = {}
    jobs: list[tuple[str, Callable[[], Section]]] = [(key, functools.partial(SECTIONS[key], quick)) for key in keys]
    if study is not None and (Path(study) / "report.json").exists():
        jobs.append(("design_study", lambda: appendices.design_study_section(study)))
    for key, job in jobs:
        start = time.perf_counter()
        sec = job()
        _write_section(out, sec)
        entry = dict(summary_entry(sec, time.perf_counter() - start), quick=quick)
        for name in set(_files(earlier.get(key, {}))) - set(_files(entry)):
            (out / name).unlink(missing_ok=True)  # the section's own earlier file that no longer belongs
        summary["sections"][key] = entry
        (out / "summary.json").write_text(json.dumps(summary, indent=2))
        done[key] = sec
        if progress is not None:
            progress(key)
    order = [*SECTIONS, "design_study"]
    present = [done[k] if k in done else _section_from_files(out, k, summary["sections"][k])
               for k in order if k in summary["sections"]]
    counts: dict[str, int] = {}
    for sec in present:
        counts[sec.verdict] = counts.get(sec.verdict, 0) + 1
    summary["verdicts"] = counts
    (out / "summary.json").write_text(json.dumps(summary, indent=2))
    write_index(out / "index.html", present)
    return summary
