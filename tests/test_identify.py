"""`smoothride identify`: records made by the model itself, with known parameters and noise, are
recovered within their intervals; dyno curves and tables of runs too; bad records are refused in
one line naming the file and its line or column."""

from __future__ import annotations

import json
import math
import re

import numpy as np
import pytest

from smoothride.dampers import BlowOff, OrificeDamper
from smoothride.errors import ConfigError, ParameterError
from smoothride.identify import identify, read_record
from smoothride.identify.dyno import dyno_force
from smoothride.identify.history import simulate_record
from smoothride.identify.parameters import parse_bounds, parse_fit, with_parameters
from smoothride.identify.records import ResponseRecord
from smoothride.identify.runs import runs_problem
from smoothride.simulation import simulate_batch
from smoothride.thesis.presets import thesis_car
from tests.conftest import run_cli

INCH = 0.0254
#: a bump and a drop: 1 in up over 30 ms, down again after a quarter second (rich enough for the valve)
_T = np.arange(0.0, 0.8, 0.002)
_ROAD = np.interp(_T, [0.0, 0.02, 0.05, 0.3, 0.33, 0.8], [0.0, 0.0, INCH, INCH, 0.0, 0.0])  # 10 samples at rest


def _record(path, car, noise, seed, displacement=False, header=("time [s]", "road [m]", "acceleration [m/s^2]")):
    """A response record of ``car`` on the bump, its acceleration with white noise of ``noise`` x its rms."""
    r = simulate_record(car, ResponseRecord("model", _T, _ROAD, np.zeros_like(_T)))
    a = np.interp(_T, r.time, r["body_acceleration"])
    rng = np.random.default_rng(seed)
    cols = [_T, _ROAD, a + noise * np.sqrt(np.mean(a**2)) * rng.standard_normal(_T.size)]
    if displacement:
        x = np.interp(_T, r.time, r["body_displacement"])
        cols.append(x + noise * np.sqrt(np.mean(x**2)) * rng.standard_normal(_T.size))
        header = (*header, "displacement [m]")
    np.savetxt(path, np.column_stack(cols), delimiter=",", header=",".join(header), comments="", fmt="%.12g")
    return path


def _assert_recovered(result, truth):
    """Each true value within its 95 % interval widened by half (about 3 standard errors, a 99.7 %
    interval): with some 15 intervals in this file, a plain 95 % test would fail somewhere by
    chance about every second seed; at 99.7 %, once in twenty."""
    for name, value in truth.items():
        low, high = result.interval(name)
        estimate, half = result.value(name), 0.5 * (high - low)
        assert abs(estimate - value) <= 1.5 * half, (
            f"{name}: true {value:g}, estimate {estimate:g}, 95 % interval [{low:g}, {high:g}]")
        assert high - low < 0.2 * value, f"{name}: interval [{low:g}, {high:g}] too wide to tell anything"


CASES = {
    "one": {"valve.natural_frequency": 90.0},
    "two": {"valve.natural_frequency": 90.0, "damper.viscous_coefficient": 25.0},
    "three": {"valve.natural_frequency": 90.0, "damper.viscous_coefficient": 25.0, "valve.max_opening": 0.015},
}


@pytest.mark.parametrize("noise", [0.02, 0.1])
@pytest.mark.parametrize("case", list(CASES))
def test_response_record_made_by_the_model_is_recovered_within_its_intervals(tmp_path, case, noise):
    truth = CASES[case]
    car = thesis_car(1)
    path = _record(tmp_path / "record.csv", with_parameters(car, list(truth), list(truth.values())), noise, seed=3,
                   displacement=case == "three")
    result = identify(path, fit_names=",".join(truth), global_points=16, bootstrap=8 if case == "two" else 0)
    assert result.converged and not [w for w in result.warnings if "identifiable" in w]
    _assert_recovered(result, truth)
    if case == "two":  # the bootstrap's intervals agree with the Jacobian's within a factor of 3
        for i, _ in enumerate(truth):
            width = result.ci_high[i] - result.ci_low[i]
            assert width / 3 < result.bootstrap_high[i] - result.bootstrap_low[i] < 3 * width
    rms = result.residual_rms["acceleration"]
    a = np.loadtxt(path, delimiter=",", skiprows=1)[:, 2]
    assert rms == pytest.approx(noise * np.sqrt(np.mean(a**2)), rel=0.3)  # the fit leaves the noise


def _dyno_damper():
    d = thesis_car(2).damper
    return OrificeDamper(d.piston_area, d.orifice_area, d.viscous_coefficient, d.bernoulli_coefficient,
                         rebound_factor=1.6, coulomb_friction=60.0, blowoff=BlowOff(2.0e6, 0.1))


def _dyno_file(path, damper, noise=0.005, seed=0):
    v = np.linspace(-1.2, 1.2, 161)
    f = dyno_force(damper, v)
    f = f + noise * np.sqrt(np.mean(f**2)) * np.random.default_rng(seed).standard_normal(v.size)
    np.savetxt(path, np.column_stack([v / INCH, f]), delimiter=",", header="velocity [in/s],force [N]", comments="",
               fmt="%.12g")
    return path


def test_dyno_curve_of_a_known_damper_is_recovered(tmp_path):
    damper = _dyno_damper()
    path = _dyno_file(tmp_path / "dyno.csv", damper)
    truth = {"damper.viscous_coefficient": damper.viscous_coefficient,
             "damper.bernoulli_coefficient": damper.bernoulli_coefficient, "damper.rebound_factor": 1.6,
             "damper.coulomb_friction": 60.0, "blowoff.pressure": 2.0e6}
    result = identify(path, damper="2", fit_names=list(truth), global_points=64, bootstrap=0)
    assert result.converged and not result.warnings
    for name, value in truth.items():
        low, high = result.interval(name)
        assert low <= value <= high and high - low < 0.3 * value, (name, value, low, high)


def test_dyno_cannot_separate_the_coefficients_from_both_factors(tmp_path):
    """F = c(V) (Cv m V + Cb m^2 V|V|): Cv, Cb, and both direction factors leave one scale free."""
    path = _dyno_file(tmp_path / "dyno.csv", thesis_car(2).damper, noise=0.005)
    result = identify(path, damper="2", global_points=16, bootstrap=0,
                      fit_names="damper.viscous_coefficient,damper.bernoulli_coefficient,"
                                "damper.compression_factor,damper.rebound_factor")
    assert any("not identifiable" in w for w in result.warnings)
    assert any("correlated" in w for w in result.warnings)


def test_table_of_runs_recovers_a_known_valve_frequency(tmp_path):
    car = thesis_car(1)
    true = with_parameters(car, ["valve.natural_frequency"], [45.0])
    runs = [("step", 0.5, None), ("step", 1.0, None), ("ramp", 1.0, 15.0), ("ramp", 1.5, 30.0)]
    rng = np.random.default_rng(5)
    lines = ["input,height [in],velocity [in/s],overshoot_percent [%],peak_acceleration [in/s^2],peak_jerk [in/s^3]"]
    from smoothride.roads import Ramp, Step

    for kind, h, v in runs:
        road = Step(h * INCH) if kind == "step" else Ramp(h * INCH, v * INCH)
        (s,) = simulate_batch([true], road, 1.5)
        noisy = [x * (1 + 0.01 * rng.standard_normal())
                 for x in (s.overshoot_percent, s.peak_acceleration / INCH, s.peak_jerk / INCH)]
        lines.append(f"{kind},{h},{'' if v is None else v}," + ",".join(f"{x:.6g}" for x in noisy))
    path = tmp_path / "runs.csv"
    path.write_text("\n".join(lines) + "\n")
    result = identify(path, fit_names="valve.natural_frequency", global_points=32, bootstrap=0)
    assert result.converged
    low, high = result.interval("valve.natural_frequency")
    assert abs(result.value("valve.natural_frequency") - 45.0) <= 0.75 * (high - low) and high - low < 10.0
    assert set(result.residual_rms) == {"overshoot_percent", "peak_acceleration", "peak_jerk"}


def test_an_estimate_on_its_bound_is_warned_about(tmp_path):
    path = _record(tmp_path / "r.csv", with_parameters(thesis_car(1), ["valve.natural_frequency"], [90.0]), 0.02, 1)
    result = identify(path, fit_names="valve.natural_frequency", bounds={"valve.natural_frequency": (30.0, 60.0)},
                      global_points=8, bootstrap=0)
    assert any("upper bound" in w for w in result.warnings)


def test_valve_parameters_on_a_car_without_valve_are_refused():
    from smoothride.identify.records import Run

    runs = [Run("step", INCH, math.nan, 0.6, {"peak_jerk": 100.0}), Run("step", 2 * INCH, math.nan, 0.6,
                                                                         {"peak_jerk": 200.0})]
    assert runs_problem(thesis_car(2), runs, ["vehicle.sprung_mass"]).channels[0].name == "peak_jerk"
    with pytest.raises(ParameterError, match="the damper has no valve"):
        runs_problem(thesis_car(2), runs, ["valve.natural_frequency"])


@pytest.mark.parametrize("text, message", [
    ("time [s],road [m]\n" + "".join(f"{i * 0.01},{i * 1e-3}\n" for i in range(40)), "needs the column 'acceleration'"),
    ("time [s],road [m],acceleration [m/s^2]\n" + "".join(f"{i * 0.01},0,{i}\n" for i in range(5)), "too short"),
    ("time [s],road [m],acceleration [m/s^2]\n" + "".join(f"{i * 0.01},0.01,{i}\n" for i in range(40)),
     "no excitation"),
    ("time [s],road [m],acceleration [m/s^2]\n" + "".join(f"{i * 0.01},{i},{'nan' if i == 7 else i}\n"
                                                       for i in range(40)),
     "line 9: column 'acceleration' is not a finite"),
    ("time,road [m],acceleration [m/s^2]\n" + "".join(f"{i * 0.01},{i},{i}\n" for i in range(40)),
     "column 1 ('time'): no unit"),
    ("time [s],road [m],acceleration [m/s^2],speed [m/s]\n" + "".join(f"{i * 0.01},{i},{i},1\n" for i in range(40)),
     "column 4 ('speed'): not a column of a response record"),
    ("velocity [m/s],force [N]\n" + "".join(f"0.5,{i}\n" for i in range(40)), "no excitation"),
    ("input,height [in],overshoot_percent [%]\nstairs,1,30\nstep,1,40\n", "line 2: input 'stairs'"),
    ("input,height [in],velocity [in/s],overshoot_percent [%]\nramp,1,,30\nstep,1,,40\n", "line 2: a ramp needs"),
    ("colour,size\nred,1\nblue,2\n", "is none of a response record"),
])
def test_bad_records_are_refused_in_one_line_naming_the_file(tmp_path, text, message):
    path = tmp_path / "bad.csv"
    path.write_text(text)
    with pytest.raises(ConfigError, match=re.escape(message)) as info:
        read_record(path)
    assert str(path) in str(info.value) and "\n" not in str(info.value)
    out = run_cli("identify", path, "--fit", "valve.natural_frequency")
    assert out.exit_code == 2 and out.stderr.startswith("ConfigError: ") and out.stderr.count("\n") == 1


def test_fit_and_bounds_options_are_checked():
    assert parse_fit("valve.mass, valve.natural_frequency") == ("valve.mass", "valve.natural_frequency")
    with pytest.raises(ParameterError, match="not a parameter that can be fitted"):
        parse_fit("valve.colour")
    assert parse_bounds(["valve.natural_frequency=20:200 rad/s"]) == {"valve.natural_frequency": (20.0, 200.0)}
    low, high = parse_bounds(["valve.natural_frequency=1 Hz:10 Hz"])["valve.natural_frequency"]
    assert (low, high) == pytest.approx((2 * math.pi, 20 * math.pi))
    assert parse_bounds(["valve.max_opening=1:10 mm"])["valve.max_opening"] == pytest.approx((0.001, 0.01))
    assert parse_bounds(["valve.area_ratio=1.5:4"])["valve.area_ratio"] == (1.5, 4.0)
    with pytest.raises(ParameterError, match="needs a unit"):
        parse_bounds(["valve.max_opening=1:10"])
    with pytest.raises(ParameterError, match="PARAM=LOW:HIGH"):
        parse_bounds(["valve.max_opening=1 mm"])
    with pytest.raises(ParameterError, match="lower bound must be below"):
        parse_bounds(["valve.area_ratio=4:1.5"])


def test_cli_json_and_report(tmp_path):
    path = _record(tmp_path / "rec.csv", with_parameters(thesis_car(1), ["valve.natural_frequency"], [90.0]), 0.05, 2,
                   header=("time [ms]", "road [mm]", "acceleration [g]"))
    data = np.loadtxt(path, delimiter=",", skiprows=1)
    data[:, 0] *= 1e3
    data[:, 1] *= 1e3
    data[:, 2] /= 9.80665
    np.savetxt(path, data, delimiter=",", header="time [ms],road [mm],acceleration [g]", comments="", fmt="%.12g")
    out = run_cli("identify", path, "--fit", "valve.natural_frequency", "--bounds",
                  "valve.natural_frequency=30:200 rad/s", "--global-points", "8", "--bootstrap", "4", "--json",
                  "--out", tmp_path / "out")
    assert out.exit_code == 0, out.stderr
    doc = json.loads(out.stdout)
    assert {"parameters", "residual_rms", "correlation", "evaluations", "converged", "warnings"} <= set(doc)
    p = doc["parameters"]["valve.natural_frequency"]
    assert {"value", "unit", "ci_low", "ci_high"} <= set(p) and p["unit"] == "rad/s"
    assert p["ci_low"] <= 90.0 <= p["ci_high"]
    assert doc["correlation"] == {"valve.natural_frequency": {"valve.natural_frequency": 1.0}}
    assert doc["converged"] is True and doc["evaluations"] > 8
    assert doc["residual_rms"]["acceleration"]["unit"] == "m/s^2"
    html = (tmp_path / "out" / "report.html").read_text()
    assert "data:image/png;base64," in html and "http" not in html.replace("http-equiv", "")
    assert json.loads((tmp_path / "out" / "identification.json").read_text())["parameters"].keys() == {
        "valve.natural_frequency"}
    text = run_cli("identify", path, "--fit", "valve.natural_frequency", "--global-points", "4", "--bootstrap", "0")
    assert text.exit_code == 0 and "valve.natural_frequency" in text.stdout and "95 % interval" in text.stdout
