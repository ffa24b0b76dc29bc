"""``smoothride benchmark``: the HTML report of the damper-concept benchmark, its figures and JSON."""

from __future__ import annotations

import json
import math
from pathlib import Path

from smoothride.figures import finish, pyplot
from smoothride.report.html import Figure, write_page
from smoothride.report.text import strict

_MARKERS = "osD^v<>ph*"


def _fmt(value, spec: str = ".4g") -> str:
    if value is None or (isinstance(value, float) and not math.isfinite(value)):
        return "-"
    return format(value, spec)


def fronts_figure(doc: dict) -> bytes:
    """The Pareto fronts, one panel per road and speed: the road's comfort measure against the r.m.s.
    tyre load ratio, each concept's front joined by a line, marker area growing with peak travel,
    the reference damper a black star.

    Parameters
    ----------
    doc : dict
        :func:`smoothride.benchmark.run_benchmark`'s document.

    Returns
    -------
    bytes
        The PNG.
    """
    plt = pyplot()
    roads = doc["settings"]["roads"]
    concepts = [c["name"] for c in doc["concepts"]]
    cols = min(3, len(roads))
    rows = math.ceil(len(roads) / cols)
    fig, axes = plt.subplots(rows, cols, figsize=(4.6 * cols, 3.6 * rows), squeeze=False)
    for ax, road in zip(axes.flat, roads):
        measure = road["comfort"]
        ref = doc["reference"][road["key"]]
        limit = road["travel_limit"] or 1.0
        for i, name in enumerate(concepts):
            front = next((f for f in doc["fronts"] if f["key"] == road["key"] and f["concept"] == name), None)
            if not front or not front["points"]:
                continue
            x = [p["tire_load_ratio"] for p in front["points"]]
            y = [p[measure] for p in front["points"]]
            size = [12 + 60 * (p["peak_travel"] / limit) ** 2 for p in front["points"]]
            ax.plot(x, y, "-", color=f"C{i}", lw=0.8, alpha=0.7)
            ax.scatter(x, y, s=size, color=f"C{i}", marker=_MARKERS[i % len(_MARKERS)], label=name, alpha=0.85)
        ax.scatter([ref["tire_load_ratio"]], [ref[measure]], marker="*", s=140, color="k", label="reference", zorder=5)
        ax.axvline(ref["tire_load_ratio"], color="k", lw=0.5, ls=":")
        ax.set_title(f"{road['road']} at {road['speed_km_h']:.0f} km/h", fontsize=9)
        ax.set_xlabel("r.m.s. dynamic tyre load / static [-]", fontsize=8)
        ax.set_ylabel({"comfort_weighted_rms": "a_w (Wk) [m/s^2]",
                       "vibration_dose_value": "VDV [m/s^1.75]"}.get(measure, measure), fontsize=8)
        ax.grid(True, alpha=0.3)
        ax.tick_params(labelsize=7)
    for ax in list(axes.flat)[len(roads):]:
        ax.axis("off")
    handles, labels = axes.flat[0].get_legend_handles_labels()
    fig.legend(handles, labels, loc="lower center", ncol=6, fontsize=8, frameon=False)
    fig.tight_layout(rect=(0, 0.3 / (rows + 1), 1, 1))
    return finish(fig)


def matched_figure(doc: dict) -> bytes:
    """Each concept's comfort change at matched road holding and travel, per road: a heat map [%]
    (negative: smoother than the reference; blank: no tuned point within the reference's limits).

    Parameters
    ----------
    doc : dict
        The benchmark's document.

    Returns
    -------
    bytes
        The PNG.
    """
    import numpy as np

    plt = pyplot()
    roads = [r["key"] for r in doc["settings"]["roads"]]
    concepts = [c["name"] for c in doc["concepts"]]
    grid = np.full((len(concepts), len(roads)), np.nan)
    for m in doc["matched"]:
        if m["comfort_change_percent"] is not None:
            grid[concepts.index(m["concept"]), roads.index(m["key"])] = m["comfort_change_percent"]
    fig, ax = plt.subplots(figsize=(max(6.0, 0.55 * len(roads) + 3), 0.42 * len(concepts) + 1.8))
    span = np.nanmax(np.abs(grid)) if np.isfinite(grid).any() else 1.0
    image = ax.imshow(grid, cmap="RdBu_r", vmin=-span, vmax=span, aspect="auto")
    for (i, j), v in np.ndenumerate(grid):
        if np.isfinite(v):
            ax.text(j, i, f"{v:+.0f}", ha="center", va="center", fontsize=6.5)
    ax.set_xticks(range(len(roads)), roads, rotation=60, ha="right", fontsize=7)
    ax.set_yticks(range(len(concepts)), concepts, fontsize=8)
    fig.colorbar(image, ax=ax, label="comfort change vs reference [%]")
    return finish(fig)


#: the concepts whose transmissibility has a closed form (linear force laws)
LINEAR_CONCEPTS = ("passive_linear", "inerter_parallel", "inerter_series")


def transmissibility_figure(car, doc: dict) -> bytes | None:
    """|body acceleration| and |dynamic tyre load| per metre of road against frequency, closed form
    (:func:`smoothride.frequency.transmissibility.closed_form`), of the linear concepts at their tuned
    parameters and of the reference when it is linear; the tyre held to the road (the closed form's
    assumption).

    Parameters
    ----------
    car : QuarterCar
        The benchmarked car (with its reference damper).
    doc : dict
        The benchmark's document (each concept's ``tuned_parameters``).

    Returns
    -------
    bytes or None
        The PNG; ``None`` when the closed form is not available or no concept has tuned parameters.
    """
    try:
        from smoothride.frequency.transmissibility import closed_form, is_linear
    except ImportError:
        return None
    from dataclasses import replace

    import numpy as np

    from smoothride.benchmark.tuning import concept_of

    f = np.geomspace(0.1, 30.0, 300)
    held = replace(car, tire_can_lift=False)
    curves = {}
    if is_linear(held):
        curves["reference"] = closed_form(held, f)
    for c in doc["concepts"]:
        if c["name"] not in LINEAR_CONCEPTS or not c["tuned_parameters"]:
            continue
        concept = concept_of(car, c["name"])
        values = {p.name: c["tuned_parameters"][p.name] for p in concept.parameters}
        curves[c["name"]] = closed_form(held.with_damper(concept.build(values)), f)
    if not curves:
        return None
    plt = pyplot()
    fig, axes = plt.subplots(1, 2, figsize=(11, 3.8))
    for i, (name, gains) in enumerate(curves.items()):
        style = {"color": "k", "ls": "--"} if name == "reference" else {"color": f"C{i}"}
        axes[0].loglog(f, np.abs(gains["body_acceleration"]), label=name, **style)
        axes[1].loglog(f, np.abs(gains["tire_load"]) / car.static_tire_load, label=name, **style)
    axes[0].set_ylabel("|body acceleration| / road [1/s^2]")
    axes[1].set_ylabel("|dynamic tyre load| / static / road [1/m]")
    for ax in axes:
        ax.set_xlabel("frequency [Hz]")
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=8)
    return finish(fig)


def write_benchmark(out: Path, doc: dict, transmissibility: bytes | None = None) -> Path:
    """Write report.html, benchmark.json, fronts.png and matched.png into ``out``.

    Parameters
    ----------
    out : Path
        The folder (created if missing).
    doc : dict
        :func:`smoothride.benchmark.run_benchmark`'s document.
    transmissibility : bytes or None
        A PNG of the linear concepts' transmissibility, when there is one to show.

    Returns
    -------
    Path
        The report.
    """
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    (out / "benchmark.json").write_text(json.dumps(strict(doc), indent=1, allow_nan=False))
    fronts, matched = fronts_figure(doc), matched_figure(doc)
    (out / "fronts.png").write_bytes(fronts)
    (out / "matched.png").write_bytes(matched)
    figures = [
        Figure("fronts.png", fronts,
               "Pareto fronts of every concept tuned on its own parameters, per road and speed: comfort (ISO 2631-1 "
               "a_w on random roads and the washboard, VDV on the edge and pothole; mean over the seeds) against "
               "the r.m.s. dynamic tyre load over the static load; marker area grows with the peak suspension "
               "travel (relative to the travel limit); black star: the reference damper, dotted: its tyre load."),
        Figure("matched.png", matched,
               "Comfort at matched road holding and travel: each concept's best tuned comfort whose r.m.s. tyre "
               "load and peak travel do not exceed the reference's, as a change from the reference [%]; blank "
               "where no tuned point meets both limits."),
    ]
    if transmissibility is not None:
        (out / "transmissibility.png").write_bytes(transmissibility)
        figures.append(Figure("transmissibility.png", transmissibility,
                              "Transmissibility of the linear concepts at their tuned parameters (closed form)."))
    roads = {r["key"]: r for r in doc["settings"]["roads"]}
    matched_rows = []
    for m in doc["matched"]:
        p, ref = m["point"], doc["reference"][m["key"]]
        matched_rows.append([m["key"], m["concept"], m["comfort_measure"],
                             _fmt(p and p[m["comfort_measure"]]), _fmt(ref[m["comfort_measure"]]),
                             _fmt(m["comfort_change_percent"], "+.1f"), _fmt(p and p["tire_load_ratio"], ".3f"),
                             _fmt(ref["tire_load_ratio"], ".3f"), _fmt(p and 1000 * p["peak_travel"], ".1f"),
                             _fmt(1000 * ref["peak_travel"], ".1f"), _fmt(p and p["peak_jerk"], ".3g"),
                             _fmt(m["rank"], "d")])
    tuned_rows = [[c["name"], c["type"], (c["tuned_parameters"] or {}).get("road", "-"),
                   ", ".join(f"{k} = {v:.4g} {c['parameter_units'].get(k, '')}".rstrip()
                             for k, v in (c["tuned_parameters"] or {}).items() if k not in ("road", "basis"))
                   or "no tuned point"] for c in doc["concepts"]]
    switching_rows = [[s["key"], s["concept"], _fmt(s["jerk_jump"], ".3g"), _fmt(s["reference_jerk_jump"], ".3g"),
                       _fmt(s["peak_jerk"], ".3g"), _fmt(s["reference_peak_jerk"], ".3g"), _fmt(s["rms_jerk"], ".3g")]
                      for s in doc["switching_jerk"]]
    reference_rows = [[key, _fmt(r["comfort_weighted_rms"]), _fmt(r["spread"]["comfort_weighted_rms"], ".2g"),
                       _fmt(r["vibration_dose_value"]), _fmt(r["tire_load_ratio"], ".3f"),
                       _fmt(r["liftoff_fraction"], ".3f"), _fmt(1000 * r["peak_travel"], ".1f"),
                       _fmt(r["peak_jerk"], ".3g")] for key, r in doc["reference"].items()]
    return write_page(out / "report.html", "benchmark.html.j2", title="smoothride benchmark", doc=doc, roads=roads,
                      figures=figures, matched_rows=matched_rows, tuned_rows=tuned_rows,
                      switching_rows=switching_rows, reference_rows=reference_rows,
                      has_transmissibility=transmissibility is not None)
