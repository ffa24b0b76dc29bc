"""``smoothride simulate``: the summaries of several runs as a text table and as the documented JSON."""

from __future__ import annotations

import math
from dataclasses import asdict
from pathlib import Path

from smoothride.report.text import strict, text_table
from smoothride.response import Response, Summary
from smoothride.units import shown


def summary_table(responses: dict[str, Response], units: str) -> str:
    """One row per :class:`Summary` field, one column per run.

    Parameters
    ----------
    responses : dict of str to Response
        The runs, by name.
    units : {"si", "ips"}
        Units of the values.

    Returns
    -------
    str
        The aligned table.
    """
    summaries = [r.summary() for r in responses.values()]
    rows = []
    for field, unit in Summary.UNITS.items():
        cells, shown_unit = [], unit
        for s in summaries:
            v, shown_unit = shown(getattr(s, field), unit, units)
            cells.append(str(v) if isinstance(v, bool) else ("-" if math.isnan(v) else f"{v:.4g}"))
        rows.append([f"{field} [{shown_unit}]" if shown_unit else field, *cells])
    return text_table(["", *responses], rows, align="right")


def summary_text(responses: dict[str, Response], road, duration: float, units: str) -> str:
    """The printed result of ``smoothride simulate``: a header line, the table, a lift-off note.

    Parameters
    ----------
    responses : dict of str to Response
        The runs, by name.
    road : road
        The input they ran on.
    duration : float
        The simulated time [s].
    units : {"si", "ips"}
        Units of the values.

    Returns
    -------
    str
        The text.
    """
    first = next(iter(responses.values()))
    jerk = ", finite-difference jerk" if first.info.get("jerk") == "finite difference" else ""
    lines = [f"{type(road).__name__} input, {duration:g} s, solver {first.info['solver']}{jerk}",
             summary_table(responses, units)]
    if any(r.liftoff for r in responses.values()):
        lines.append("note: the wheel left the road (liftoff = True)")
    return "\n".join(lines)


def write_histories(responses: dict[str, Response], csv_path=None, plot_path=None) -> None:
    """Write the time histories to CSV (one file per run when several) and their overlay to a PNG.

    Parameters
    ----------
    responses : dict of str to Response
        The runs, by name.
    csv_path, plot_path : path or None
        Where to write; ``None`` writes nothing.
    """
    if csv_path:
        for name, response in responses.items():
            response.to_csv(per_case_path(csv_path, name, len(responses)))
    if plot_path:
        from smoothride.figures import save_comparison

        save_comparison(list(responses.values()), plot_path)


def summary_document(responses: dict[str, Response], road, units: str, warnings=()) -> dict:
    """The JSON object of ``smoothride simulate --json`` (README): ``units``, ``input``, ``dampers``.

    Parameters
    ----------
    responses : dict of str to Response
        The runs, by name.
    road : road
        The input they ran on.
    units : {"si", "ips"}
        Units of the values.
    warnings : sequence of str
        What the user should know (implausible parameters, an uncovered profile).

    Returns
    -------
    dict
        Strict JSON (non-finite values as ``None``).
    """
    road_info = {k: v for k, v in asdict(road).items() if not hasattr(v, "tolist")}
    return strict({
        "units": {f: shown(1.0, u, units)[1] for f, u in Summary.UNITS.items()},
        "input": {"type": type(road).__name__, **{k: v for k, v in road_info.items() if v is not None}},
        "warnings": list(warnings),
        "dampers": [
            {"name": name, "solver": r.info,
             "summary": {f: shown(v, Summary.UNITS[f], units)[0] for f, v in r.summary().as_dict().items()}}
            for name, r in responses.items()
        ],
    })


def per_case_path(path: str | Path, name: str, n: int) -> Path:
    """``path`` for one of ``n`` runs: with several, the run's name inserted before the suffix.

    Parameters
    ----------
    path : str or Path
        The path asked for.
    name : str
        The run's name.
    n : int
        How many runs are written.

    Returns
    -------
    Path
        ``run.csv`` for one run, ``run_shock_1.csv`` for the run "shock #1" of several.
    """
    p = Path(path)
    if n == 1:
        return p
    safe = "".join(c if c.isalnum() else "_" for c in name).strip("_")
    return p.with_name(f"{p.stem}_{safe}{p.suffix}")
