"""``smoothride identify``: its text, and the files it writes (report.html, identification.json, fit.csv)."""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np

from smoothride.figures import finish, pyplot
from smoothride.report.html import Figure, write_page
from smoothride.report.text import strict, text_table


def parameter_rows(doc: dict) -> list[list[str]]:
    """(parameter, value, 95 % interval, bootstrap's interval, unit) of an identification as text.

    Parameters
    ----------
    doc : dict
        The identification document, as ``identify --json`` prints it.

    Returns
    -------
    list of list of str
        One row per fitted parameter.
    """
    def g(v):
        return "-" if v is None or not math.isfinite(v) else f"{v:.5g}"

    return [[name, g(p["value"]), f"{g(p['ci_low'])} to {g(p['ci_high'])}",
             f"{g(p['bootstrap_low'])} to {g(p['bootstrap_high'])}", p["unit"] or "-"]
            for name, p in doc["parameters"].items()]


def identification_text(doc: dict) -> str:
    """The identification as ``smoothride identify`` prints it: parameters, fit, correlation, warnings.

    Parameters
    ----------
    doc : dict
        The identification document.

    Returns
    -------
    str
        Lines of text.
    """
    lines = [text_table(["parameter", "value", "95 % interval", "bootstrap 95 %", "unit"], parameter_rows(doc)), ""]
    lines += [f"residual rms, {k}: {v['value']:.4g} {v['unit']}".rstrip() for k, v in doc["residual_rms"].items()]
    names = list(doc["correlation"])
    if len(names) > 1:
        lines += ["", text_table(["correlation", *names],
                                 [[a, *(f"{doc['correlation'][a][b]:+.3f}" for b in names)] for a in names])]
    state = "converged" if doc["converged"] else "NOT converged"
    lines += ["", f"condition number {doc['condition_number']:.3g}; {doc['evaluations']} evaluations; {state}"]
    lines += [f"warning: {w}" for w in doc["warnings"]]
    return "\n".join(lines)


def _figures(result) -> list[Figure]:
    """One figure per channel: measured and fitted against the channel's axis, the residual below."""
    plt = pyplot()
    problem = result.problem
    figures = []
    for channel, measured, fitted in zip(problem.channels, problem.split(problem.measured),
                                         problem.split(result.fitted)):
        fig, (top, bottom) = plt.subplots(2, 1, sharex=True, figsize=(8, 5), gridspec_kw={"height_ratios": [2, 1]})
        discrete = channel.axis_label.startswith("run")
        style = {"marker": "o", "ls": "none"} if discrete else {"lw": 0.8}
        order = np.argsort(channel.axis) if channel.axis_label.startswith("velocity") else slice(None)
        top.plot(channel.axis[order], measured[order], label="measured", color="0.4", **style)
        top.plot(channel.axis[order], fitted[order], label="fitted", color="C3",
                 **({"marker": "x", "ls": "none"} if discrete else {"lw": 1.2}))
        top.set_ylabel(f"{channel.name} [{channel.unit or '-'}]")
        top.legend(fontsize=8)
        bottom.plot(channel.axis[order], (measured - fitted)[order], color="C0", **style)
        bottom.axhline(0.0, color="0.6", lw=0.8)
        bottom.set_ylabel(f"residual [{channel.unit or '-'}]")
        bottom.set_xlabel(channel.axis_label)
        for ax in (top, bottom):
            ax.grid(True, alpha=0.3)
        name = f"fit_{channel.name}.png"
        figures.append(Figure(name, finish(fig),
                              f"Measured and fitted {channel.name} against {channel.axis_label} (top) and the "
                              f"residual, measured minus fitted (bottom); rms "
                              f"{result.residual_rms[channel.name]:.4g} {channel.unit}."))
    return figures


def write_identification(out: Path, result, doc: dict) -> None:
    """Write identification.json, fit.csv (measured, fitted, residual per value), a figure per channel
    and a self-contained report.html for ``smoothride identify``.

    Parameters
    ----------
    out : Path
        The folder (created if missing).
    result : Identification
        The identification.
    doc : dict
        Its document (``identify --json``).
    """
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    (out / "identification.json").write_text(json.dumps(strict(doc), indent=2, allow_nan=False))
    problem = result.problem
    rows = []
    for channel, measured, fitted in zip(problem.channels, problem.split(problem.measured),
                                         problem.split(result.fitted)):
        rows += [[channel.name, channel.unit, f"{a:.10g}", f"{m:.10g}", f"{f:.10g}", f"{m - f:.10g}"]
                 for a, m, f in zip(channel.axis, measured, fitted)]
    with (out / "fit.csv").open("w") as fh:
        fh.write("channel,unit,axis,measured,fitted,residual\n")
        fh.writelines(",".join(r) + "\n" for r in rows)
    figures = _figures(result)
    for fig in figures:
        (out / fig.name).write_bytes(fig.data)
    names = list(doc["correlation"])
    correlation = [[a, *(f"{doc['correlation'][a][b]:+.3f}" if doc["correlation"][a][b] is not None else "-"
                         for b in names)] for a in names]
    write_page(out / "report.html", "identify.html.j2", title="smoothride identification", file=doc["file"],
               car=doc["car"], rows=parameter_rows(doc),
               rms=[[k, f"{v['value']:.4g}", v["unit"] or "-"] for k, v in doc["residual_rms"].items()],
               names=names, correlation=correlation, condition=f"{doc['condition_number']:.3g}",
               evaluations=doc["evaluations"], converged=doc["converged"], warnings=doc["warnings"],
               bootstrap=doc["bootstrap_samples"], figures=figures)
