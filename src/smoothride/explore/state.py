"""What the explorer computes, in plain Python (no Panel): the design from the controls, the runs on
the chosen input, the metrics table, the TOML export and the figures; for the Concepts view, the
benchmark's fronts (read, or computed here with progress) and a picked point simulated again.

The views (:mod:`smoothride.explore.views`) only read controls, call these functions and show what
they return; every number comes from the library (the design procedure, the kernel, the metrics).
"""

from __future__ import annotations

import io
import math
import warnings
from dataclasses import dataclass, replace
from typing import TYPE_CHECKING

import numpy as np

from smoothride.cars import design_inputs
from smoothride.dampers import OrificeDamper
from smoothride.design.equations import AREA_RATIO
from smoothride.design.procedure import ValveDesign, design_valve
from smoothride.design.toml_io import write_cars_toml
from smoothride.errors import ConfigError, ParameterError
from smoothride.response import TimeResponse
from smoothride.roads.inputs import SampledProfile, profile_from_text
from smoothride.roads.iso8608 import iso8608_road
from smoothride.roads.registry import DEFAULT_DURATION, default_duration, input_road
from smoothride.simulation import simulate
from smoothride.units import INCH, quantity
from smoothride.validation import positive
from smoothride.vehicles import QuarterCar

if TYPE_CHECKING:  # the benchmark is imported when the Concepts view first needs it
    from smoothride.benchmark.measures import Measures

#: the name of the designed car in plots, tables and the TOML export
DESIGNED = "inertial valve (designed)"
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


def one_line(exc: BaseException) -> str:
    """The message the CLI prints for ``exc``: ``ErrorType: message``, on one line.

    Parameters
    ----------
    exc : BaseException
        The error.

    Returns
    -------
    str
        ``ErrorType: message`` with newlines folded.
    """
    text = " ".join(str(exc).split())
    return f"{type(exc).__name__}: {text}" if text else type(exc).__name__


def optional_quantity(text: str | None, si_unit: str, name: str) -> float | None:
    """A control's text as a quantity in ``si_unit``, ``None`` when it is blank (the equation's value).

    Parameters
    ----------
    text : str or None
        What the user typed, e.g. ``"0.3 in"``; a bare number is SI.
    si_unit : str
        The SI unit, in pint's spelling.
    name : str
        The control's name in messages (the CLI's option where there is one, ``--travel``).

    Returns
    -------
    float or None
        The value [``si_unit``], or ``None`` for a blank control.

    Raises
    ------
    ParameterError
        When the text does not parse or has the wrong dimension.
    """
    if text is None or not str(text).strip():
        return None
    return quantity(str(text).strip(), si_unit, name)


@dataclass(frozen=True)
class DesignChoice:
    """What the design controls say (SI); ``None`` takes the design procedure's value.

    Attributes
    ----------
    natural_frequency : float or None
        Valve natural frequency omega_n [rad/s]; ``None``: eq. 2.14.
    area_ratio : float
        Av_max / Ac [-].
    orifice_area : float or None
        Fixed orifice area Ac [m^2]; ``None``: eq. 2.13.
    travel : float or None
        Valve travel r_max [m]; ``None``: the A2/omega_n^2 needed.
    valve_mass : float or None
        Valve mass M [kg]; ``None``: the thesis's valve.
    design_step : float
        Design step s_t [m].
    """

    natural_frequency: float | None = None
    area_ratio: float = AREA_RATIO
    orifice_area: float | None = None
    travel: float | None = None
    valve_mass: float | None = None
    design_step: float = INCH


@dataclass(frozen=True)
class Workbench:
    """The vehicle the explorer designs for and the conventional cars it is compared with.

    Attributes
    ----------
    car : QuarterCar
        The vehicle with the reference damper.
    reference : OrificeDamper
        The conventional damper matched by eq. 2.13.
    others : dict of str to QuarterCar
        The reference dampers overlaid on the plots, by name.
    source : str
        Where the vehicle came from (the TOML file, or the thesis's medium car).
    path : str or None
        The TOML file, ``None`` for the thesis car (the car a benchmark computed here runs on).
    benchmark : BenchmarkResults or None
        The benchmark the Concepts view opens with (``--benchmark``).
    """

    car: QuarterCar
    reference: OrificeDamper
    others: dict
    source: str
    path: str | None = None
    benchmark: BenchmarkResults | None = None

    @classmethod
    def load(cls, vehicle=None, benchmark=None) -> Workbench:
        """The vehicle of ``vehicle`` (a TOML file, see :func:`smoothride.cars.design_inputs`) or the thesis car.

        Parameters
        ----------
        vehicle : path or None
            A TOML file with a ``[vehicle]`` table and a conventional damper; ``None``: the thesis's
            medium car against shock #3.
        benchmark : path or None
            A ``benchmark.json`` of ``smoothride benchmark`` for the Concepts view (:meth:`BenchmarkResults.read`).

        Returns
        -------
        Workbench
            The car, the reference damper, the cars compared and the benchmark.

        Raises
        ------
        ConfigError
            When the vehicle's file or the benchmark cannot be read.
        """
        car, reference, others = design_inputs(vehicle, None)
        results = BenchmarkResults.read(benchmark) if benchmark is not None else None
        return cls(car, reference, dict(others), str(vehicle) if vehicle else "the thesis's medium car, shock #3",
                   str(vehicle) if vehicle else None, results)

    def vehicle_rows(self) -> list[tuple[str, float, str]]:
        """(parameter, SI value, SI unit) of the vehicle, for the Design view.

        Returns
        -------
        list of (str, float, str)
            Masses, rates and gravity [in the unit that follows each].
        """
        c = self.car
        return [("sprung mass m1", c.sprung_mass, "kg"), ("unsprung mass m2", c.unsprung_mass, "kg"),
                ("suspension rate k", c.suspension_rate, "N/m"), ("tire rate Kt", c.tire_rate, "N/m"),
                ("gravity g", c.gravity, "m/s^2"), ("reference piston area A", self.reference.piston_area, "m^2")]

    def design(self, choice: DesignChoice) -> tuple[ValveDesign, list[str]]:
        """The valve designed by :func:`smoothride.design.procedure.design_valve` for ``choice``.

        An ``orifice_area`` of its own replaces eq. 2.13's Ac (and Av_max = ratio x Ac with it); the
        valve's sizing does not depend on Ac.

        Parameters
        ----------
        choice : DesignChoice
            The controls' values.

        Returns
        -------
        design : ValveDesign
            The design.
        notes : list of str
            Its warnings (eq. 2.14 ranges, the frequency floor).

        Raises
        ------
        ParameterError
            For a value the design procedure refuses (a travel that hangs the valve open, eq. 2.18).
        """
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")  # the design's own range warnings come back in d.warnings
            d = design_valve(self.car, self.reference, design_step=choice.design_step, area_ratio=choice.area_ratio,
                             travel=choice.travel, valve_mass=choice.valve_mass,
                             natural_frequency=choice.natural_frequency)
        if choice.orifice_area is not None:
            ac = positive("Ac", choice.orifice_area, "m^2")
            area = d.area_ratio * ac
            d = replace(d, orifice_area=ac, max_area=area, valve=replace(d.valve, max_area=area),
                        sources=dict(d.sources, orifice_area="chosen"))
        return d, list(d.warnings)

    def cars(self, design: ValveDesign) -> dict[str, QuarterCar]:
        """The designed car first, then the reference cars.

        Parameters
        ----------
        design : ValveDesign
            The design.

        Returns
        -------
        dict of str to QuarterCar
            The cars by name.
        """
        return {DESIGNED: design.designed_car, **self.others}


def design_sheet(design: ValveDesign) -> list[tuple[str, str, str, str]]:
    """The design sheet as text rows: parameter, value, SI unit, source.

    Parameters
    ----------
    design : ValveDesign
        The design.

    Returns
    -------
    list of (str, str, str, str)
        One row per parameter of :meth:`ValveDesign.rows`, the value to four significant figures.
    """
    return [(name, f"{value:.4g}", unit, source) for name, value, unit, source in design.rows()]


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
    """The road and duration of ``choice``, through the same registry as ``smoothride simulate``.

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
        return input_road("step", {"height": choice.height}, labels={"height": "--height"}), DEFAULT_DURATION
    if kind == "bump":
        values = {"height": choice.height, "length": choice.length, "speed": choice.speed}
        return input_road("bump", values, labels={k: f"--{k}" for k in values}), DEFAULT_DURATION
    if kind == "sine":
        road = input_road("sine", {"amplitude": choice.amplitude, "angular_frequency": choice.frequency},
                          labels={"amplitude": "--amplitude", "angular_frequency": "--frequency"})
        return road, positive("--duration", quantity(choice.duration, "s", "--duration"), "s")
    if kind == "iso8608":
        duration = positive("--duration", quantity(choice.duration, "s", "--duration"), "s")
        speed = quantity(choice.road_speed, "m/s", "--speed")
        return iso8608_road(choice.road_class, speed, duration, choice.seed), duration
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
        Forward speed for a distance profile (text with units, or SI) [m/s].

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
    return profile_from_text(_utf8(data, "profile", filename), filename, speed)


def _utf8(data: bytes, what: str, filename: str) -> str:
    try:
        return data.decode("utf-8")
    except UnicodeDecodeError:
        raise ConfigError(f"{what} {filename}: not UTF-8 text") from None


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


def format_metric(value: float) -> str:
    """A metric as the table shows it: four significant figures, a dash for NaN.

    Parameters
    ----------
    value : float
        The metric [in its column's unit].

    Returns
    -------
    str
        The text.
    """
    return "-" if not math.isfinite(value) else f"{value:.4g}"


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


def design_toml(design: ValveDesign, others: dict[str, QuarterCar]) -> str:
    """The design, with the reference dampers, as a TOML file that ``smoothride simulate`` reads.

    Parameters
    ----------
    design : ValveDesign
        The design.
    others : dict of str to QuarterCar
        The reference cars, written as further damper tables.

    Returns
    -------
    str
        The TOML text (SI, full precision), the designed damper first.
    """
    header = (f"Inertial-valve damper designed in smoothride explore: omega_n = {design.natural_frequency:.6g} rad/s, "
              f"Av_max/Ac = {design.area_ratio:.6g}, Ac = {design.orifice_area:.6g} m^2.\n"
              "Run it with: smoothride simulate THIS_FILE.toml")
    return write_cars_toml({DESIGNED: design.designed_car, **others}, header)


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



# ---- the Concepts view: the damper-concepts benchmark's Pareto fronts ------------------------------

#: the largest benchmark.json accepted from the browser [bytes]
MAX_BENCHMARK_BYTES = 100_000_000
#: the signals of a tuned concept's time response, with their axis labels
CONCEPT_SIGNALS = {name: PLOTTED[name] for name in ("body_acceleration", "body_jerk", "suspension_travel")}
#: what a front point's table shows beside its parameters
POINT_MEASURES = ("comfort_weighted_rms", "vibration_dose_value", "tire_load_ratio", "peak_travel", "rms_jerk",
                  "peak_jerk", "liftoff_fraction")
_COMFORT_NAMES = {"comfort_weighted_rms": "ISO 2631-1 a_w", "vibration_dose_value": "ISO 2631-1 VDV"}


@dataclass(frozen=True)
class BenchmarkResults:
    """A damper-concepts benchmark as the Concepts view reads it: the document of ``smoothride benchmark``
    (``--out DIR``'s ``benchmark.json``, or ``--json``) and where it came from.

    Attributes
    ----------
    document : dict
        The document (:func:`smoothride.benchmark.run_benchmark`, as JSON holds it).
    source : str
        The file it was read from, or how it was computed.
    car : QuarterCar or None
        The car it ran on, when known; ``None``: rebuilt from the document's ``car`` table when a point
        is re-simulated (:func:`smoothride.benchmark.run.document_car`).
    """

    document: dict
    source: str
    car: QuarterCar | None = None

    @classmethod
    def from_text(cls, text: str, source: str) -> BenchmarkResults:
        """Read the JSON text of a benchmark document.

        Parameters
        ----------
        text : str
            The JSON.
        source : str
            Its file's name, for messages.

        Returns
        -------
        BenchmarkResults
            The document, checked to have the fields the view reads.

        Raises
        ------
        ConfigError
            When it is not JSON or lacks ``car``, ``concepts``, ``fronts`` or ``settings.roads``, or a
            front names a road the settings do not list.
        """
        import json

        try:
            doc = json.loads(text)
        except ValueError as exc:
            raise ConfigError(f"benchmark {source}: not JSON ({exc})") from None
        if not isinstance(doc, dict):
            raise ConfigError(f"benchmark {source}: a JSON object is needed, got {type(doc).__name__}")
        missing = [k for k in ("car", "concepts", "fronts", "settings") if k not in doc]
        if missing or not isinstance(doc["settings"], dict) or "roads" not in doc["settings"]:
            raise ConfigError(f"benchmark {source}: no {(missing or ['settings.roads'])[0]!r}; the benchmark.json "
                              "of smoothride benchmark --out DIR (or its --json output) is needed")
        keys = {r.get("key") for r in doc["settings"]["roads"]}
        for front in doc["fronts"]:
            if front.get("key") not in keys or "concept" not in front or "points" not in front:
                raise ConfigError(f"benchmark {source}: a front of road {front.get('key')!r} is not one of the "
                                  f"settings' roads ({', '.join(sorted(map(str, keys)))}) or lacks its concept "
                                  "or points")
        return cls(doc, source)

    @classmethod
    def from_upload(cls, data: bytes | None, filename: str) -> BenchmarkResults:
        """Read an uploaded ``benchmark.json`` in memory (nothing is written to disk).

        Parameters
        ----------
        data : bytes or None
            The file's content.
        filename : str
            Its name, for messages.

        Returns
        -------
        BenchmarkResults
            The document.

        Raises
        ------
        ConfigError
            When it is empty, too large, not UTF-8 or not a benchmark document.
        """
        data = data or b""
        if not data:
            raise ConfigError(f"benchmark {filename}: the file is empty")
        if len(data) > MAX_BENCHMARK_BYTES:
            raise ConfigError(f"benchmark {filename}: {len(data)} bytes, more than the {MAX_BENCHMARK_BYTES} "
                              "accepted")
        return cls.from_text(_utf8(data, "benchmark", filename), filename)

    @classmethod
    def read(cls, path) -> BenchmarkResults:
        """Read a ``benchmark.json`` file (``smoothride explore --benchmark PATH``).

        Parameters
        ----------
        path : str or path-like
            The file.

        Returns
        -------
        BenchmarkResults
            The document.

        Raises
        ------
        ConfigError
            When the file cannot be read or is not a benchmark document.
        """
        from smoothride.units import read_text_file

        return cls.from_text(read_text_file(path, "benchmark"), str(path))

    @property
    def concepts(self) -> list[str]:
        """The concepts' names, in the document's order (one colour each).

        Returns
        -------
        list of str
            The names.
        """
        names = [c["name"] for c in self.document["concepts"]]
        return names + sorted({f["concept"] for f in self.document["fronts"]} - set(names))

    def roads(self) -> dict[str, str]:
        """The road cases that have a front, as the road selector shows them.

        Returns
        -------
        dict of str to str
            Label (``iso8608:C at 80 km/h, 2 seeds``) -> road key (``iso8608:C@80km/h``).
        """
        with_front = {f["key"] for f in self.document["fronts"]}
        out = {}
        for r in self.document["settings"]["roads"]:
            if r["key"] in with_front:
                seeds = len(r.get("seeds", [0]))
                label = f"{r['road']} at {r['speed_m_s'] * 3.6:.0f} km/h" + (f", {seeds} seeds" if seeds > 1 else "")
                out[label] = r["key"]
        return out

    def road(self, key: str) -> dict:
        """The settings' row of the road case ``key``: ``spec``, ``speed_m_s``, ``duration_s``, ``seeds``, ``comfort``.

        Parameters
        ----------
        key : str
            The road key.

        Returns
        -------
        dict
            The row.

        Raises
        ------
        ParameterError
            For a key that is not one of the benchmark's roads.
        """
        for r in self.document["settings"]["roads"]:
            if r["key"] == key:
                return r
        raise ParameterError(f"road = {key!r} is not one of the benchmark's roads ({', '.join(self.roads().values())})")

    def comfort(self, key: str) -> tuple[str, str]:
        """The comfort measure the road's fronts rank by and its axis label.

        Parameters
        ----------
        key : str
            The road key.

        Returns
        -------
        measure : str
            ``comfort_weighted_rms`` (a_w) or ``vibration_dose_value`` (VDV).
        label : str
            E.g. ``ISO 2631-1 a_w [m/s^2]``.
        """
        measure = self.road(key).get("comfort", "comfort_weighted_rms")
        unit = self.document.get("units", {}).get(measure, "m/s^2" if measure == "comfort_weighted_rms" else "m/s^1.75")
        return measure, f"{_COMFORT_NAMES.get(measure, measure)} [{unit}]"

    def front_columns(self, key: str) -> dict[str, dict[str, list]]:
        """Every concept's front on road ``key``, as the fronts plot's columns.

        Parameters
        ----------
        key : str
            The road key.

        Returns
        -------
        dict of str to dict of str to list
            Per concept (those with a front point): ``point`` (its index on the front), ``tire_load_ratio``
            (r.m.s. dynamic tyre load over the static load) [-], ``comfort`` (the road's comfort measure)
            [m/s^2 or m/s^1.75] and ``peak_travel`` [m], by increasing tyre load; points with a missing
            measure are left out.
        """
        measure, _ = self.comfort(key)
        out: dict[str, dict[str, list]] = {}
        for front in self.document["fronts"]:
            if front["key"] != key:
                continue
            kept = [(i, p) for i, p in enumerate(front["points"])
                    if p.get(measure) is not None and p.get("tire_load_ratio") is not None]
            if kept:
                out[front["concept"]] = {"point": [i for i, _ in kept],
                                         "tire_load_ratio": [p["tire_load_ratio"] for _, p in kept],
                                         "comfort": [p[measure] for _, p in kept],
                                         "peak_travel": [p.get("peak_travel") for _, p in kept]}
        return out

    def reference_point(self, key: str) -> tuple[float, float] | None:
        """The reference damper's (tyre load ratio [-], comfort) on road ``key``, if the document has it.

        Parameters
        ----------
        key : str
            The road key.

        Returns
        -------
        tuple of float or None
            Its place on the fronts plot [-, unit of the comfort measure].
        """
        ref = self.document.get("reference", {}).get(key)
        measure, _ = self.comfort(key)
        if not ref or ref.get(measure) is None or ref.get("tire_load_ratio") is None:
            return None
        return float(ref["tire_load_ratio"]), float(ref[measure])

    def point(self, key: str, concept: str, index: int) -> dict:
        """The front point ``index`` of ``concept`` on road ``key``: its measures and ``parameters``.

        Parameters
        ----------
        key : str
            The road key.
        concept : str
            The concept's name.
        index : int
            The point's index on the concept's front.

        Returns
        -------
        dict
            The point as the document holds it.

        Raises
        ------
        ParameterError
            When there is no such point.
        """
        for front in self.document["fronts"]:
            if front["key"] == key and front["concept"] == concept:
                if 0 <= index < len(front["points"]):
                    return front["points"][index]
                raise ParameterError(f"point = {index} must be below {len(front['points'])}, the points of "
                                     f"{concept}'s front on {key}")
        raise ParameterError(f"concept = {concept!r} has no front on {key}")

    def parameter_rows(self, concept: str, point: dict) -> list[tuple[str, str, str]]:
        """The tuned parameters of ``point`` as text rows: parameter, value, SI unit.

        Parameters
        ----------
        concept : str
            The concept's name (its parameters' units).
        point : dict
            A front point (:meth:`point`).

        Returns
        -------
        list of (str, str, str)
            One row per parameter, the value to six significant figures.
        """
        units: dict = next((c.get("parameter_units", {}) for c in self.document["concepts"] if c["name"] == concept),
                           {})
        return [(name, f"{value:.6g}", units.get(name, "")) for name, value in point["parameters"].items()]

    def measure_rows(self, point: dict) -> list[tuple[str, str, str]]:
        """The benchmark's measures of ``point`` (mean over the road's seeds): measure, value, SI unit.

        Parameters
        ----------
        point : dict
            A front point.

        Returns
        -------
        list of (str, str, str)
            The measures of :data:`POINT_MEASURES` it has.
        """
        units = self.document.get("units", {})
        return [(name, format_metric(float(point[name])) if point[name] is not None else "-", units.get(name, ""))
                for name in POINT_MEASURES if name in point]

    def vehicle(self) -> QuarterCar:
        """The car the benchmark ran on, with its reference damper.

        Returns
        -------
        QuarterCar
            :attr:`car`, or the car rebuilt from the document (:func:`smoothride.benchmark.run.document_car`).

        Raises
        ------
        ConfigError
            When the document's car cannot be rebuilt (a car file no longer there, or changed).
        """
        if self.car is not None:
            return self.car
        from smoothride.benchmark.run import document_car

        return document_car(self.document["car"])


@dataclass(frozen=True)
class ConceptRun:
    """A tuned concept re-simulated on its road, beside the reference damper.

    Attributes
    ----------
    concept : str
        The concept's name.
    key : str
        The road key.
    seed : int
        The road's seed.
    response : Response
        The tuned concept's run.
    reference : Response
        The reference damper's run on the same road.
    measures : Measures
        The benchmark's measures of this run (:func:`smoothride.benchmark.measures.run_measures`).
    """

    concept: str
    key: str
    seed: int
    response: TimeResponse
    reference: TimeResponse
    measures: Measures


def concept_run(results: BenchmarkResults, key: str, concept: str, index: int, seed: int | None = None) -> ConceptRun:
    """Re-simulate front point ``index`` of ``concept`` on road ``key``, through the benchmark's own functions:
    the concept's damper from its parameters (:func:`smoothride.benchmark.tuning.concept_of`), the road from
    its spec, speed, duration and seed (:class:`smoothride.benchmark.roads.RoadCase`) and
    :func:`smoothride.simulation.simulate`, as the benchmark ran it.

    Parameters
    ----------
    results : BenchmarkResults
        The benchmark.
    key : str
        The road key.
    concept : str
        The concept's name.
    index : int
        The point's index on the concept's front.
    seed : int or None
        One of the road's seeds; ``None``: its first.

    Returns
    -------
    ConceptRun
        The run, the reference's and the measures (on a road of one seed they equal the point's).

    Raises
    ------
    ParameterError
        For a seed the road does not have, or a point that makes no damper.
    ConfigError
        When the benchmark's car cannot be rebuilt.
    """
    from smoothride.benchmark.measures import run_measures
    from smoothride.benchmark.roads import RoadCase
    from smoothride.benchmark.tuning import concept_of

    point = results.point(key, concept, index)
    row = results.road(key)
    seeds = tuple(int(s) for s in row.get("seeds", [0]))
    seed = seeds[0] if seed is None else int(seed)
    if seed not in seeds:
        raise ParameterError(f"seed = {seed} must be one of the road's seeds ({', '.join(map(str, seeds))})")
    case = RoadCase(row["road"], row["spec"], float(row["speed_m_s"]), float(row["duration_s"]), seeds,
                    row.get("comfort", "comfort_weighted_rms"))
    car = results.vehicle()
    tuned = car.with_damper(concept_of(car, concept).build(point["parameters"]))
    road = case.road(seed)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        response = simulate(tuned, road, case.duration, label=concept)
        reference = simulate(car, road, case.duration, label="reference")
    return ConceptRun(concept, key, seed, response, reference, run_measures(response, tuned))


def concept_names() -> tuple[str, ...]:
    """The benchmark's damper concepts, in its tables' order (:data:`smoothride.benchmark.concepts.CONCEPT_NAMES`).

    Returns
    -------
    tuple of str
        The names.
    """
    from smoothride.benchmark.concepts import CONCEPT_NAMES

    return CONCEPT_NAMES


def benchmark_stages() -> int:
    """How many progress lines :func:`smoothride.benchmark.run_benchmark` prints in process: one for the
    reference damper's runs, one per concept tuned.

    Returns
    -------
    int
        1 + the number of concepts.
    """
    return 1 + len(concept_names())


def compute_benchmark(vehicle=None, settings=None, progress=None) -> BenchmarkResults:
    """Run the damper-concepts benchmark here (``smoothride benchmark --quick`` by default), reporting progress.

    Parameters
    ----------
    vehicle : path or None
        A car TOML (as ``smoothride benchmark CAR``); ``None``: the thesis's medium car, shock #3.
    settings : BenchmarkSettings or None
        Roads and effort; ``None``: :func:`smoothride.benchmark.quick_settings` (about a minute on 2 cores).
    progress : callable or None
        Called as ``progress(share, line)`` as each stage ends: the share of the stages done [-] and
        the benchmark's line (the reference damper's runs, then each concept tuned).

    Returns
    -------
    BenchmarkResults
        The document as ``benchmark.json`` holds it (non-finite numbers as null), with its car.
    """
    import json

    from smoothride.benchmark import benchmark_car, quick_settings, run_benchmark
    from smoothride.report.text import strict

    car, name = benchmark_car(vehicle)
    settings = settings if settings is not None else quick_settings()
    total, done = benchmark_stages(), [0]

    def say(line: str) -> None:
        done[0] += 1
        if progress is not None:
            progress(min(1.0, done[0] / total), line)

    doc = run_benchmark(car, settings, name, progress=say)
    doc = json.loads(json.dumps(strict(doc), allow_nan=False))
    return BenchmarkResults(doc, f"computed here ({settings.label}, {doc['timing']['total_s']:.0f} s)", car)
