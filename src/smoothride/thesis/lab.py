"""The thesis's laboratory rig (Chapter III): a 1/20-scale quarter car with a real damper.

Masses, springs, piston and holes are as printed; the damper's Cv and Cb follow from its
geometry and oil (eqs. 2.3-2.4) with the measured corrections of eq. 3.1 (0.92 viscous, 0.79
Bernoulli); Coulomb friction 1 lb as in the thesis's computer solution.  Choices we make where
the thesis is silent (stated in the report):

- Oil density 870 kg/m^3 for every oil (typical of mineral oils at 80 F; not printed).
- Hole length L = 7 D ("L/D approximately seven").
- The rig's valve mass, spring and preload are not given.  We derive them with the thesis's own
  design procedure (:func:`smoothride.design.procedure.design_valve`) against the same damper
  with its valve fixed (so eq. 2.13 returns the fixed holes), with Av_max = 0.196 in^2 as
  printed, a 1-inch design step, and the medium car's valve mass; eq. 2.14 is far outside its
  ranges for this rig (Kt = 70 lb/in, m2 = 0.044 lb s^2/in), which the design records.
"""

from __future__ import annotations

import statistics
import warnings
from dataclasses import dataclass, replace

from smoothride.dampers import InertialValveDamper, OrificeDamper
from smoothride.design.equations import DesignRangeWarning
from smoothride.design.procedure import design_valve
from smoothride.roads import Ramp
from smoothride.simulation import simulate
from smoothride.thesis.data import RAMP_TESTS, VISCOSITY_REYN, RampRow
from smoothride.units import INCH, quantity
from smoothride.vehicles import QuarterCar

#: the rig as printed (Chapter III, "Two Degree of Freedom Model")
RIG_IPS = {
    "sprung_mass": "0.1505 lbf*s^2/in",
    "unsprung_mass": "0.044 lbf*s^2/in",
    "suspension_rate": "15.5 lbf/in",
    "tire_rate": "70 lbf/in",
}
PISTON_AREA_IPS = "1.72 in^2"
HOLE_DIAMETER_IPS = "0.071 in"
HOLE_LENGTH_OVER_DIAMETER = 7.0
VALVE_MAX_AREA_IPS = "0.196 in^2"
COULOMB_FRICTION_IPS = "1 lbf"
RAMP_VELOCITY_IPS = "15.4 in/s"
#: eq. 3.1: measured over theoretical viscous and Bernoulli forces
VISCOUS_CORRECTION, BERNOULLI_CORRECTION = 0.92, 0.79
#: our assumption (not printed) [kg/m^3]
OIL_DENSITY = 870.0
REYN = 6894.757293168361  # Pa s per lb s/in^2
_SI = {"sprung_mass": "kg", "unsprung_mass": "kg", "suspension_rate": "N/m", "tire_rate": "N/m"}


def conventional_damper(holes: int, oil: str) -> OrificeDamper:
    """The lab damper with its valve fixed: eqs. 2.3-2.4 with eq. 3.1's corrections, 1 lb friction.

    Parameters
    ----------
    holes : int
        Orifice holes of the piston: 24 (Table 1) or 18 (Table 2).
    oil : str
        The oil, a key of :data:`~smoothride.thesis.data.VISCOSITY_REYN`.

    Returns
    -------
    OrificeDamper
        The damper, SI.
    """
    d = quantity(HOLE_DIAMETER_IPS, "m")
    return OrificeDamper.from_geometry(
        piston_area=quantity(PISTON_AREA_IPS, "m^2"),
        holes=holes,
        hole_diameter=d,
        hole_length=HOLE_LENGTH_OVER_DIAMETER * d,
        viscosity=VISCOSITY_REYN[oil] * REYN,
        density=OIL_DENSITY,
        viscous_correction=VISCOUS_CORRECTION,
        bernoulli_correction=BERNOULLI_CORRECTION,
        coulomb_friction=quantity(COULOMB_FRICTION_IPS, "N"),
    )


def rig(damper) -> QuarterCar:
    """The lab's two-degree-of-freedom rig with ``damper``.

    Parameters
    ----------
    damper : Damper
        The damper under test.

    Returns
    -------
    QuarterCar
        The rig's masses and rates (Chapter III), SI.
    """
    rig = {k: quantity(v, _SI[k], k) for k, v in RIG_IPS.items()}
    return QuarterCar(sprung_mass=rig["sprung_mass"], unsprung_mass=rig["unsprung_mass"],
                      suspension_rate=rig["suspension_rate"], tire_rate=rig["tire_rate"], damper=damper)


def lab_valve_design(holes: int, oil: str):
    """The :class:`ValveDesign` of the rig's valve, derived by the thesis's design procedure.

    Its eq. 2.14 range warnings are recorded in the design's ``warnings``, not issued.

    Parameters
    ----------
    holes : int
        Orifice holes of the piston: 24 or 18.
    oil : str
        The oil, a key of :data:`~smoothride.thesis.data.VISCOSITY_REYN`.

    Returns
    -------
    ValveDesign
        The design on the rig, with the conventional damper as reference.
    """
    conventional = conventional_damper(holes, oil)
    ratio = quantity(VALVE_MAX_AREA_IPS, "m^2") / conventional.orifice_area
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", DesignRangeWarning)
        return design_valve(rig(conventional), conventional, area_ratio=ratio)


def inertial_damper(holes: int, oil: str) -> InertialValveDamper:
    """The lab damper with its valve working (valve from :func:`lab_valve_design`).

    Parameters
    ----------
    holes : int
        Orifice holes of the piston: 24 or 18.
    oil : str
        The oil, a key of :data:`~smoothride.thesis.data.VISCOSITY_REYN`.

    Returns
    -------
    InertialValveDamper
        The damper, SI.
    """
    return lab_valve_design(holes, oil).damper


@dataclass(frozen=True)
class RowResult:
    """Measured and simulated values of one ramp test (inch-pound-second, as printed).

    Attributes
    ----------
    row : RampRow
        The measured run.
    simulated : dict of str to float
        The simulated value of each of :attr:`COLUMNS`, in the table's units: overshoot [%],
        accelerations [in/s^2], jerks [in/s^3].
    """

    row: RampRow
    simulated: dict[str, float]

    COLUMNS = ("overshoot_percent", "max_acceleration", "min_acceleration", "max_jerk", "min_jerk")

    def error(self, column: str) -> float:
        """Simulated minus measured, relative to measured [%] (points for overshoot).

        Parameters
        ----------
        column : str
            One of :attr:`COLUMNS`.

        Returns
        -------
        float
            The error [%], or [points of %] for the overshoot.
        """
        measured = getattr(self.row, column)
        if column == "overshoot_percent":
            return self.simulated[column] - measured
        return (self.simulated[column] / measured - 1.0) * 100.0


def simulate_row(row: RampRow, duration: float = 1.5, friction: bool = True) -> RowResult:
    """Simulate one row of Tables 1-2 at its own ramp height (``friction=False``: without the
    damper's Coulomb friction, a sensitivity).

    Parameters
    ----------
    row : RampRow
        The measured run to reproduce.
    duration : float
        Simulated time [s].
    friction : bool
        Keep the damper's Coulomb friction (1 lb).

    Returns
    -------
    RowResult
        The row with its simulated values.
    """
    damper = inertial_damper(row.holes, row.oil) if row.inertial else conventional_damper(row.holes, row.oil)
    if not friction:
        if isinstance(damper, InertialValveDamper):
            damper = replace(damper, orifice=replace(damper.orifice, coulomb_friction=0.0))
        else:
            damper = replace(damper, coulomb_friction=0.0)
    road = Ramp(row.height_in * INCH, quantity(RAMP_VELOCITY_IPS, "m/s"))
    s = simulate(rig(damper), road, duration).summary()
    return RowResult(row, {
        "overshoot_percent": s.overshoot_percent,
        "max_acceleration": s.max_acceleration / INCH,
        "min_acceleration": s.min_acceleration / INCH,
        "max_jerk": s.max_jerk / INCH,
        "min_jerk": s.min_jerk / INCH,
    })


def reproduce_ramp_tables(rows=RAMP_TESTS) -> list[RowResult]:
    """Every row of Tables 1 and 2, simulated.

    Parameters
    ----------
    rows : sequence of RampRow
        The runs; default all of Tables 1-2.

    Returns
    -------
    list of RowResult
        One per row.
    """
    return [simulate_row(r) for r in rows]


def agreement(results: list[RowResult]) -> dict[str, dict[str, float]]:
    """Median and worst absolute error per column (% of measured; points for overshoot).

    Parameters
    ----------
    results : list of RowResult
        From :func:`reproduce_ramp_tables`.

    Returns
    -------
    dict of str to dict
        ``{column: {"median": error, "worst": error}}``, absolute errors [%] ([points of %] for
        the overshoot).
    """
    out = {}
    for col in RowResult.COLUMNS:
        errs = [abs(r.error(col)) for r in results]
        out[col] = {"median": statistics.median(errs), "worst": max(errs)}
    return out


def headline(results: list[RowResult]) -> dict[str, float]:
    """Reduction of peak |jerk| and |acceleration| with the valve, 18 holes and SAE 10W oil.

    The thesis: "a 29 per cent reduction of jerk and a 19 per cent reduction of acceleration".
    Returned for the measured and the simulated runs [%].

    Parameters
    ----------
    results : list of RowResult
        With the conventional and the inertial-valve run of 18 holes and SAE 10W oil.

    Returns
    -------
    dict of str to float
        ``measured_`` and ``simulated_`` reductions of jerk, acceleration and peak |jerk| [%].
    """
    pair = {r.row.inertial: r for r in results if r.row.holes == 18 and r.row.oil == "10W"}
    conv, inert = pair[False], pair[True]

    def reduction(values_c, values_i):
        return (1.0 - values_i / values_c) * 100.0

    def peak(source, kind):
        return max(abs(source[f"max_{kind}"]), abs(source[f"min_{kind}"]))

    measured_c = {c: getattr(conv.row, c) for c in RowResult.COLUMNS}
    measured_i = {c: getattr(inert.row, c) for c in RowResult.COLUMNS}
    return {
        "measured_jerk_reduction": reduction(measured_c["max_jerk"], measured_i["max_jerk"]),
        "measured_acceleration_reduction": reduction(measured_c["max_acceleration"], measured_i["max_acceleration"]),
        "simulated_jerk_reduction": reduction(conv.simulated["max_jerk"], inert.simulated["max_jerk"]),
        "simulated_acceleration_reduction": reduction(conv.simulated["max_acceleration"],
                                                      inert.simulated["max_acceleration"]),
        "measured_peak_jerk_reduction": reduction(peak(measured_c, "jerk"), peak(measured_i, "jerk")),
        "simulated_peak_jerk_reduction": reduction(peak(conv.simulated, "jerk"), peak(inert.simulated, "jerk")),
    }


