"""What each damper class answers for itself (:class:`smoothride.dampers.base.BaseDamper`): its
entries of a packed row, its TOML table read back as the same damper, its admittance, its quadratic
law, its plausible ranges and its parts.

The packed entries are recomputed here from the layout's meaning of each entry (the values the
packing by type gave before the dampers packed themselves), entry by entry and to the bit.
"""

from __future__ import annotations

import math
import warnings
from dataclasses import replace

import numpy as np
import pytest

from smoothride.config import load_config, vehicle_from_table
from smoothride.dampers import (
    DAMPER_TYPES,
    AccelerationDrivenDamper,
    Actuator,
    BlowOff,
    GroundhookDamper,
    InertialValveDamper,
    LinearDamper,
    MixedSkyhookADDDamper,
    OrificeDamper,
    ParallelInerterDamper,
    SeriesInerterDamper,
    SkyhookDamper,
    Valve,
)
from smoothride.dampers.base import DAMPER_ENTRIES
from smoothride.design.toml_io import damper_table, write_cars_toml
from smoothride.errors import ParameterError
from smoothride.kernel import layout as L
from smoothride.plausibility import plausibility_warnings
from smoothride.solvers.packing import car_params, cars_params, damper_params, write_columns
from smoothride.vehicles import QuarterCar

M1, M2, K, KT = 300.0, 40.0, 2.0e4, 2.0e5
G = 9.7
ORIFICE = OrificeDamper(piston_area=6.0e-4, orifice_area=1.0e-5, viscous_coefficient=20.0, bernoulli_coefficient=0.7,
                        compression_factor=0.5, rebound_factor=1.2)
ORIFICE_FULL = OrificeDamper(piston_area=6.0e-4, orifice_area=1.0e-5, viscous_coefficient=20.0,
                             bernoulli_coefficient=0.7, compression_factor=0.5, coulomb_friction=4.4,
                             friction_velocity=2.0e-3, blowoff=BlowOff(pressure=2.0e6, slope_ratio=0.2))
UP = Valve(mass=0.01, spring_rate=40.0, damping=0.3, max_area=2.0e-5, max_opening=4.0e-3, flow_coefficient=0.5)
DOWN = Valve(mass=0.02, spring_rate=60.0, damping=0.4, max_area=3.0e-5, max_opening=5.0e-3, preload_force=-0.1,
             flow_coefficient=0.2, flow_coefficient_rebound=40.0)
ACTUATOR = Actuator(bandwidth=25.0, rate_limit=1.0e5)

#: one damper of each class, and the variants whose packing differs
DAMPERS = {
    "orifice": ORIFICE,
    "orifice_friction_blowoff": ORIFICE_FULL,
    "inertial_valve": InertialValveDamper(orifice=ORIFICE, valve=UP),
    "inertial_valve_double": InertialValveDamper(orifice=ORIFICE_FULL, valve=UP, down_valve=DOWN),
    "passive_linear": LinearDamper(1500.0),
    "skyhook": SkyhookDamper(300.0, 3000.0),
    "skyhook_continuous": SkyhookDamper(300.0, 3000.0, sky_coefficient=2500.0, actuator=ACTUATOR),
    "skyhook_fixed": SkyhookDamper(1200.0, 1200.0),
    "groundhook": GroundhookDamper(200.0, 2500.0),
    "groundhook_continuous": GroundhookDamper(200.0, 2500.0, ground_coefficient=1800.0),
    "add": AccelerationDrivenDamper(250.0, 2800.0, actuator=ACTUATOR),
    "sh_add": MixedSkyhookADDDamper(250.0, 2800.0, crossover_frequency=9.5),
    "inerter_parallel": ParallelInerterDamper(inertance=30.0, damping=1400.0),
    "inerter_series": SeriesInerterDamper(inertance=25.0, damping=1600.0),
}

#: every damper entry of a row whose damper lacks the part it belongs to (layout index -> value)
ABSENT = {
    L.P_A: 0.0, L.P_AC: 1.0, L.P_CV: 0.0, L.P_CB: 0.0, L.P_COMP: 1.0, L.P_REB: 1.0, L.P_FC: 0.0, L.P_VC: 1e-3,
    L.P_FBO: math.inf, L.P_BOR: 1.0,
    **{base + k: 0.0 for base in (L.P_VALVE1, L.P_VALVE2) for k in range(L.N_VALVE_PARAMS)},
    L.P_KIND: L.DAMPER_ORIFICE, L.P_C: 0.0, L.P_B: 0.0, L.P_INERTER_GAIN: 1.0, L.P_INV_B: 0.0, L.P_LAW: 0.0,
    L.P_CMIN: 0.0, L.P_CMAX: 0.0, L.P_GAIN: 0.0, L.P_ALPHA: 0.0, L.P_LAG: 0.0, L.P_RATE_LIMIT: math.inf,
}


def _orifice(d: OrificeDamper) -> dict:
    blow = {} if d.blowoff is None else {L.P_FBO: d.blowoff.pressure * d.piston_area, L.P_BOR: d.blowoff.slope_ratio}
    return {L.P_A: d.piston_area, L.P_AC: d.orifice_area, L.P_CV: d.viscous_coefficient,
            L.P_CB: d.bernoulli_coefficient, L.P_COMP: d.compression_factor, L.P_REB: d.rebound_factor,
            L.P_FC: d.coulomb_friction, L.P_VC: d.friction_velocity, **blow}


def _valve(v: Valve, base: int, direction: int, gravity: float) -> dict:
    """Eq. 2.8 divided by M: the preload f_i (M g direction when balanced) less the weight, per M."""
    weight = v.mass * gravity
    preload = direction * weight if v.preload_force is None else v.preload_force
    shut = v.flow_coefficient if v.flow_coefficient_rebound is None else v.flow_coefficient_rebound
    return {base + L.V_ON: 1.0, base + L.V_P: v.max_area / v.max_opening, base + L.V_RMAX: v.max_opening,
            base + L.V_W2: v.spring_rate / v.mass, base + L.V_CM: v.damping / v.mass,
            base + L.V_ATH: (preload - direction * weight) / v.mass, base + L.V_FVC: v.flow_coefficient / v.mass,
            base + L.V_FVR: shut / v.mass}


def _semi_active(d, law: int, gain: float = 0.0, alpha: float = 0.0) -> dict:
    rate = math.inf if d.actuator.rate_limit is None else d.actuator.rate_limit
    return {L.P_KIND: L.DAMPER_SEMI_ACTIVE, L.P_LAW: law, L.P_CMIN: d.min_coefficient, L.P_CMAX: d.max_coefficient,
            L.P_GAIN: gain, L.P_ALPHA: alpha, L.P_LAG: 2.0 * math.pi * d.actuator.bandwidth, L.P_RATE_LIMIT: rate}


def _expected(name: str, m1: float, m2: float, gravity: float) -> dict:
    """The damper entries that differ from :data:`ABSENT`, from what each entry means."""
    d = DAMPERS[name]
    if isinstance(d, OrificeDamper):
        return _orifice(d)
    if isinstance(d, InertialValveDamper):
        down = {} if d.down_valve is None else _valve(d.down_valve, L.P_VALVE2, -1, gravity)
        return {**_orifice(d.orifice), **_valve(d.valve, L.P_VALVE1, 1, gravity), **down}
    inerter = {L.P_C: getattr(d, "damping", 0.0), L.P_B: getattr(d, "inertance", 0.0)}
    return {
        "passive_linear": lambda: {L.P_KIND: L.DAMPER_LINEAR, L.P_C: 1500.0},
        "skyhook": lambda: _semi_active(d, L.LAW_SKYHOOK),
        "skyhook_continuous": lambda: _semi_active(d, L.LAW_SKYHOOK, gain=2500.0),
        "skyhook_fixed": lambda: _semi_active(d, L.LAW_FIXED),
        "groundhook": lambda: _semi_active(d, L.LAW_GROUNDHOOK),
        "groundhook_continuous": lambda: _semi_active(d, L.LAW_GROUNDHOOK, gain=1800.0),
        "add": lambda: _semi_active(d, L.LAW_ADD),
        "sh_add": lambda: _semi_active(d, L.LAW_SH_ADD, alpha=9.5),
        "inerter_parallel": lambda: {L.P_KIND: L.DAMPER_INERTER_PARALLEL, **inerter,
                                     L.P_INERTER_GAIN: 1.0 / (1.0 + 30.0 * (1.0 / m1 + 1.0 / m2))},
        "inerter_series": lambda: {L.P_KIND: L.DAMPER_INERTER_SERIES, **inerter, L.P_INV_B: 1.0 / 25.0},
    }[name]()


def _car(damper, **options) -> QuarterCar:
    return QuarterCar(M1, M2, K, KT, damper, **options)


def test_the_samples_cover_every_damper_class():
    assert {type(d) for d in DAMPERS.values()} == set(DAMPER_TYPES)


@pytest.mark.parametrize("name", DAMPERS)
def test_each_damper_packs_what_its_entries_mean(name):
    """Every damper entry of the car's row, of the damper's own vector and of its kernel values
    equals what the entry means, to the bit; the car's entries and the road's are the car's and zero."""
    damper = DAMPERS[name]
    expected = ABSENT | _expected(name, M1, M2, G)
    row = car_params(_car(damper, gravity=G))
    alone = damper_params(damper, G)
    alone_expected = ABSENT | _expected(name, 1.0, 1.0, G)
    for index in DAMPER_ENTRIES:
        assert row[index] == expected[index], (name, index)
        assert alone[index] == alone_expected[index], (name, index)
    assert damper.kernel_values(G, M1, M2) == [expected[i] for i in DAMPER_ENTRIES]
    assert row[[L.P_M1, L.P_M2, L.P_INV_M1, L.P_INV_M2, L.P_K, L.P_KT, L.P_G, L.P_LIFT]].tolist() == \
        [M1, M2, 1.0 / M1, 1.0 / M2, K, KT, G, 0.0]
    assert not row[L.P_ROAD:L.P_ROAD + L.N_ROAD_PARAMS].any()
    assert not alone[[L.P_M1, L.P_M2, L.P_K, L.P_KT, L.P_G]].any()


def test_cars_sharing_an_orifice_pack_as_one_by_one():
    cars = [_car(InertialValveDamper(orifice=ORIFICE, valve=replace(UP, mass=0.01 + 1e-4 * i)))
            for i in range(20)] + [_car(d) for d in DAMPERS.values()]
    assert np.array_equal(cars_params(cars), np.array([car_params(c) for c in cars]))


def test_only_the_parallel_inerter_packs_the_masses():
    assert [name for name, d in DAMPERS.items() if d.kernel_uses_masses] == ["inerter_parallel"]
    params = np.tile(car_params(_car(DAMPERS["inerter_parallel"])), (2, 1))
    with pytest.raises(ParameterError, match="follow the masses"):
        write_columns(params, _car(DAMPERS["inerter_parallel"]), vehicle={"sprung_mass": np.array([1.0, 2.0])})


@pytest.mark.parametrize("name", DAMPERS)
def test_each_damper_names_its_parts(name):
    damper = DAMPERS[name]
    orifice = {"orifice": ORIFICE, "orifice_friction_blowoff": ORIFICE_FULL, "inertial_valve": ORIFICE,
               "inertial_valve_double": ORIFICE_FULL}.get(name)
    valves = {"inertial_valve": (UP, None), "inertial_valve_double": (UP, DOWN)}.get(name, (None, None))
    assert damper.orifice_damper is orifice
    assert damper.valves() == valves
    assert damper.has_valve == (valves[0] is not None)


@pytest.mark.parametrize("name", DAMPERS)
def test_each_damper_table_reads_back_as_the_damper(name, tmp_path):
    """write_cars_toml writes the damper's own table; load_config reads the same damper (and car)."""
    damper = DAMPERS[name]
    car = _car(damper, gravity=G)
    path = tmp_path / "car.toml"
    path.write_text(write_cars_toml({name: car}, "round trip"))
    vehicle, dampers = load_config(path)
    assert dampers == {name: damper}
    assert vehicle_from_table(vehicle, dampers[name]) == car


def test_concept_tables_as_written():
    assert damper_table("c", LinearDamper(1500.0)) == (
        '[dampers."c"]\ntype = "passive_linear"\ncoefficient = "1500.0 N*s/m"\n')
    assert damper_table("sky", DAMPERS["skyhook_continuous"]) == (
        '[dampers."sky"]\ntype = "skyhook"\nmin_coefficient = "300.0 N*s/m"\nmax_coefficient = "3000.0 N*s/m"\n'
        'sky_coefficient = "2500.0 N*s/m"\nactuator_bandwidth = "25.0 Hz"\nrate_limit = "100000.0 N/m"\n')
    assert damper_table("b", DAMPERS["inerter_series"]) == (
        '[dampers."b"]\ntype = "inerter_series"\ninertance = "25.0 kg"\ndamping = "1600.0 N*s/m"\n')


def test_an_actuator_bandwidth_reads_back_within_a_unit_in_the_last_place(tmp_path):
    """The table's bandwidth is read as 2 pi f_a and divided by 2 pi again: 15 Hz comes back one ulp low."""
    damper = AccelerationDrivenDamper(250.0, 2800.0, actuator=Actuator(bandwidth=15.0))
    path = tmp_path / "car.toml"
    path.write_text(write_cars_toml({"add": _car(damper)}))
    read = load_config(path)[1]["add"].actuator.bandwidth
    assert abs(read - 15.0) <= math.ulp(15.0)


def test_orifice_tables_as_written():
    """The orifice and inertial-valve tables are the ones design writes (friction and blow-off where
    there are some, the valves' optional keys where given)."""
    assert damper_table("o", ORIFICE) == (
        '[dampers."o"]\ntype = "orifice"\npiston_area = "0.0006 m^2"\norifice_area = "1e-05 m^2"\n'
        'viscous_coefficient = "20.0 N*s/m"\nbernoulli_coefficient = "0.7 N*s^2/m^2"\ncompression_factor = 0.5\n'
        'rebound_factor = 1.2\n')
    assert damper_table("v", DAMPERS["inertial_valve_double"]) == (
        '[dampers."v"]\ntype = "inertial_valve"\npiston_area = "0.0006 m^2"\norifice_area = "1e-05 m^2"\n'
        'viscous_coefficient = "20.0 N*s/m"\nbernoulli_coefficient = "0.7 N*s^2/m^2"\ncompression_factor = 0.5\n'
        'rebound_factor = 1.0\ncoulomb_friction = "4.4 N"\nfriction_velocity = "0.002 m/s"\n'
        '\n[dampers."v".blowoff]\npressure = "2000000.0 Pa"\nslope_ratio = 0.2\n'
        '\n[dampers."v".valve]\nmass = "0.01 kg"\nspring_rate = "40.0 N/m"\ndamping = "0.3 N*s/m"\n'
        'max_area = "2e-05 m^2"\nmax_opening = "0.004 m"\nflow_coefficient = "0.5 N*s^2/m^2"\n'
        '\n[dampers."v".down_valve]\nmass = "0.02 kg"\nspring_rate = "60.0 N/m"\ndamping = "0.4 N*s/m"\n'
        'max_area = "3e-05 m^2"\nmax_opening = "0.005 m"\nflow_coefficient = "0.2 N*s^2/m^2"\n'
        'preload_force = "-0.1 N"\nflow_coefficient_rebound = "40.0 N*s^2/m^2"\n')


@pytest.mark.parametrize("name", DAMPERS)
def test_each_damper_admittance(name):
    """Y = c (linear, and a semi-active law with c_min = c_max), c + j omega b (b beside c),
    1 / (1/c + 1/(j omega b)) (b in series with c); none for a nonlinear or switching damper."""
    damper = DAMPERS[name]
    omega = np.geomspace(0.5, 200.0, 9)
    expected = {
        "passive_linear": np.full(omega.shape, 1500.0 + 0j),
        "skyhook_fixed": np.full(omega.shape, 1200.0 + 0j),
        "inerter_parallel": 1400.0 + 1j * omega * 30.0,
        "inerter_series": 1.0 / (1.0 / 1600.0 + 1.0 / (1j * omega * 25.0)),
    }.get(name)
    admittance = damper.admittance(omega)
    if expected is None:
        assert admittance is None
    else:
        np.testing.assert_allclose(admittance, expected, rtol=1e-14)


@pytest.mark.parametrize("name", DAMPERS)
def test_each_damper_quadratic_law(name):
    """c1 = r Cv m, c2 = r Cb m^2 (m = A/Ac, r the mean factor) of a frictionless orifice without
    blow-off; c1 = c, c2 = 0 of the linear damper; none of any other."""
    m, r = 6.0e-4 / 1.0e-5, 0.5 * (0.5 + 1.2)
    expected = {"orifice": (r * 20.0 * m, r * 0.7 * m**2), "passive_linear": (1500.0, 0.0)}.get(name)
    assert DAMPERS[name].quadratic_coefficients() == expected


@pytest.mark.parametrize("name", DAMPERS)
def test_each_damper_lists_its_plausible_ranges(name):
    orifice = ["damper.piston_area", "damper.viscous_coefficient", "damper.bernoulli_coefficient"]
    valve = ["valve.mass", "valve.natural_frequency", "valve.damping_ratio"]
    expected = {"orifice": orifice, "orifice_friction_blowoff": orifice, "inertial_valve": orifice + valve,
                "inertial_valve_double": orifice + valve, "passive_linear": ["damper.coefficient"],
                "inerter_parallel": ["damper.damping", "damper.inertance"],
                "inerter_series": ["damper.damping", "damper.inertance"]}.get(name, ["damper.max_coefficient"])
    ranges = DAMPERS[name].plausible_ranges()
    assert list(ranges) == expected
    assert all(low <= value <= high for value, low, high, _ in ranges.values())


@pytest.mark.parametrize(("damper", "messages"), [
    (OrificeDamper(piston_area=0.5, orifice_area=1.0, viscous_coefficient=1e6, bernoulli_coefficient=1e5),
     ["damper.piston_area = 0.5 m^2 is outside the plausible 1e-05 to 0.01 m^2",
      "damper.viscous_coefficient = 1e+06 N*s/m is outside the plausible 0.001 to 100000 N*s/m",
      "damper.bernoulli_coefficient = 1e+05 N*s^2/m^2 is outside the plausible 0 to 10000 N*s^2/m^2",
      "damper.orifice_area = 1 m^2 is larger than the piston (0.5 m^2)"]),
    (InertialValveDamper(orifice=ORIFICE, valve=replace(UP, mass=50.0, max_area=1e-3)),
     ["valve.mass = 50 kg is outside the plausible 1e-05 to 1 kg",
      "valve.natural_frequency = 0.8944 rad/s is outside the plausible 5 to 1000 rad/s",
      "valve.mass = 50 kg is not lighter than the wheel (40 kg)",
      "valve.max_area = 0.001 m^2 is larger than the piston (0.0006 m^2)"]),
    (LinearDamper(1e7), ["damper.coefficient = 1e+07 N*s/m is outside the plausible 1 to 1e+06 N*s/m"]),
    (SkyhookDamper(0.0, 1e7), ["damper.max_coefficient = 1e+07 N*s/m is outside the plausible 1 to 1e+06 N*s/m"]),
    (SeriesInerterDamper(1e5, 0.5), ["damper.damping = 0.5 N*s/m is outside the plausible 1 to 1e+06 N*s/m",
                                     "damper.inertance = 1e+05 kg is outside the plausible 0 to 10000 kg"]),
])
def test_plausibility_warnings_ask_the_damper(damper, messages):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        assert plausibility_warnings(_car(damper), "car") == [f"car: {m}" for m in messages]
