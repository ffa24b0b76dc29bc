"""The Design view's state, in plain Python (no Panel): the vehicle and the reference cars
(:class:`Workbench`), the valve designed from the controls (:class:`DesignChoice`), its design sheet and
its TOML export.

Every number comes from the library: the design procedure (:func:`smoothride.design.procedure.design_valve`)
sizes the valve, SI throughout (areas [m^2], frequencies [rad/s], masses [kg]).
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass, replace

from smoothride.cars import design_inputs
from smoothride.dampers import OrificeDamper
from smoothride.design.equations import AREA_RATIO
from smoothride.design.procedure import ValveDesign, design_valve
from smoothride.design.toml_io import write_cars_toml
from smoothride.explore.benchmark_reader import BenchmarkResults
from smoothride.units import INCH
from smoothride.validation import positive
from smoothride.vehicles import QuarterCar

#: the name of the designed car in plots, tables and the TOML export
DESIGNED = "inertial valve (designed)"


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
