"""The transmissibility report: one log-log figure of four panels and its HTML page."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from smoothride.figures import png, pyplot
from smoothride.report.html import Figure, write_page
from smoothride.report.text import strict

#: panel titles and axis labels of the outputs, in :data:`smoothride.frequency.transmissibility.OUTPUTS` order
_PANELS = {"body_acceleration": ("Body acceleration", "|x''| / |z| [1/s^2]"),
           "body_jerk": ("Body jerk", "|x'''| / |z| [1/s^3]"),
           "travel": ("Suspension travel", "|y - x| / |z| [m/m]"),
           "tire_load": ("Dynamic tire load", "|Kt (z - y)| / |z| [N/m]")}


def transmissibility_figure(doc: dict) -> Figure:
    """The four gains of every damper against frequency, log-log, overlaid.

    Parameters
    ----------
    doc : dict
        The document of :func:`smoothride.frequency.transmissibility.transmissibility_document`.

    Returns
    -------
    Figure
        transmissibility.png with its caption.
    """
    plt = pyplot()
    f = np.asarray(doc["frequency_hz"])
    fig, axes = plt.subplots(2, 2, figsize=(10, 7), sharex=True)
    for ax, (key, (title, label)) in zip(axes.ravel(), _PANELS.items()):
        for i, (name, entry) in enumerate(doc["dampers"].items()):
            style = "-" if entry["method"] == "closed_form" else "o-"
            ax.loglog(f, entry[key], style, color=f"C{i}", ms=3, label=f"{name} ({entry['method'].replace('_', ' ')})")
            if "random_road" in entry:
                ax.loglog(f, entry["random_road"][key], ":", color=f"C{i}")
        ax.set_title(title, fontsize=10)
        ax.set_ylabel(label)
        ax.grid(True, which="both", alpha=0.3)
    for ax in axes[1]:
        ax.set_xlabel("frequency [Hz]")
    axes[0, 0].legend(fontsize=8)
    fig.tight_layout()
    data = png(fig)
    plt.close(fig)
    road = doc["random_road"]
    return Figure("transmissibility.png", data,
                  f"Gain from road displacement to body acceleration, body jerk, suspension travel and dynamic tire "
                  f"load, per metre of road, {f[0]:g}-{f[-1]:g} Hz. Lines: the closed form of a linear damper; "
                  f"markers: the stepped sine's fundamental (describing function) of a nonlinear one; dotted: "
                  f"Welch's H1 on an ISO 8608 class {road['road_class']} road at {road['speed']:g} m/s.")


def write_transmissibility(out: Path, doc: dict) -> list[Path]:
    """Write transmissibility.json, transmissibility.png and report.html into ``out``.

    Parameters
    ----------
    out : Path
        The folder (created if missing).
    doc : dict
        The document of :func:`smoothride.frequency.transmissibility.transmissibility_document`.

    Returns
    -------
    list of Path
        The files written.
    """
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    fig = transmissibility_figure(doc)
    paths = [out / "transmissibility.json", out / fig.name, out / "report.html"]
    paths[0].write_text(json.dumps(strict(doc), indent=2, allow_nan=False))
    paths[1].write_bytes(fig.data)
    rows = []
    for name, entry in doc["dampers"].items():
        peaks = [f"{max(entry[k]):.4g}" for k in _PANELS]
        agreement = entry.get("disagreement")
        shown = "exact" if agreement is None else "n/a" if agreement != agreement else f"{100 * agreement:.1f} %"
        theory = entry.get("theory")
        predicted = "" if theory is None else f"{100 * theory['predicted_disagreement']:.1f} %"
        rows.append([name, entry["method"].replace("_", " "), *peaks, shown, predicted])
    gains = [f"peak {title.lower()} gain [{label.split('[')[1]}" for title, label in _PANELS.values()]
    header = ["damper", "method", *gains, "stepped sine vs random road", "predicted by their linearisations"]
    verdicts = {name: entry["estimates"]["verdict"] for name, entry in doc["dampers"].items() if "estimates" in entry}
    write_page(paths[2], "transmissibility.html.j2", title="smoothride transmissibility", header=header, rows=rows,
               figures=[fig], verdicts=verdicts, band=f"{doc['frequency_hz'][0]:g}-{doc['frequency_hz'][-1]:g} Hz")
    return paths
