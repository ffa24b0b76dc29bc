"""Roads at speed and `smoothride compare`."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

from smoothride.commands._roads import parse_road
from smoothride.errors import ParameterError
from smoothride.roads.events import BumpRoad, WashboardRoad, bump_road, washboard_road
from smoothride.roads.inputs import ProfileRoad
from smoothride.roads.iso8608 import ISO8608Road
from tests.conftest import run_cli

INCH = 0.0254
MPH = 0.44704


def test_square_corner_is_enveloped_in_the_thesis_time_at_20_mph():
    road = bump_road(INCH, 1.0, 20 * MPH)
    t, z = road.times, road.heights
    rising = t[1:][np.diff(z) > 0]
    assert rising.max() - rising.min() == pytest.approx(0.015, abs=0.001)  # Chapter III
    assert np.max(z) == pytest.approx(INCH)


def test_washboard_at_30_mph_forces_at_18_rad_s():
    road = washboard_road(INCH, 30 * MPH, 2.0)
    z, t = road.heights, road.times
    crossings = t[1:][(z[:-1] < 0) & (z[1:] >= 0)]
    omega = 2 * math.pi / np.mean(np.diff(crossings))
    assert omega == pytest.approx(17.95, abs=0.05)  # Chapter IV: "18 rad/sec"


def test_road_spec_errors():
    with pytest.raises(ParameterError, match="iso8608"):
        parse_road("iso8608")
    with pytest.raises(ParameterError, match="use"):
        parse_road("cobbles")
    with pytest.raises(ParameterError, match="road_class = 'Z'"):
        parse_road("iso8608:Z")


def test_road_specs_read_into_road_objects_that_write_them_back():
    """``--road`` text -> the road object; its ``spec`` is the text with the defaults written out."""
    cases = {"iso8608:C": ISO8608Road("C"), "bump": BumpRoad(INCH, 0.3), "bump:1:30": BumpRoad(INCH, 30.0),
             "pothole:2": BumpRoad(-2 * INCH, 0.3), "washboard": WashboardRoad(INCH),
             "profile:road.csv": ProfileRoad("road.csv")}
    for text, road in cases.items():
        assert parse_road(text) == road
    assert [parse_road(text).spec for text in cases] == ["iso8608:C", "bump:1:0.3", "bump:1:30", "pothole:2:0.3",
                                                         "washboard:1", "profile:road.csv"]
    assert np.array_equal(parse_road("bump").profile(20 * MPH, 1.0).heights, bump_road(INCH, 0.3, 20 * MPH).heights)


def test_compare_json(tmp_path):
    proc = run_cli("compare", "--duration", "3 s", "--json", "--out", tmp_path / "c")
    assert proc.exit_code == 0, proc.stderr
    doc = json.loads(proc.stdout)
    assert set(doc["dampers"]) == {"shock #1", "shock #2", "shock #3", "inertial valve (designed)"}
    for entry in doc["dampers"].values():
        assert {"weighted_rms", "vibration_dose_value", "peak_jerk", "rms_jerk", "rms_dynamic_tire_load",
                "peak_travel", "liftoff_fraction"} <= set(entry)
    d = doc["dampers"]
    assert d["shock #2"]["rms_jerk"] > d["shock #1"]["rms_jerk"]  # the stiff symmetric damper is the harshest
    assert (tmp_path / "c" / "report.html").stat().st_size > 0


def test_profile_csv_against_distance_at_speed(tmp_path):
    path = tmp_path / "road.csv"
    path.write_text("distance [m],height [mm]\n0,0\n10,0\n10.5,25.4\n100,25.4\n")
    road = parse_road(f"profile:{path}").profile(20.0, 3.0)
    assert road.times[2] == pytest.approx(10.5 / 20.0) and road.heights[-1] == pytest.approx(INCH)


def test_compare_full_car_on_two_tracks():
    proc = run_cli("compare", "--model", "full", "--duration", "2 s", "--json")
    assert proc.exit_code == 0, proc.stderr
    doc = json.loads(proc.stdout)
    assert doc["model"] == "full"
    d = doc["dampers"]
    assert d["shock #2"]["rms_jerk"] > d["shock #1"]["rms_jerk"] > 0


def test_compare_in_inch_pound_units_converts_every_metric():
    si = json.loads(run_cli("compare", "--road", "bump", "--speed", "20 mph", "--duration", "1 s", "--json").stdout)
    ips = json.loads(run_cli("compare", "--road", "bump", "--speed", "20 mph", "--duration", "1 s", "--json",
                             "--units", "ips").stdout)
    assert ips["units"]["peak_jerk"] == "in/s^3" and ips["units"]["rms_dynamic_tire_load"] == "lbf"
    assert ips["units"]["vibration_dose_value"] == "in/s^1.75" and ips["units"]["crest_factor"] == ""
    for name, metrics in si["dampers"].items():
        assert ips["dampers"][name]["peak_jerk"] == pytest.approx(metrics["peak_jerk"] / 0.0254, rel=1e-12)
        assert ips["dampers"][name]["crest_factor"] == metrics["crest_factor"]
