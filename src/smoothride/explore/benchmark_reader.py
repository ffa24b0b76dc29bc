"""The damper-concepts benchmark's document read back for the Concepts view: :class:`BenchmarkResults`
checks a ``benchmark.json`` (a file, an upload or a run computed here) and answers the view's questions:
its roads and concepts, each concept's Pareto front (tyre-load ratio [-] against a_w [m/s^2] or VDV
[m/s^1.75]), the reference damper's point, a front point's parameters and measures, and the car it ran on.
"""

from __future__ import annotations

from dataclasses import dataclass

from smoothride.errors import ConfigError, ParameterError
from smoothride.explore.common import _utf8, format_metric
from smoothride.vehicles import QuarterCar

#: the largest benchmark.json accepted from the browser [bytes]
MAX_BENCHMARK_BYTES = 100_000_000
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
