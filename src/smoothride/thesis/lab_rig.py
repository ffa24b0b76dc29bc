"""The thesis's lab valve identified from Tables 1-2 (Chapter III), which never describe it.

One valve for every inertial-valve run (the rig had one valve; the holes and the oil changed
between runs): its mass, damping ratio, flow coefficient and full-open area are as
:func:`smoothride.thesis.lab.inertial_damper` assumes them (the medium car's valve mass, zeta = 0.25,
the text's f_v, Av_max = 0.196 in^2 as printed, a weight-balanced preload); its natural
frequency and travel (and, if asked, its preload) are fitted to the measured overshoot, peak
|acceleration| and peak |jerk| of some inertial rows, and the others are predicted.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from smoothride.dampers import InertialValveDamper
from smoothride.identify.fitting import Identification, fit
from smoothride.identify.parameters import with_parameters
from smoothride.identify.records import Run
from smoothride.identify.runs import runs_problem
from smoothride.thesis import lab
from smoothride.thesis.data import RAMP_TESTS
from smoothride.units import INCH, quantity

#: the summary values fitted, as Tables 1-2 give them (peaks: the larger of max and |min|)
FIT_COLUMNS = ("overshoot_percent", "peak_acceleration", "peak_jerk")
#: the valve's fitted parameters by default
VALVE_PARAMETERS = ("valve.natural_frequency", "valve.max_opening")
#: the search box [SI]: 10-150 rad/s; a travel of 0.5 mm to 4 in (the design procedure's)
VALVE_BOUNDS = {"valve.natural_frequency": (10.0, 150.0), "valve.max_opening": (0.0005, 0.1016),
                "valve.preload_force": (0.0, 2.0)}
#: simulated time of each predicted run, as :func:`smoothride.thesis.lab.simulate_row` [s]
DURATION = 1.5
#: and of each fitted run [s]: the first overshoot (the body's period is about 0.6 s) comes within it
FIT_DURATION = 1.0


def inertial_rows(table: int | None = None) -> tuple:
    """The inertial-valve rows of Tables 1-2 (``table``: of that table only).

    Parameters
    ----------
    table : int or None
        1 (24 holes), 2 (18 holes) or None (both).

    Returns
    -------
    tuple of RampRow
        In the printed order.
    """
    return tuple(r for r in RAMP_TESTS if r.inertial and (table is None or r.table == table))


def base_car(row):
    """The rig with ``row``'s holes and oil and the starting valve (the one :mod:`smoothride.thesis.lab` designs
    for 18 holes and SAE 10W; only its natural frequency and travel are fitted).

    Parameters
    ----------
    row : RampRow
        A run of Tables 1-2.

    Returns
    -------
    QuarterCar
        The rig, SI.
    """
    valve = lab.inertial_damper(18, "10W").valve
    return lab.rig(InertialValveDamper(lab.conventional_damper(row.holes, row.oil), valve))


def measured_run(row, duration: float = DURATION) -> Run:
    """Row ``row`` of Tables 1-2 as a run to fit: its ramp, and :data:`FIT_COLUMNS` in SI.

    Parameters
    ----------
    row : RampRow
        A run of Tables 1-2.
    duration : float
        Simulated time [s].

    Returns
    -------
    Run
        The ramp (its own height, 15.4 in/s) and the measured overshoot [%], peak |acceleration|
        [m/s^2] and peak |jerk| [m/s^3].
    """
    measured = {"overshoot_percent": float(row.overshoot_percent),
                "peak_acceleration": max(abs(row.max_acceleration), abs(row.min_acceleration)) * INCH,
                "peak_jerk": max(abs(row.max_jerk), abs(row.min_jerk)) * INCH}
    return Run("ramp", row.height_in * INCH, quantity(lab.RAMP_VELOCITY_IPS, "m/s"), duration, measured)


@dataclass(frozen=True)
class LabValve:
    """The lab valve identified from some rows of Tables 1-2, and every row predicted with it.

    Parameters
    ----------
    identification : Identification
        The fit (:func:`~smoothride.identify.fitting.fit`).
    fit_rows, check_rows : tuple of RampRow
        The inertial rows fitted, and those only predicted.
    results : list of RowResult
        Every row of Tables 1-2 simulated, the inertial rows with the identified valve
        (:class:`smoothride.thesis.lab.RowResult`, inch-pound-second).
    valve : Valve
        The identified valve, SI.
    """

    identification: Identification
    fit_rows: tuple
    check_rows: tuple
    results: list
    valve: object

    def agreement(self, rows) -> dict:
        """Median and worst error per column of ``rows``' results (:func:`smoothride.thesis.lab.agreement`).

        Parameters
        ----------
        rows : sequence of RampRow
            Which rows.

        Returns
        -------
        dict of str to dict
            ``{column: {"median": error, "worst": error}}`` [%] ([points of %] for the overshoot).
        """
        return lab.agreement([r for r in self.results if r.row in rows])


def identify_lab_valve(fit_rows=None, check_rows=None, names=VALVE_PARAMETERS, *, global_points: int = 64,
                       starts: int = 3, bootstrap: int = 20, seed: int = 0, max_evaluations: int | None = None,
                       duration: float = FIT_DURATION) -> LabValve:
    """Identify the lab valve from ``fit_rows`` and predict every row of Tables 1-2 with it.

    Parameters
    ----------
    fit_rows : sequence of RampRow or None
        The inertial rows to fit; default Table 1's (24 holes, five oils).
    check_rows : sequence of RampRow or None
        The inertial rows to predict only; default the other inertial rows (Table 2's, with the
        headline's 18-hole SAE 10W run).
    names : sequence of str
        The valve's parameters to fit (:data:`VALVE_PARAMETERS`; ``valve.preload_force`` too).
    global_points : int
        Quasi-random points of the global start.
    starts : int
        How many of the best points are refined.
    max_evaluations : int or None
        Most evaluations of each refinement (:func:`~smoothride.identify.fitting.fit`).
    duration : float
        Simulated time of each fitted run [s] (the first overshoot comes within 0.5 s; the
        predicted rows run :data:`DURATION`).
    bootstrap : int
        Replicates of the residual bootstrap.
    seed : int
        Seed of the global start and the bootstrap.

    Returns
    -------
    LabValve
        The identification, the rows' split and every row predicted.
    """
    from smoothride.simulation import simulate

    fit_rows = tuple(inertial_rows(1) if fit_rows is None else fit_rows)
    check_rows = tuple(r for r in inertial_rows() if r not in fit_rows) if check_rows is None else tuple(check_rows)
    names = tuple(names)
    problem = runs_problem([base_car(r) for r in fit_rows], [measured_run(r, duration) for r in fit_rows], names,
                           {n: VALVE_BOUNDS[n] for n in names})
    result = fit(problem, global_points=global_points, starts=starts, bootstrap=bootstrap, seed=seed,
                 max_evaluations=max_evaluations)
    valve = with_parameters(base_car(fit_rows[0]), names, result.values).damper.valve
    results = []
    for row in RAMP_TESTS:
        if not row.inertial:
            results.append(lab.simulate_row(row))
            continue
        car = lab.rig(InertialValveDamper(lab.conventional_damper(row.holes, row.oil), valve))
        s = simulate(car, measured_run(row).road(), DURATION).summary()
        results.append(lab.RowResult(row, {
            "overshoot_percent": s.overshoot_percent,
            "max_acceleration": s.max_acceleration / INCH,
            "min_acceleration": s.min_acceleration / INCH,
            "max_jerk": s.max_jerk / INCH,
            "min_jerk": s.min_jerk / INCH,
        }))
    return LabValve(result, fit_rows, check_rows, results, valve)


def peak_errors(results, rows) -> dict:
    """Median |error| of the fitted quantities (overshoot, peak |acceleration|, peak |jerk|) over ``rows``.

    Parameters
    ----------
    results : sequence of RowResult
        Simulated rows.
    rows : sequence of RampRow
        Which of them.

    Returns
    -------
    dict of str to float
        Column of :data:`FIT_COLUMNS` -> median absolute error [%] ([points of %] for the overshoot).
    """
    out = {}
    chosen = [r for r in results if r.row in rows]
    for col in FIT_COLUMNS:
        errs = []
        for r in chosen:
            if col == "overshoot_percent":
                errs.append(abs(r.simulated[col] - r.row.overshoot_percent))
                continue
            kind = col.split("_", 1)[1]
            sim = max(abs(r.simulated[f"max_{kind}"]), abs(r.simulated[f"min_{kind}"]))
            meas = max(abs(getattr(r.row, f"max_{kind}")), abs(getattr(r.row, f"min_{kind}")))
            errs.append(abs(sim / meas - 1.0) * 100.0)
        out[col] = float(np.median(errs)) if errs else float("nan")
    return out
