"""Figures: matplotlib on the Agg backend, PNG bytes, and overlays of responses.

It imports nothing of the package, so that everything from :class:`smoothride.response.Response`
up to the reports can draw with it; matplotlib itself is imported on the first figure only.
"""

from __future__ import annotations

import io


def pyplot():
    """matplotlib.pyplot on the non-interactive Agg backend (imported on first use).

    Returns
    -------
    module
        ``matplotlib.pyplot``.
    """
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def finish(fig, dpi: int = 110) -> bytes:
    """Lay out ``fig``, return it as PNG bytes and close it.

    Parameters
    ----------
    fig : matplotlib.figure.Figure
        The figure.
    dpi : int
        Resolution [dots/in].

    Returns
    -------
    bytes
        The PNG file.
    """
    fig.tight_layout()
    data = png(fig, dpi)
    pyplot().close(fig)
    return data


def png(fig, dpi: int = 110) -> bytes:
    """A matplotlib figure as PNG bytes.

    Parameters
    ----------
    fig : matplotlib.figure.Figure
        The figure.
    dpi : int
        Resolution [dots/in].

    Returns
    -------
    bytes
        The PNG file.
    """
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=dpi)
    return buf.getvalue()


_TITLES = {
    "body_displacement": "Body displacement",
    "body_velocity": "Body velocity",
    "body_acceleration": "Body acceleration",
    "body_jerk": "Body jerk",
    "valve_opening": "Valve opening",
    "damper_force": "Damper force",
}


def plot_responses(responses, signals=("body_displacement", "body_acceleration", "body_jerk"), axes=None):
    """Overlay ``signals`` of several responses, one axis per signal; returns the axes.

    Parameters
    ----------
    responses : sequence of Response
        The runs, labelled in the legend by their ``label``.
    signals : sequence of str
        The signals to draw, one axis each, labelled with their units.
    axes : matplotlib.axes.Axes or sequence of them, optional
        Where to draw; a new figure by default.

    Returns
    -------
    list of matplotlib.axes.Axes
        One per signal.
    """
    plt = pyplot()
    if axes is None:
        _, axes = plt.subplots(len(signals), 1, sharex=True, figsize=(7, 2.2 * len(signals)))
    axes = list(axes) if hasattr(axes, "__len__") else [axes]
    for ax, name in zip(axes, signals):
        for r in responses:
            if name in r.signals:
                ax.plot(r.time, r.signals[name], label=r.label or None, lw=1.2)
        unit = next((r.unit(name) for r in responses if name in r.signals), "")
        ax.set_ylabel(f"{_TITLES.get(name, name)} [{unit}]")
        ax.grid(True, alpha=0.3)
    axes[-1].set_xlabel("time [s]")
    if any(r.label for r in responses):
        axes[0].legend()
    return axes


def save_comparison(responses, path,
                    signals=("body_displacement", "body_acceleration", "body_jerk", "valve_opening")) -> None:
    """Write a PNG comparing responses (signals a response lacks are skipped).

    Parameters
    ----------
    responses : sequence of Response
        The runs.
    path : str or path-like
        The PNG file to write.
    signals : sequence of str
        The signals to draw.
    """
    plt = pyplot()
    present = [s for s in signals if any(s in r.signals for r in responses)]
    axes = plot_responses(responses, present)
    fig = axes[0].figure
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)
