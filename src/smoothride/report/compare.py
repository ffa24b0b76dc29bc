"""``smoothride compare``: the side-by-side table and the HTML report of a ride comparison."""

from __future__ import annotations

import json
from pathlib import Path

from smoothride.figures import png, pyplot
from smoothride.report.html import Figure, write_page
from smoothride.report.text import strict, text_table
from smoothride.units import shown


def in_units(doc: dict, units: str) -> dict:
    """The comparison ``doc`` with every metric shown in ``units`` (``"si"`` or ``"ips"``), ``units`` updated.

    Parameters
    ----------
    doc : dict
        The comparison (:func:`smoothride.comfort.ride.compare_dampers`), SI.
    units : {"si", "ips"}
        The units to show.

    Returns
    -------
    dict
        A new document (``doc`` unchanged); with ``"si"`` the same values.
    """
    shown_units = {f: shown(1.0, u, units)[1] for f, u in doc["units"].items()}
    dampers = {name: {f: (shown(v, doc["units"][f], units)[0] if f in doc["units"] else v) for f, v in metrics.items()}
               for name, metrics in doc["dampers"].items()}
    return {**doc, "units": shown_units, "dampers": dampers, "unit_system": units}


def compare_text(doc: dict) -> str:
    """The printed comparison: a header naming the road, then one row per metric, one column per damper.

    Parameters
    ----------
    doc : dict
        The comparison (:func:`smoothride.comfort.ride.compare_dampers`).

    Returns
    -------
    str
        The text.
    """
    names = list(doc["dampers"])
    rows = [[f"{f} [{u}]" if u else f, *(f"{doc['dampers'][n][f]:.4g}" for n in names)]
            for f, u in doc["units"].items() if f != "comfort"]
    rows.append(["comfort", *("/".join(doc["dampers"][n]["comfort"]) for n in names)])
    head = (f"{doc['road']} at {doc['speed_m_s'] * 3.6:.0f} km/h for {doc['duration_s']:g} s, {doc['model']} car, "
            f"seed {doc['seed']} (tire cannot pull)")
    return head + "\n" + text_table(["", *names], rows, align="right")


MODELS = {"quarter": "quarter car (2 degrees of freedom)",
          "full": "full car (7 degrees of freedom; comfort at the centre of gravity)"}

#: the bar-chart metrics and what each is
_BARS = {"weighted_rms": "ISO 2631-1 a_w", "vibration_dose_value": "VDV", "rms_jerk": "RMS jerk",
         "rms_dynamic_tire_load": "RMS dynamic tire load"}


def write_compare(out: Path, doc: dict, responses: dict) -> None:
    """Write report.html, comparison.json, metrics.png and jerk.png for ``smoothride compare``.

    Parameters
    ----------
    out : Path
        The folder (created if missing).
    doc : dict
        The comparison (:func:`smoothride.comfort.ride.compare_dampers`).
    responses : dict
        The runs, by name (quarter-car responses, or full-car ones with a ``heave_jerk``).
    """
    plt = pyplot()
    out.mkdir(parents=True, exist_ok=True)
    (out / "comparison.json").write_text(json.dumps(strict(doc), indent=2, allow_nan=False))
    names = list(doc["dampers"])
    fig, axes = plt.subplots(1, 4, figsize=(13, 3.6))
    for ax, (field, label) in zip(axes, _BARS.items()):
        ax.bar(range(len(names)), [doc["dampers"][n][field] for n in names], color=[f"C{i}" for i in range(len(names))])
        ax.set_xticks(range(len(names)), names, rotation=30, ha="right", fontsize=8)
        ax.set_title(label, fontsize=9)
        ax.set_ylabel(f"{field} [{doc['units'][field]}]", fontsize=8)
        ax.grid(True, axis="y", alpha=0.3)
    fig.tight_layout()
    bars = png(fig)
    plt.close(fig)
    fig, ax = plt.subplots(figsize=(10, 3.4))
    shown_s = 5.0
    for name, r in responses.items():
        keep = r.time <= min(r.time[-1], shown_s)
        ax.plot(r.time[keep], r["heave_jerk" if "heave_jerk" in r.signals else "body_jerk"][keep], lw=0.7, label=name)
    ax.set_xlabel("time [s]")
    ax.set_ylabel("body jerk [m/s^3]")
    ax.set_title("Body jerk" + (" at the centre of gravity" if doc["model"] == "full" else ""), fontsize=9)
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    jerk = png(fig)
    plt.close(fig)
    for name, data in (("metrics.png", bars), ("jerk.png", jerk)):
        (out / name).write_bytes(data)
    fields = [f for f in doc["units"] if f != "comfort"]
    rows = [[f"{f} [{doc['units'][f]}]" if doc["units"][f] else f] + [f"{doc['dampers'][n][f]:.4g}" for n in names]
            for f in fields]
    rows.append(["comfort (ISO 2631-1 Annex C)"] + ["/".join(doc["dampers"][n]["comfort"]) for n in names])
    duration = min(doc["duration_s"], shown_s)
    figures = [
        Figure("metrics.png", bars, "Ride metrics of each damper on the same road: ISO 2631-1 frequency-weighted "
                                    "RMS acceleration a_w (Wk), vibration dose value, RMS body jerk and RMS "
                                    "dynamic tire load (lower is smoother or, for the tire load, better grip)."),
        Figure("jerk.png", jerk, f"Body jerk against time, first {duration:g} s of the run, every damper overlaid."),
    ]
    write_page(out / "report.html", "compare.html.j2", title="smoothride ride comparison", doc=doc,
               model_text=MODELS.get(doc["model"], doc["model"]), speed_km_h=doc["speed_m_s"] * 3.6,
               header=["metric", *names], rows=rows, figures=figures)
