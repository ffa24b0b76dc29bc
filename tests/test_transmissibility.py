"""Transmissibility (issue 16, section 2): closed form, stepped sine and Welch's H1, the command."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest
from scipy import signal as sps

from smoothride.dampers import LinearDamper, ParallelInerterDamper, SeriesInerterDamper, SkyhookDamper
from smoothride.frequency.transmissibility import (
    OUTPUTS,
    RandomRoadTest,
    closed_form,
    random_road_estimate,
    stepped_sine,
)
from smoothride.thesis.presets import thesis_car
from tests.conftest import run_cli

C = 1266.6
DAMPERS = {"passive_linear": LinearDamper(C), "inerter_parallel": ParallelInerterDamper(20.0, C),
           "inerter_series": SeriesInerterDamper(50.0, C), "semi_active_fixed": SkyhookDamper(C, C)}


def _state_space(car):
    """First-order state matrices built from the equations of motion, independently of the
    library: states x, x', y, y' (and the series inerter's q); input z; outputs x'', y - x,
    Kt (z - y)."""
    m1, m2, k, kt = car.sprung_mass, car.unsprung_mass, car.suspension_rate, car.tire_rate
    d = car.damper
    if isinstance(d, SeriesInerterDamper):
        c, b = d.damping, d.inertance
        # m1 x'' = k (y - x) + c (y' - x' - q); m2 y'' = -k (y - x) - c (y' - x' - q) + kt (z - y);
        # b q' = c (y' - x' - q)
        a = np.array([[0, 1, 0, 0, 0],
                      [-k / m1, -c / m1, k / m1, c / m1, -c / m1],
                      [0, 0, 0, 1, 0],
                      [k / m2, c / m2, -(k + kt) / m2, -c / m2, c / m2],
                      [0, -c / b, 0, c / b, -c / b]])
        bz = np.array([[0], [0], [0], [kt / m2], [0]])
    else:
        c = getattr(d, "coefficient", None) or getattr(d, "damping", None) or d.min_coefficient
        b = getattr(d, "inertance", 0.0)
        mass = np.array([[m1 + b, -b], [-b, m2 + b]])
        damp = c * np.array([[1, -1], [-1, 1]])
        stiff = np.array([[k, -k], [-k, k + kt]])
        inv = np.linalg.inv(mass)
        a = np.zeros((4, 4))
        a[0, 1] = a[2, 3] = 1
        a[1::2, 0::2] = -inv @ stiff
        a[1::2, 1::2] = -inv @ damp
        bz = np.zeros((4, 1))
        bz[1::2, 0] = inv @ np.array([0, kt])
    n = a.shape[0]
    cm = np.zeros((3, n))
    dm = np.zeros((3, 1))
    cm[0], dm[0] = a[1], bz[1]
    cm[1, 0], cm[1, 2] = -1, 1
    cm[2, 2], dm[2] = -kt, kt
    return sps.StateSpace(a, bz, cm, dm)


@pytest.mark.parametrize("name", list(DAMPERS))
def test_closed_form_matches_an_independent_state_space(name):
    car = thesis_car(3).with_damper(DAMPERS[name])
    f = np.geomspace(0.1, 30.0, 25)
    w = 2 * math.pi * f
    ss = _state_space(car)
    # H(j w) = C (j w I - A)^-1 B + D, evaluated directly (scipy's freqresp takes one output only)
    h = np.stack([(ss.C @ np.linalg.solve(1j * wi * np.eye(ss.A.shape[0]) - ss.A, ss.B) + ss.D)[:, 0] for wi in w],
                 axis=1)
    cf = closed_form(car, f)
    for got, want in ((cf["body_acceleration"], h[0]), (cf["travel"], h[1]), (cf["tire_load"], h[2]),
                      (cf["body_jerk"], 1j * w * h[0])):
        np.testing.assert_allclose(got, want, rtol=1e-9)


@pytest.fixture(scope="module")
def linear():
    return thesis_car(3).with_damper(LinearDamper(C))


F_CHECK = np.array([1.5, 3.0, 6.0, 12.0, 25.0])


def test_stepped_sine_matches_the_closed_form(linear):
    cf = closed_form(linear, F_CHECK)
    ss = stepped_sine(linear, F_CHECK, road_velocity=0.3)
    assert ss["converged"].all()
    for name in OUTPUTS:
        np.testing.assert_allclose(np.abs(ss[name]), np.abs(cf[name]), rtol=0.02)
        np.testing.assert_allclose(np.abs(ss[name]), np.abs(cf[name]), rtol=1e-4)  # in fact much closer


def test_welch_on_a_random_road_matches_the_closed_form(linear):
    cf = closed_form(linear, F_CHECK)
    rr = random_road_estimate(linear, F_CHECK, RandomRoadTest(segment=8.0, segments=12, settle=5.0))
    for name in OUTPUTS:
        assert np.all(rr[f"coherence_{name}"] > 0.99)
        np.testing.assert_allclose(np.abs(rr[name]), np.abs(cf[name]), rtol=0.02)


CAR_TOML = """
[dampers.linear]
type = "passive_linear"
coefficient = "1266.6 N*s/m"
[dampers.sky]
type = "skyhook"
min_coefficient = "300 N*s/m"
max_coefficient = "3000 N*s/m"
"""


ORIFICE_TOML = """
[dampers.shock2]
type = "orifice"
piston_area = "1 in^2"
orifice_area = "0.008 in^2"
viscous_coefficient = "0.1 lbf*s/in"
bernoulli_coefficient = "0.0001 lbf*s^2/in^2"
"""


def test_cli_json_fields_and_report(tmp_path):
    toml = tmp_path / "car.toml"
    toml.write_text(CAR_TOML)
    out = tmp_path / "report"
    proc = run_cli("transmissibility", toml, "--band", "2:10", "--points", "3", "--json", "--out", out)
    assert proc.exit_code == 0, proc.stderr
    doc = json.loads(proc.stdout)
    assert len(doc["frequency_hz"]) == 3 and doc["frequency_hz"][0] == pytest.approx(2.0)
    assert set(doc["dampers"]) == {"linear", "sky"}
    for entry in doc["dampers"].values():
        assert {"body_acceleration", "body_jerk", "travel", "tire_load", "method"} <= set(entry)
        assert all(len(entry[k]) == 3 and min(entry[k]) > 0 for k in OUTPUTS)
    assert doc["dampers"]["linear"]["method"] == "closed_form"
    sky = doc["dampers"]["sky"]
    assert sky["method"] == "stepped_sine" and "coherence_travel" in sky["random_road"]
    assert {"stepped_sine", "random_road", "verdict"} == set(sky["estimates"])
    assert "describing function" in sky["estimates"]["stepped_sine"] and sky["theory"] is None
    assert len(sky["distortion"]) == 3 and "disagreement" in sky
    assert {p.name for p in out.iterdir()} >= {"transmissibility.png", "transmissibility.json", "report.html"}
    page = (out / "report.html").read_text()
    assert "data:image/png;base64," in page and "sky" in page and "different linearisations" in page


def test_cli_json_states_the_theory_of_an_orifice_damper(tmp_path):
    """The verdict on a Bernoulli damper: each estimate's own linearisation, and the difference
    the two theories predict beside the difference measured."""
    toml = tmp_path / "car.toml"
    toml.write_text(ORIFICE_TOML)
    proc = run_cli("transmissibility", toml, "--band", "2:4", "--points", "2", "--json")
    assert proc.exit_code == 0, proc.stderr
    entry = json.loads(proc.stdout)["dampers"]["shock2"]
    theory = entry["theory"]
    assert len(theory["describing_function"]["damping"]) == 2 and theory["statistical_linearization"]["damping"] > 0
    assert theory["predicted_disagreement"] > 0.05 and entry["disagreement"] > 0.05
    assert theory["stepped_sine_error"] < 0.03 and "statistical linearisation" in entry["estimates"]["verdict"]


def test_cli_unknown_damper_is_one_line(tmp_path):
    toml = tmp_path / "car.toml"
    toml.write_text(CAR_TOML)
    proc = run_cli("transmissibility", toml, "--damper", "nope")
    assert proc.exit_code == 2 and proc.stderr.strip().count("\n") == 0 and "nope" in proc.stderr
