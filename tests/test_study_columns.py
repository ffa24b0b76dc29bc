"""The columnar batch entry point (batch): a table of parameters in, a table of metrics
out, to the bit as the case-by-case path (a car per case through run_batch)."""

from __future__ import annotations

import math

import numpy as np
import pytest

import smoothride as sr
from smoothride.batch import pack_columns, run_columns, run_fields
from smoothride.identify.parameters import base_value
from smoothride.parameters import PARAMETERS, apply
from smoothride.response import Summary
from smoothride.solvers.fixed_step import run_batch
from smoothride.solvers.packing import pack_many
from smoothride.thesis.presets import thesis_car

ROAD = sr.Step(0.0254)
NAME_SETS = [
    ("vehicle.sprung_mass", "vehicle.unsprung_mass", "vehicle.suspension_rate", "vehicle.tire_rate"),
    ("damper.piston_area", "damper.orifice_area", "damper.viscous_coefficient", "damper.bernoulli_coefficient",
     "damper.compression_factor"),
    ("valve.natural_frequency", "valve.damping_ratio", "valve.area_ratio", "valve.mass"),
    tuple(PARAMETERS),
]


def _table(base, names, n, seed):
    """Each of ``names`` drawn within 30 % of the base car's value."""
    rng = np.random.default_rng(seed)
    return {k: base_value(base, k) * rng.uniform(0.7, 1.3, n) for k in names}


def _cars(base, table, travel):
    names = list(table)
    raw = {"base": {"valve_travel": travel}}
    return [apply(base, names, [table[k][i] for k in names], raw) for i in range(len(table[names[0]]))]


@pytest.mark.parametrize("travel", ["needed", "fixed"])
@pytest.mark.parametrize("names", NAME_SETS, ids=["vehicle", "damper", "valve", "all"])
def test_columns_pack_every_case_as_apply_makes_its_car(names, travel):
    """Vehicle, damper and valve parameters written as columns (inverse masses, the valve's K, C,
    travel and packed rates derived on the columns) give the packed rows of the cars apply makes."""
    base = thesis_car(1)
    table = _table(base, names, 300, seed=len(names))
    packed = pack_columns(base, table, ROAD, valve_travel=travel)
    params, _, _ = pack_many(_cars(base, table, travel), ROAD)
    assert packed.valid.all()
    assert np.array_equal(packed.params, params)


@pytest.mark.parametrize("travel", ["needed", "fixed"])
def test_run_columns_equals_run_batch_of_the_cars_to_the_bit(travel):
    """Every summary metric of the columnar path equals run_batch's on the cars apply makes."""
    base = thesis_car(1)
    table = _table(base, PARAMETERS, 64, seed=7)
    cars = _cars(base, table, travel)
    met = run_batch(cars, ROAD, 0.2)
    expected = Summary.columns_from_metrics(met, ROAD.final_height,
                                            np.array([c.damper.valve.max_opening for c in cars]))
    got = run_columns(base, table, ROAD, 0.2, valve_travel=travel, chunk_cases=40)  # two chunks
    assert (got["status"] == "ok").all()
    for metric in Summary.UNITS:
        assert np.array_equal(got[metric], expected[metric].astype(float), equal_nan=True), metric


def test_refused_cases_are_reported_as_apply_refuses_them_and_the_rest_run():
    """A value a record refuses is held back by the columns' screen and goes through apply, whose
    message it gets; the cases around it run as columns, equal to their cars' batch."""
    base = thesis_car(1)
    table = _table(base, ("vehicle.sprung_mass", "valve.mass", "valve.damping_ratio"), 6, seed=1)
    table["vehicle.sprung_mass"][1] = -1.0
    table["valve.damping_ratio"][4] = 20.0
    got = run_columns(base, table, ROAD, 0.1, metrics=("max_jerk",))
    assert list(got["status"]) == ["ok", "invalid", "ok", "ok", "invalid", "ok"]
    names = list(table)
    for i in (1, 4):
        with pytest.raises(sr.errors.ParameterError) as refused:
            apply(base, names, [table[k][i] for k in names], {})
        assert got["message"][i] == str(refused.value)
        assert np.isnan(got["max_jerk"][i])
    ok = [0, 2, 3, 5]
    cars = _cars(base, {k: v[ok] for k, v in table.items()}, "needed")
    assert np.array_equal(got["max_jerk"][ok], [s.max_jerk for s in sr.simulate_batch(cars, ROAD, 0.1)])


def test_a_base_car_without_valve_refuses_valve_columns_case_by_case():
    base = thesis_car(3)
    got = run_columns(base, {"valve.natural_frequency": np.array([50.0, 60.0])}, ROAD, 0.1, metrics=("max_jerk",))
    assert list(got["status"]) == ["invalid", "invalid"]
    assert "no valve" in got["message"][0]


@pytest.mark.parametrize("travel", [None, 0.3 * 0.0254], ids=["needed-travel", "own-travel"])
def test_the_optimisers_candidate_columns_run_as_their_designed_cars_to_the_bit(travel):
    """designer.optimize runs its candidates as columns (run_fields on the designed car, the valve
    sized by travel_sizing): every packed row and summary metric equals that of the car of the
    candidate's design (_candidate, sized_valve), on the step and the sine it is judged on."""
    from smoothride.design.procedure import design_valve
    from smoothride.designer.optimize import _candidate, _candidate_fields
    from smoothride.solvers.packing import pack, write_columns
    from smoothride.thesis.presets import thesis_shock

    base = design_valve(thesis_car(3), thesis_shock(3))
    rng = np.random.default_rng(3)
    xs = np.vstack([rng.uniform(30.0, 200.0, 40), rng.uniform(0.5, 6.0, 40), rng.uniform(0.5, 1.5, 40)]
                   + ([rng.uniform(0.2, 1.0, 40)] if travel else []))
    cars = [_candidate(base, xs[:, i], travel).designed_car for i in range(xs.shape[1])]
    fields = _candidate_fields(base, xs, travel)
    row, _, _ = pack(base.designed_car, ROAD)
    params = np.tile(row, (xs.shape[1], 1))
    write_columns(params, base.designed_car, **fields)
    assert np.array_equal(params, pack_many(cars, ROAD)[0])
    for road, duration in ((ROAD, 0.3), (sr.Sine.from_angular(base.amplitude, base.body_frequency), 0.4)):
        got = run_fields(base.designed_car, road, duration, **fields)
        expected = sr.simulate_batch(cars, road, duration)
        for metric in Summary.UNITS:
            assert np.array_equal(got[metric], [float(getattr(s, metric)) for s in expected], equal_nan=True), metric


def test_run_fields_refuses_columns_of_different_lengths_and_unknown_metrics():
    base = thesis_car(1)
    with pytest.raises(sr.errors.ParameterError, match="one length"):
        run_fields(base, ROAD, 0.1, vehicle={"sprung_mass": np.ones(3)}, valve={"mass": np.ones(2)})
    with pytest.raises(sr.errors.ParameterError, match="'peak' is not a summary field"):
        run_fields(base, ROAD, 0.1, vehicle={"sprung_mass": np.full(2, 300.0)}, metrics=("peak",))
    with pytest.raises(sr.StepTooLargeError, match=r"dt = 0\.05 s is too large for case 0"):
        run_fields(base, ROAD, 0.1, vehicle={"sprung_mass": np.full(2, 300.0)}, solver=sr.RK4(dt=0.05))


def _extras_table(base, n, seed, names):
    """Identification's extra fields (travel, preload, rebound, friction, blow-off) drawn around plausible values."""
    rng = np.random.default_rng(seed)
    valve = base.damper.valve
    ranges = {"valve.max_opening": (0.5 * valve.max_opening, 1.5 * valve.max_opening),
              "valve.preload_force": (0.5 * valve.mass * 9.81, 2.0 * valve.mass * 9.81),
              "damper.rebound_factor": (0.5, 1.5), "damper.coulomb_friction": (0.0, 40.0),
              "blowoff.pressure": (1e6, 4e6), "blowoff.slope_ratio": (0.0, 1.0)}
    return {k: rng.uniform(*ranges[k], n) for k in names}


EXTRA_SETS = [
    ("valve.max_opening", "valve.preload_force"),
    ("damper.rebound_factor", "damper.coulomb_friction", "blowoff.pressure", "blowoff.slope_ratio"),
    ("valve.natural_frequency", "vehicle.sprung_mass", "valve.max_opening", "blowoff.pressure",
     "damper.coulomb_friction"),
]


@pytest.mark.parametrize("travel", ["needed", "fixed"])
@pytest.mark.parametrize("names", EXTRA_SETS, ids=["valve", "orifice", "mixed"])
def test_identifications_extra_fields_run_as_columns_as_apply_makes_their_cars(names, travel):
    """The valve's travel and preload, the orifice's rebound factor, friction and blow-off (made
    where the car has none) as columns, alone and beside a study's parameters: every packed row
    and summary metric equals that of the car apply makes (to the bit)."""
    base = thesis_car(1)
    assert base.damper.orifice.blowoff is None
    rng = np.random.default_rng(len(names))
    table = {k: base_value(base, k) * rng.uniform(0.7, 1.3, 40) for k in names if k in PARAMETERS}
    table |= _extras_table(base, 40, seed=len(names), names=[k for k in names if k not in PARAMETERS])
    cars = _cars(base, table, travel)
    packed = pack_columns(base, table, ROAD, valve_travel=travel)
    assert packed.valid.all()
    assert np.array_equal(packed.params, pack_many(cars, ROAD)[0])
    got = run_columns(base, table, ROAD, 0.2, valve_travel=travel)
    expected = sr.simulate_batch(cars, ROAD, 0.2)
    for metric in Summary.UNITS:
        assert np.array_equal(got[metric], [float(getattr(s, metric)) for s in expected], equal_nan=True), metric


def test_extra_fields_a_record_refuses_get_its_message():
    """A negative friction or a slope ratio above 1 is held back by the screen and refused by the
    record (apply's message); a slope ratio without a blow-off of the car's own or a pressure is
    refused, case by case, with the reason."""
    base = thesis_car(1)
    table = {"damper.coulomb_friction": np.array([10.0, -1.0, 5.0]), "blowoff.pressure": np.full(3, 2e6),
             "blowoff.slope_ratio": np.array([0.2, 0.3, 1.5])}
    got = run_columns(base, table, ROAD, 0.1, metrics=("max_jerk",))
    assert list(got["status"]) == ["ok", "invalid", "invalid"]
    assert "damper.coulomb_friction" in got["message"][1] and "blowoff.slope_ratio" in got["message"][2]
    alone = run_columns(base, {"blowoff.slope_ratio": np.array([0.2])}, ROAD, 0.1, metrics=("max_jerk",))
    assert list(alone["status"]) == ["invalid"] and "no blow-off valve" in alone["message"][0]


def test_tables_run_together_give_each_tables_run_columns(monkeypatch):
    """run_columns_together runs several (car, table, road, duration, solver) jobs in one batch:
    each job's result equals its own run_columns' to the bit.  The jobs that cannot join it go
    alone, with run_columns' statuses and messages: a refused case, a NaN whose rates overflow, a
    frequency that would need billions of steps, a sampled road."""
    import pandas as pd

    from smoothride import batch
    from smoothride.batch import run_columns_together

    alone = []
    monkeypatch.setattr(batch, "run_columns", lambda car, t, *a, **k: alone.append(id(t))
                        or run_columns(car, t, *a, **k))
    one, three = thesis_car(1), thesis_car(3)
    table = _table(one, ("vehicle.sprung_mass", "valve.natural_frequency"), 3, seed=2)
    refused = {k: v.copy() for k, v in table.items()}
    refused["vehicle.sprung_mass"][1] = -5.0
    nan = {"vehicle.sprung_mass": np.array([300.0, math.nan])}
    fast = {"valve.natural_frequency": np.array([60.0, 1e9])}
    sampled = sr.SampledProfile(np.linspace(0.0, 0.3, 31), 0.02 * np.sin(np.linspace(0.0, 6.0, 31)))
    ramp_table, other = pd.DataFrame(table), {"vehicle.sprung_mass": table["vehicle.sprung_mass"].copy()}
    on_sampled = {k: v.copy() for k, v in table.items()}
    jobs = [(one, table, ROAD, 0.2, None), (one, ramp_table, sr.Ramp(0.0254, 0.3), 0.3, sr.RK4(dt=2e-4)),
            (three, other, sr.Step(0.01), 0.2, None), (one, refused, ROAD, 0.2, None), (one, nan, ROAD, 0.1, None),
            (one, fast, ROAD, 0.1, None), (one, on_sampled, sampled, 0.2, None)]
    results = run_columns_together(jobs)
    assert alone == [id(refused), id(nan), id(fast), id(on_sampled)]
    for got, (car, t, road, duration, solver) in zip(results, jobs, strict=True):
        by_itself = run_columns(car, t, road, duration, solver=solver)
        assert list(got["status"]) == list(by_itself["status"]) and list(got["message"]) == list(by_itself["message"])
        for metric in Summary.UNITS:
            assert np.array_equal(got[metric], by_itself[metric], equal_nan=True), metric
    assert list(results[4]["status"]) == ["ok", "invalid"] and list(results[5]["status"]) == ["ok", "failed"]
