"""``smoothride analyze``: the files written for a measured acceleration record."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from smoothride.comfort.jerk import jerk_spectrum
from smoothride.figures import png, pyplot
from smoothride.report.html import Figure, write_page
from smoothride.report.text import strict


def metric_rows(doc: dict) -> list[list[str]]:
    """(metric, value, unit) of the analysis document as text: lists joined, floats to 5 digits.

    Parameters
    ----------
    doc : dict
        The analysis document (``metrics`` and their ``units``), as ``analyze --json`` prints it.

    Returns
    -------
    list of list of str
        One row per metric.
    """
    rows = []
    for key, value in doc["metrics"].items():
        if isinstance(value, list):
            shown = ", ".join(str(v) for v in value) or "none"
        elif isinstance(value, float):
            shown = f"{value:.5g}"
        else:
            shown = str(value)
        rows.append([key, shown, doc["units"].get(key, "")])
    return rows


def write_analysis(out: Path, t, a, jerk, doc: dict) -> None:
    """Write analysis.json, jerk.csv, time_histories.png, jerk_spectrum.png and a self-contained
    report.html (the metrics table and both figures) for ``smoothride analyze``.

    Parameters
    ----------
    out : Path
        The folder (created if missing).
    t, a, jerk : ndarray
        Time [s], acceleration [m/s^2] and jerk [m/s^3] of the record.
    doc : dict
        The analysis document (``file``, ``units``, ``metrics``).
    """
    plt = pyplot()
    out.mkdir(parents=True, exist_ok=True)
    (out / "analysis.json").write_text(json.dumps(strict(doc), indent=2, allow_nan=False))
    np.savetxt(out / "jerk.csv", np.column_stack([t, a, jerk]), delimiter=",", comments="",
               header="time [s],acceleration [m/s^2],jerk [m/s^3]", fmt="%.10g")
    fig, axes = plt.subplots(2, 1, sharex=True, figsize=(8, 5))
    axes[0].plot(t, a, lw=0.8)
    axes[0].set_ylabel("acceleration [m/s^2]")
    axes[0].set_title("Measured vertical acceleration and its jerk", fontsize=10)
    axes[1].plot(t, jerk, lw=0.8, color="C3")
    axes[1].set_ylabel("jerk [m/s^3]")
    axes[1].set_xlabel("time [s]")
    for ax in axes:
        ax.grid(True, alpha=0.3)
    fig.tight_layout()
    histories = png(fig)
    plt.close(fig)
    metrics = doc["metrics"]
    fs = metrics["sampling_rate"]
    segment = min(2.0, 0.5 * (t[-1] - t[0]))
    f, psd = jerk_spectrum(jerk, fs, segment_duration=segment)
    fig, ax = plt.subplots(figsize=(7, 3.5))
    ax.loglog(f[1:], psd[1:])
    ax.set_xlabel("frequency [Hz]")
    ax.set_ylabel("jerk PSD [(m/s^3)^2/Hz]")
    ax.set_title("Power spectral density of the jerk", fontsize=10)
    ax.grid(True, which="both", alpha=0.3)
    fig.tight_layout()
    spectrum = png(fig)
    plt.close(fig)
    figures = [
        Figure("time_histories.png", histories,
               f"The measured vertical acceleration (top) and its jerk (bottom) against time; the "
               f"jerk is the Savitzky-Golay derivative (window {metrics['jerk_window']:g} s, order "
               f"{metrics['jerk_polyorder']})."),
        Figure("jerk_spectrum.png", spectrum,
               f"One-sided power spectral density of the jerk (Welch's method, Hann-windowed {segment:.3g} s "
               f"segments with 50 % overlap; sampled at {fs:.5g} Hz)."),
    ]
    for fig in figures:
        (out / fig.name).write_bytes(fig.data)
    write_page(out / "report.html", "analysis.html.j2", title="smoothride measured-ride analysis",
               file=str(doc["file"]), rows=metric_rows(doc), figures=figures)
