"""The Response view's state, in plain Python (no Panel): the input chosen (:class:`InputChoice`: a step,
a bump, a sine, an ISO 8608 road or an uploaded profile), the cars' runs on it, the metrics table, the
plotted signals thinned for the browser and the figures as a PNG.

Every number comes from the library (the road registry, the kernel, the metrics), SI throughout
(time [s], body acceleration [m/s^2], jerk [m/s^3], travel [m]).
"""

from __future__ import annotations

import io
import warnings
from dataclasses import dataclass

import numpy as np

from smoothride.commands._roads import option_road
from smoothride.errors import ConfigError, ParameterError
from smoothride.explore.common import _utf8
from smoothride.explore.design_state import DESIGNED
from smoothride.roads.inputs import SampledProfile, profile_from_text
from smoothride.roads.iso8608 import ISO8608Road
from smoothride.roads.registry import DEFAULT_DURATION, default_duration
from smoothride.simulation import simulate
from smoothride.units import quantity
from smoothride.validation import positive
from smoothride.vehicles import QuarterCar

#: the inputs the Response view offers
INPUT_KINDS = ("step", "bump", "sine", "iso8608", "profile")
#: ISO 8608 road classes
ROAD_CLASSES = tuple("ABCDEFGH")
#: the largest profile CSV accepted from the browser [bytes]
MAX_PROFILE_BYTES = 20_000_000
#: the signals plotted, with their axis labels
PLOTTED = {
    "body_acceleration": "body acceleration [m/s^2]",
    "body_jerk": "body jerk [m/s^3]",
    "suspension_travel": "suspension travel [m]",
    "valve_opening": "valve opening [m]",
}


@dataclass(frozen=True)
class InputChoice:
    """The Response view's input: its kind and its controls' texts (with units, as on the command line).

    Attributes
    ----------
    kind : str
        One of :data:`INPUT_KINDS`.
    height, length, speed, amplitude, frequency, duration : str
        The controls' texts (``"1 in"``, ``"20 mph"``, ``"18 rad/s"``, ``"10 s"``); ``speed`` is the bump's.
    road_speed : str
        The speed on the ISO 8608 road and along a distance profile (``"80 km/h"``).
    road_class : str
        ISO 8608 class, ``A`` .. ``H``.
    seed : int
        Seed of the ISO 8608 road.
    profile : SampledProfile or None
        The uploaded profile, already read.
    """

    kind: str = "step"
    height: str = "1 in"
    length: str = "1 ft"
    speed: str = "20 mph"
    road_speed: str = "80 km/h"
    amplitude: str = "1 in"
    frequency: str = "18 rad/s"
    duration: str = "10 s"
    road_class: str = "C"
    seed: int = 0
    profile: SampledProfile | None = None


def road_for(choice: InputChoice):
    """The road and duration of ``choice``: a step, bump or sine read as ``smoothride simulate`` reads its
    options (:func:`smoothride.commands._roads.option_road`), an :class:`~smoothride.roads.iso8608.ISO8608Road`
    or the uploaded profile.

    Parameters
    ----------
    choice : InputChoice
        The input's kind and controls.

    Returns
    -------
    road : Step, SquareBump, Sine or SampledProfile
        The input.
    duration : float
        How long to simulate it [s]: 1.3 s for the step and the bump, the duration control for the sine
        and the ISO 8608 road, the profile's length for a profile.

    Raises
    ------
    ParameterError
        For a value that does not parse, or a profile not yet uploaded.
    """
    kind = choice.kind
    if kind == "step":
        return option_road("step", {"height": choice.height}), DEFAULT_DURATION
    if kind == "bump":
        values = {"height": choice.height, "length": choice.length, "speed": choice.speed}
        return option_road("bump", values), DEFAULT_DURATION
    if kind == "sine":
        road = option_road("sine", {"amplitude": choice.amplitude, "angular_frequency": choice.frequency})
        return road, positive("--duration", quantity(choice.duration, "s", "--duration"), "s")
    if kind == "iso8608":
        duration = positive("--duration", quantity(choice.duration, "s", "--duration"), "s")
        speed = quantity(choice.road_speed, "m/s", "--speed")
        return ISO8608Road(choice.road_class).profile(speed, duration, choice.seed), duration
    if kind == "profile":
        if choice.profile is None:
            raise ParameterError("--input profile needs a profile CSV: upload one")
        return choice.profile, default_duration(choice.profile)
    raise ParameterError(f"input = {kind!r} must be one of {', '.join(INPUT_KINDS)}")


def profile_from_upload(data: bytes | None, filename: str, speed: str | float | None = None) -> SampledProfile:
    """Read an uploaded profile CSV in memory, with the checks of ``smoothride simulate --profile``.

    The same format and messages as :func:`smoothride.roads.inputs.read_profile_csv` (both read the text
    with :func:`smoothride.roads.inputs.profile_from_text`: a header naming the units, ``time [s],height [m]``
    or ``distance [ft],height [in]``, then two columns); nothing is written to disk.  An empty upload
    (no bytes, or none at all) gets the message of a file too short.

    Parameters
    ----------
    data : bytes or None
        The file's content.
    filename : str
        Its name, for messages.
    speed : str, float or None
        Forward speed for a distance profile (text with units, read as ``--speed``; blank: none; or SI) [m/s].

    Returns
    -------
    SampledProfile
        The profile in time, SI.

    Raises
    ------
    ConfigError
        When the file is too large, not UTF-8, too short, or a unit or row cannot be read.
    ParameterError
        When the speed does not parse, or the samples make no profile (times not increasing).
    """
    data = data or b""
    if len(data) > MAX_PROFILE_BYTES:
        raise ConfigError(f"profile {filename}: {len(data)} bytes, more than the {MAX_PROFILE_BYTES} accepted")
    text = _utf8(data, "profile", filename)
    if isinstance(speed, str):
        speed = quantity(speed, "m/s", "--speed") if speed.strip() else None
    return profile_from_text(text, filename, speed)


def ride(cars: dict[str, QuarterCar], road, duration: float) -> dict:
    """Every car on ``road`` for ``duration`` (:func:`smoothride.simulation.simulate`, RK4).

    Parameters
    ----------
    cars : dict of str to QuarterCar
        The cars by name.
    road : road
        The input.
    duration : float
        Simulated time [s].

    Returns
    -------
    dict of str to Response
        The runs by name.
    """
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return {name: simulate(car, road, duration, label=name) for name, car in cars.items()}


#: the metrics table's columns, with units
METRIC_COLUMNS = ("peak jerk [m/s^3]", "rms jerk [m/s^3]", "peak acceleration [m/s^2]", "overshoot [%]",
                  "ISO 2631-1 a_w [m/s^2]", "tyre-load ratio [-]")


def metrics_rows(responses: dict, cars: dict[str, QuarterCar]) -> list[tuple]:
    """The metrics table: per car, peak and rms jerk, peak acceleration, overshoot, a_w and tyre-load ratio.

    The tyre-load ratio is the peak dynamic tire force over the static tire load, max|F_t - (m1 + m2) g| /
    ((m1 + m2) g); a_w is ISO 2631-1's Wk-weighted r.m.s. of the body acceleration
    (:func:`smoothride.comfort.ride.ride_metrics`).

    Parameters
    ----------
    responses : dict of str to Response
        The runs by name.
    cars : dict of str to QuarterCar
        The cars that ran (their static tire loads).

    Returns
    -------
    list of tuple
        ``(name, *values)`` per car, the values in the units of :data:`METRIC_COLUMNS`.
    """
    from smoothride.comfort.ride import ride_metrics

    rows = []
    for name, r in responses.items():
        s, static = r.summary(), cars[name].static_tire_load
        m = ride_metrics(r, static)
        tire = float(np.max(np.abs(r["tire_force"] - static))) / static
        rows.append((name, s.peak_jerk, s.rms_jerk, s.peak_acceleration, s.overshoot_percent, m.weighted_rms, tire))
    return rows


def plotted_columns(response, max_points: int = 4000, signals=tuple(PLOTTED)) -> dict[str, np.ndarray]:
    """The plotted signals of ``response`` on a shared time column, thinned to at most about ``max_points``
    samples for the browser while keeping every local extreme of every signal.

    The run is cut into ``max_points / (2 n_signals)`` buckets; each keeps the samples where any signal
    has its minimum or maximum within the bucket, so every peak the metrics report is on the plot.

    Parameters
    ----------
    response : Response
        A quarter-car run.
    max_points : int
        About how many samples to keep (runs with fewer are kept whole).
    signals : sequence of str
        The signals to keep (those the run has); the default :data:`PLOTTED`.

    Returns
    -------
    dict of str to ndarray
        ``t`` [s] and each of ``signals`` the run has [in the units of its label].
    """
    names = [name for name in signals if name in response.signals]
    t = np.asarray(response.time)
    columns = {name: np.asarray(response[name]) for name in names}
    n = t.size
    if n <= max_points:
        return {"t": t, **columns}
    buckets = max(1, max_points // (2 * len(names)))
    width = -(-n // buckets)
    keep = [np.array([0, n - 1])]
    for y in columns.values():
        padded = np.full(buckets * width, np.nan)
        padded[:n] = y
        rows = padded.reshape(buckets, width)
        valid = ~np.all(np.isnan(rows), axis=1)
        offsets = np.arange(buckets)[valid] * width
        keep += [offsets + np.nanargmin(rows[valid], axis=1), offsets + np.nanargmax(rows[valid], axis=1)]
    index = np.unique(np.concatenate(keep))
    return {"t": t[index], **{name: y[index] for name, y in columns.items()}}


def figures_png(responses: dict, title: str = "") -> bytes:
    """The four plotted signals of ``responses`` as one PNG (matplotlib, in memory).

    Parameters
    ----------
    responses : dict of str to Response
        The runs by name.
    title : str
        The figure's title.

    Returns
    -------
    bytes
        The PNG file's content.
    """
    from matplotlib.figure import Figure

    fig = Figure(figsize=(11, 7), dpi=100, layout="constrained")
    axes = fig.subplots(2, 2, sharex=True).ravel()
    for ax, (signal, label) in zip(axes, PLOTTED.items()):
        for name, r in responses.items():
            if signal in r.signals:
                ax.plot(r.time, r[signal], label=name, lw=1.2 if name == DESIGNED else 0.9)
        ax.set_ylabel(label)
        ax.grid(alpha=0.3)
    for ax in axes[2:]:
        ax.set_xlabel("time [s]")
    axes[0].legend(fontsize=8)
    if title:
        fig.suptitle(title)
    buffer = io.BytesIO()
    fig.savefig(buffer, format="png")
    return buffer.getvalue()


def describe_input(choice: InputChoice) -> str:
    """A short name of the input, for titles.

    Parameters
    ----------
    choice : InputChoice
        The input.

    Returns
    -------
    str
        E.g. ``"step 1 in"``, ``"bump 1 in x 1 ft at 20 mph"``.
    """
    return {
        "step": f"step {choice.height}",
        "bump": f"bump {choice.height} x {choice.length} at {choice.speed}",
        "sine": f"sine {choice.amplitude} at {choice.frequency}, {choice.duration}",
        "iso8608": f"ISO 8608 class {choice.road_class} at {choice.road_speed}, {choice.duration}",
        "profile": "uploaded profile",
    }.get(choice.kind, choice.kind)
