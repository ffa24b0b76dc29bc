"""``smoothride design``: the design sheet, comparison table, JSON and the self-contained HTML report."""

from __future__ import annotations

import json
import math
from pathlib import Path

from smoothride.design.procedure import ValveDesign
from smoothride.design.toml_io import write_cars_toml
from smoothride.designer.comparison import CaseResult
from smoothride.designer.job import DesignStudy
from smoothride.figures import plot_responses, png, pyplot
from smoothride.report.html import Figure, write_page
from smoothride.report.text import strict, text_table
from smoothride.units import shown


def sheet_rows(design: ValveDesign, units: str) -> list[tuple[str, str, str, str]]:
    """(parameter, value, unit, source) as text.

    Parameters
    ----------
    design : ValveDesign
        The design.
    units : str
        ``"si"`` or ``"ips"``.

    Returns
    -------
    list of (str, str, str, str)
        One row per parameter of :meth:`ValveDesign.rows`.
    """
    rows = []
    for name, value, unit, source in design.rows():
        v, u = shown(value, unit, units)
        rows.append((name, f"{v:.5g}", u, source))
    return rows


def comparison_rows(results: list[CaseResult], units: str) -> list[list[str]]:
    """The comparison as text, one row per input and damper.

    Parameters
    ----------
    results : list of CaseResult
        From :func:`smoothride.designer.comparison.compare`.
    units : str
        ``"si"`` or ``"ips"``.

    Returns
    -------
    list of list of str
        Input, damper, then each of ``CaseResult.UNITS`` (``-`` for NaN).
    """
    rows = []
    for r in results:
        cells = [r.case, r.damper]
        for field, unit in CaseResult.UNITS.items():
            v, _ = shown(getattr(r, field), unit, units)
            cells.append("-" if math.isnan(v) else f"{v:.4g}")
        rows.append(cells)
    return rows


def comparison_header(units: str) -> list[str]:
    """The header of :func:`comparison_rows`, each quantity with its unit.

    Parameters
    ----------
    units : str
        ``"si"`` or ``"ips"``.

    Returns
    -------
    list of str
        The column titles.
    """
    return ["input", "damper"] + [f"{f} [{shown(1.0, u, units)[1]}]" for f, u in CaseResult.UNITS.items()]


def check_lines(check, units: str) -> list[str]:
    """The closed-form and too-fast checks as sentences.

    Parameters
    ----------
    check : ValveCheck
        From :func:`smoothride.designer.comparison.check_valve`.
    units : str
        ``"si"`` or ``"ips"``.

    Returns
    -------
    list of str
        Two sentences.
    """
    sim, unit = shown(check.simulated_first_peak, "m/s^3", units)
    closed, _ = shown(check.closed_form_first_peak, "m/s^3", units)
    return [
        (f"first jerk peak on the design step: {sim:.4g} {unit} simulated, {closed:.4g} {unit} by the closed form "
         f"of Appendix C ({check.closed_form_error_percent:+.2f} %)"),
        "valve too fast by the thesis's rule (jerk must turn negative after the first peak for half its width): "
        + ("yes: lower omega_n" if check.too_fast else "no"),
    ]


def design_json(study: DesignStudy, units: str) -> dict:
    """The documented JSON object of ``smoothride design --json`` (strict JSON: no NaN).

    Parameters
    ----------
    study : DesignStudy
        The design and what was found about it.
    units : {"si", "ips"}
        Units of the values.

    Returns
    -------
    dict
        ``units``, ``design``, ``warnings``, ``comparison``, ``optimized``, ``checks`` (README).
    """
    design, results, optimized, check = study.design, study.results, study.optimized, study.check

    out = {
        "units": units,
        "design": {
            name: {"value": shown(value, unit, units)[0], "unit": shown(value, unit, units)[1], "source": src}
            for name, value, unit, src in design.rows()
        },
        "warnings": list(study.warnings),
        "comparison": [
            {"input": r.case, "damper": r.damper,
             **{f: {"value": shown(getattr(r, f), u, units)[0], "unit": shown(1.0, u, units)[1]}
                for f, u in CaseResult.UNITS.items()}}
            for r in results
        ],
        "optimized": None,
        "checks": None if check is None else {
            "simulated_first_peak": dict(zip(("value", "unit"), shown(check.simulated_first_peak, "m/s^3", units))),
            "closed_form_first_peak": dict(zip(("value", "unit"), shown(check.closed_form_first_peak, "m/s^3", units))),
            "closed_form_error_percent": check.closed_form_error_percent,
            "too_fast": check.too_fast,
        },
    }
    if optimized is not None:
        jerk = shown(optimized.peak_jerk, "m/s^3", units)
        base = shown(optimized.baseline_peak_jerk, "m/s^3", units)
        out["optimized"] = {
            "natural_frequency": {"value": optimized.design.natural_frequency, "unit": "rad/s"},
            "area_ratio": {"value": optimized.design.area_ratio, "unit": ""},
            "orifice_area": dict(zip(("value", "unit"), shown(optimized.design.orifice_area, "m^2", units))),
            "max_opening": dict(zip(("value", "unit"), shown(optimized.design.max_opening, "m", units))),
            "peak_jerk": {"value": jerk[0], "unit": jerk[1]},
            "baseline_peak_jerk": {"value": base[0], "unit": base[1]},
            "jerk_reduction_percent": optimized.jerk_reduction_percent,
            "overshoot_percent": optimized.overshoot_percent,
            "reference_overshoot_percent": optimized.reference_overshoot_percent,
            "energy_ratio": optimized.energy_ratio,
            "evaluations": optimized.evaluations,
            "elapsed_s": optimized.elapsed,
        }
    return strict(out)


def figures(cars: dict, design: ValveDesign) -> list[Figure]:
    """The captioned PNG figures: step overlays, the jerk-time curves, and the frequency response.

    Parameters
    ----------
    cars : dict of str to QuarterCar
        The cars compared, by label.
    design : ValveDesign
        The design (its step, amplitude and omega_1).

    Returns
    -------
    list of Figure
        step_response.png, jerk.png and frequency_response.png.
    """
    import numpy as np

    from smoothride.frequency import sine_steady_state
    from smoothride.roads import Step
    from smoothride.simulation import simulate

    plt = pyplot()
    step = Step(design.design_step)
    responses = [simulate(car, step, 1.3, label=name) for name, car in cars.items()]
    out = []
    step_mm = design.design_step * 1000
    axes = plot_responses(responses, ("body_displacement", "body_acceleration", "body_jerk", "valve_opening"))
    axes[0].set_title(f"{step_mm:.3g} mm design step")
    axes[0].figure.tight_layout()
    out.append(Figure("step_response.png", png(axes[0].figure),
                      f"Every damper on the {step_mm:.3g} mm design step for 1.3 s: body displacement, acceleration "
                      "and jerk, and the valve opening of the inertial-valve dampers."))
    plt.close(axes[0].figure)

    fig, ax = plt.subplots(figsize=(7, 3.2))
    for r in responses:
        keep = r.time <= 0.15
        ax.plot(r.time[keep], r["body_jerk"][keep], label=r.label)
    ax.set_xlabel("time [s]")
    ax.set_ylabel("body jerk [m/s^3]")
    ax.set_title("Jerk after the step (cf. the thesis's Figure 10)")
    ax.grid(True, alpha=0.3)
    ax.legend()
    fig.tight_layout()
    out.append(Figure("jerk.png", png(fig),
                      f"Body jerk in the first 0.15 s after the {step_mm:.3g} mm design step, every damper overlaid "
                      "(cf. the thesis's Figure 10)."))
    plt.close(fig)

    omegas = np.array([3.0, 4.5, design.body_frequency, 8.0, 12.0, 18.0, 25.0, 35.0, 50.0])
    fig, axes = plt.subplots(1, 3, figsize=(11, 3.4))
    for name, car in cars.items():
        res = [sine_steady_state(car, design.amplitude, w) for w in omegas]
        axes[0].plot(omegas, [r.max_acceleration for r in res], "o-", label=name)
        axes[1].plot(omegas, [r.max_jerk for r in res], "o-", label=name)
        axes[2].plot(omegas, [r.energy_per_cycle for r in res], "o-", label=name)
    for ax, label in zip(axes, ("max acceleration [m/s^2]", "max jerk [m/s^3]", "energy per cycle [J]")):
        ax.set_xlabel("forcing frequency [rad/s]")
        ax.set_ylabel(label)
        ax.grid(True, alpha=0.3)
    axes[0].legend()
    fig.suptitle(f"Sine z = d sin(omega t), d = {design.amplitude * 1000:.3g} mm, steady state (cf. Figures 7-8)")
    fig.tight_layout()
    out.append(Figure("frequency_response.png", png(fig),
                      f"Steady sine input z = d sin(omega t), d = {design.amplitude * 1000:.3g} mm, measured over the "
                      "last cycle once the cycles change by less than 1e-4 (relative) from one to the next: "
                      "maximum body acceleration, maximum body jerk and energy per cycle of "
                      f"each damper against the forcing frequency (omega_1 = {design.body_frequency:.3g} "
                      "rad/s among them; cf. the thesis's Figures 7-8)."))
    plt.close(fig)
    return out


def design_text(study: DesignStudy, units: str) -> str:
    """The printed design sheet, warnings, checks and comparison of ``smoothride design``.

    Parameters
    ----------
    study : DesignStudy
        The design and what was found about it.
    units : {"si", "ips"}
        Units of the values.

    Returns
    -------
    str
        The text, lines joined by newlines.
    """
    d = study.design
    lines = ["Inertial-valve damper design (Speckhart 1966, Chapter II)", "",
             text_table(["parameter", "value", "unit", "from"], [list(r) for r in sheet_rows(d, units)])]
    lines += [f"warning: {w}" for w in study.warnings]
    lines += ["", *check_lines(study.check, units),
              "", "Comparison (peak |jerk| and |acceleration| of the body; energy over the run or per cycle)", "",
              text_table(comparison_header(units), comparison_rows(study.results, units))]
    o = study.optimized
    if o is not None:
        jerk, unit = shown(o.peak_jerk, "m/s^3", units)
        base, _ = shown(o.baseline_peak_jerk, "m/s^3", units)
        lines += ["", (f"Design by simulation ({o.evaluations} candidates, {o.elapsed:.1f} s): "
                       f"omega_n = {o.design.natural_frequency:.4g} rad/s, Av_max/Ac = {o.design.area_ratio:.3g}, "
                       f"peak step jerk {jerk:.4g} {unit} vs {base:.4g} for the eq. 2.13/2.14 design "
                       f"({o.jerk_reduction_percent:.1f} % less)")]
    return "\n".join(lines)


def write_report(out_dir: Path, study: DesignStudy, units: str) -> Path:
    """Write report.html (self-contained), design.toml, design.json and the PNGs into ``out_dir``.

    Parameters
    ----------
    out_dir : Path
        The folder (created if missing).
    study : DesignStudy
        The design and what was found about it.
    units : {"si", "ips"}
        Units of the values shown.

    Returns
    -------
    Path
        The report's path.
    """
    design, results, optimized, check, cars = study.design, study.results, study.optimized, study.check, study.cars
    toml_text = write_cars_toml(cars, "smoothride design: the designed damper and the dampers it was compared with")
    json_text = json.dumps(design_json(study, units), indent=2, allow_nan=False)
    out_dir.mkdir(parents=True, exist_ok=True)
    pngs = figures(cars, design)
    for fig in pngs:
        (out_dir / fig.name).write_bytes(fig.data)
    (out_dir / "design.toml").write_text(toml_text)
    (out_dir / "design.json").write_text(json_text)
    return write_page(
        out_dir / "report.html", "design.html.j2", title="smoothride valve design",
        units_name={"si": "SI", "ips": "inch-pound-second"}.get(units, units),
        sheet=sheet_rows(design, units), warnings=list(study.warnings),
        checks=None if check is None else check_lines(check, units),
        comparison_header=comparison_header(units), comparison=comparison_rows(results, units),
        optimized=optimized, figures=pngs, toml_text=toml_text,
    )
