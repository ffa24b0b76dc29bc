"""The benchmark of issue 17 on a tiny configuration (every concept, two roads, four sweep points).

The fronts are non-dominated sets within the travel limit; the matched comparison respects the
reference's tyre load and travel; the same seeds give the same document and report; a tuned point
simulated alone gives the front's numbers; the CLI's JSON carries the fields issue 17 names.
"""

from __future__ import annotations

import json
import math
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

import smoothride.benchmark as bm
from smoothride.benchmark.concepts import CONCEPT_NAMES, benchmark_concepts
from smoothride.benchmark.measures import MEASURES, run_measures
from smoothride.benchmark.roads import KM_H, RoadCase
from smoothride.benchmark.run import BenchmarkSettings
from smoothride.benchmark.tuning import (
    TuningSettings,
    concept_of,
    non_dominated,
    nondominated_layers,
)
from smoothride.dampers import LinearDamper
from smoothride.errors import ParameterError
from smoothride.roads.events import BumpRoad
from smoothride.roads.iso8608 import ISO8608Road
from smoothride.simulation import simulate
from tests.conftest import run_cli


def tiny_settings(seeds: int = 2) -> BenchmarkSettings:
    """Every concept on a 1.5 s ISO 8608 C road at 80 km/h (``seeds`` seeds) and a 1 s square edge,
    four sweep points each, three candidates per road."""
    roads = (RoadCase("iso8608:C", ISO8608Road("C"), 80 * KM_H, 1.5, tuple(range(seeds))),
             RoadCase("edge", BumpRoad(0.0254, 30.0), 20 * 0.44704, 1.0, comfort="vibration_dose_value"))
    return BenchmarkSettings(roads, TuningSettings(base_exponent=2, max_exponent=2, candidates=3), "tiny")


@pytest.fixture(scope="module")
def car():
    return bm.benchmark_car("thesis")[0]


@pytest.fixture(scope="module")
def doc(car):
    return bm.run_benchmark(car, tiny_settings(), "thesis")


def _without_timing(d: dict) -> dict:
    return {k: v for k, v in d.items() if k != "timing"}


# --------------------------------------------------------------------------- the filter


def test_the_screen_runs_the_sweeps_cars_as_columns_as_simulate_batch_runs_them(car):
    """Each concept's cars packed once, each seed's road written into their rows: the screen's
    measures equal, to the bit, those of simulate_batch's summaries on each seed."""
    from smoothride.benchmark.measures import SUMMARY_SOURCES, measures_of
    from smoothride.benchmark.tuning import screen, sobol_points, sweep_cars
    from smoothride.simulation import simulate_batch

    road_case = RoadCase("iso8608:C", ISO8608Road("C"), 80 * KM_H, 0.4, (0, 1))
    for name in ("skyhook", "inertial_valve", "inerter_series"):
        concept = concept_of(car, name)
        _, cars = sweep_cars(car, concept, sobol_points(len(concept.parameters), 3, 0))
        expected = []
        for seed in road_case.seeds:
            summaries = simulate_batch(cars, road_case.profile(seed), road_case.duration)
            expected.append(measures_of({f: [getattr(s, f) for s in summaries] for f in SUMMARY_SOURCES.values()}, car))
        np.testing.assert_array_equal(screen(cars, road_case), np.array(expected))


def test_non_dominated_keeps_exactly_the_pareto_set():
    f = np.array([[1, 5], [2, 2], [3, 1], [3, 3], [2, 2], [5, 5], [np.nan, 0.0], [np.inf, 0.0]])
    assert non_dominated(f).tolist() == [True, True, True, False, True, False, False, False]
    layers = nondominated_layers(f, 5)
    assert set(layers[:4]) == {0, 1, 2, 4} and layers[4] == 3


def test_every_concept_builds_at_the_corners_of_its_box():
    for source in ("thesis", "modern"):
        car = bm.benchmark_car(source)[0]
        concepts = benchmark_concepts(car)
        assert tuple(c.name for c in concepts) == CONCEPT_NAMES
        for concept in concepts:
            d = len(concept.parameters)
            for u in (np.zeros(d), np.full(d, 0.999)):
                car.with_damper(concept.build(concept.values(u[None, :])[0]))


def test_the_modern_car_is_matlabs_active_suspension_example():
    car, _ = bm.benchmark_car("modern")
    assert (car.sprung_mass, car.unsprung_mass, car.suspension_rate, car.tire_rate) == (300.0, 60.0, 16000.0, 190000.0)
    assert car.damper == LinearDamper(1000.0) and car.tire_can_lift


# --------------------------------------------------------------------------- the fronts


def _dominates(a: dict, b: dict, comfort: str) -> bool:
    fa, fb = (a[comfort], a["tire_load_ratio"]), (b[comfort], b["tire_load_ratio"])
    return all(x <= y for x, y in zip(fa, fb)) and any(x < y for x, y in zip(fa, fb))


def test_every_concept_has_a_front_entry_on_every_road(doc):
    keys = {(f["key"], f["concept"]) for f in doc["fronts"]}
    assert keys == {(r["key"], c) for r in doc["settings"]["roads"] for c in CONCEPT_NAMES}


def test_tuned_fronts_are_non_dominated_sets_within_the_travel_limit(doc):
    roads = {r["key"]: r for r in doc["settings"]["roads"]}
    for front in doc["fronts"]:
        comfort = roads[front["key"]]["comfort"]
        points = front["points"]
        candidates = [p for p in doc["candidates"][front["concept"]][front["key"]] if p["feasible"]]
        for p in points:
            assert p["peak_travel"] <= front["travel_limit"]
            assert not any(_dominates(q, p, comfort) for q in candidates)
        # every feasible candidate the front leaves out is dominated by a front point (or equals one)
        for q in candidates:
            assert q in points or any(_dominates(p, q, comfort) or p == q for p in points)


def test_matched_comparison_respects_its_constraints(doc):
    for row in doc["matched"]:
        ref = doc["reference"][row["key"]]
        ok = [p for p in doc["candidates"][row["concept"]][row["key"]]
              if p["tire_load_ratio"] <= ref["tire_load_ratio"] and p["peak_travel"] <= ref["peak_travel"]]
        if row["point"] is None:
            assert not ok and row["rank"] is None
            continue
        p = row["point"]
        assert p["tire_load_ratio"] <= ref["tire_load_ratio"] and p["peak_travel"] <= ref["peak_travel"]
        assert p[row["comfort_measure"]] == min(q[row["comfort_measure"]] for q in ok)
        change = 100 * (p[row["comfort_measure"]] - ref[row["comfort_measure"]]) / ref[row["comfort_measure"]]
        assert row["comfort_change_percent"] == pytest.approx(change)


def test_a_tuned_point_simulated_alone_gives_the_fronts_numbers(doc, car):
    settings = tiny_settings()
    checked = 0
    for front in doc["fronts"]:
        if not front["points"] or front["concept"] not in ("inertial_valve", "skyhook", "inerter_series", "orifice"):
            continue
        road = next(rc for rc in settings.roads if rc.key == front["key"])
        point = front["points"][0]
        concept = concept_of(car, front["concept"])
        alone = car.with_damper(concept.build(point["parameters"]))
        runs = [run_measures(simulate(alone, road.profile(s), road.duration), alone) for s in road.seeds]
        mean = np.mean([[getattr(r, name) for name in MEASURES] for r in runs], axis=0)
        for name, value in zip(MEASURES, mean, strict=True):
            assert value == pytest.approx(point[name], rel=1e-12, abs=1e-15), (front["concept"], name)
        checked += 1
    assert checked >= 2


def test_the_same_seeds_give_the_same_report(doc, car, tmp_path):
    from smoothride.report.benchmark import write_benchmark

    again = bm.run_benchmark(car, tiny_settings(), "thesis")
    assert json.dumps(_without_timing(again), sort_keys=True) == json.dumps(_without_timing(doc), sort_keys=True)
    pages = [write_benchmark(tmp_path / name, _without_timing(d)).read_bytes()
             for name, d in (("a", doc), ("b", again))]
    assert pages[0] == pages[1]
    assert b"Verdict on the thesis" in pages[0] and (tmp_path / "a" / "fronts.png").stat().st_size > 0


def test_another_seed_set_gives_other_random_road_numbers(doc, car):
    one = bm.run_benchmark(car, replace(tiny_settings(1), roads=tiny_settings(1).roads[:1]), "thesis")
    key = "iso8608:C@80km/h"
    assert one["reference"][key]["comfort_weighted_rms"] != doc["reference"][key]["comfort_weighted_rms"]
    assert one["reference"][key]["spread"]["comfort_weighted_rms"] == 0.0
    assert doc["reference"][key]["spread"]["comfort_weighted_rms"] > 0.0


def test_verdict_states_its_numbers(doc):
    v = doc["verdict"]
    assert set(v["concepts"]) == {"inertial_valve", "inertial_valve_double"}
    for s in v["concepts"].values():
        assert len(s["improves"]) + len(s["does_not"]) == v["roads"]
        assert set(s["versus"]) == set(CONCEPT_NAMES) - {next(k for k in v["concepts"] if v["concepts"][k] is s)}
    assert "inertial valve" in v["text"]


# --------------------------------------------------------------------------- the command


def test_cli_json_has_the_fields_issue_17_names(monkeypatch, tmp_path):
    monkeypatch.setattr(bm, "quick_settings", lambda seeds=2: tiny_settings(seeds))
    result = run_cli("benchmark", "modern", "--quick", "--seeds", "2", "--json", "--out", str(tmp_path / "out"))
    assert result.exit_code == 0, result.stderr
    out = json.loads(result.stdout)
    assert {"car", "concepts", "fronts", "matched", "verdict"} <= set(out)
    assert out["car"]["sprung_mass"] == 300.0
    assert [c["name"] for c in out["concepts"]] == list(CONCEPT_NAMES)
    assert all({"name", "type", "tuned_parameters"} <= set(c) for c in out["concepts"])
    for front in out["fronts"]:
        assert {"road", "speed_m_s", "concept", "points"} <= set(front)
        for p in front["points"]:
            assert {"comfort_weighted_rms", "vibration_dose_value", "rms_jerk", "tire_load_ratio", "peak_travel",
                    "parameters"} <= set(p)
            assert all(math.isfinite(p[k]) for k in ("comfort_weighted_rms", "tire_load_ratio"))
    assert {"road", "speed_m_s", "concept", "point"} <= set(out["matched"][0])
    assert isinstance(out["verdict"]["text"], str) and "concepts" in out["verdict"]
    page = Path(tmp_path / "out" / "report.html").read_text()
    assert "transmissibility.png" in page  # the modern car's reference is linear: closed form shown


def test_only_runs_the_road_cases_named_and_refuses_one_it_lacks(car):
    settings = bm.only_roads(bm.full_settings(1), ["pothole@32km/h", " iso8608:C@80km/h"])
    assert [rc.key for rc in settings.roads] == ["iso8608:C@80km/h", "pothole@32km/h"]
    assert set(bm.road_keys()) == {rc.key for rc in bm.full_settings(1).roads}
    with pytest.raises(ParameterError, match=r"only = 'iso8608:C@80km/h,bogus': the quick benchmark has no road "
                                             r"case 'bogus'; one of iso8608:C@80km/h, edge@32km/h, pothole@32km/h"):
        bm.only_roads(bm.quick_settings(1), ["iso8608:C@80km/h", "bogus"])


def test_cli_only_runs_one_road_case_and_its_help_names_every_key(monkeypatch):
    """``--only`` takes the benchmark's keys (its --help gives them all) and runs those road cases alone."""
    import re

    help_text = " ".join(run_cli("benchmark", "--help").stdout.split())
    classes = re.search(r"classes ([A-E])-([A-E]) at 30, 80, 130 km/h", help_text).group(1, 2)
    for key in bm.road_keys():
        if key.startswith("iso8608:"):
            assert classes[0] <= key[8] <= classes[1] and key.split("@")[1] in ("30km/h", "80km/h", "130km/h")
        else:
            assert key in help_text
    monkeypatch.setattr(bm, "quick_settings", lambda seeds=2: tiny_settings(seeds))
    doc = json.loads(run_cli("benchmark", "--quick", "--only", "edge@32km/h", "--json").stdout)
    assert {f["key"] for f in doc["fronts"]} == {"edge@32km/h"}
    refused = run_cli("benchmark", "--quick", "--only", "nowhere")
    assert refused.exit_code == 2 and "Traceback" not in refused.stderr
    assert "--only = 'nowhere'" in refused.stderr and "edge@32km/h" in refused.stderr


def test_cli_refuses_a_missing_car_file_in_one_line(tmp_path):
    result = run_cli("benchmark", str(tmp_path / "missing.toml"), "--quick")
    assert result.exit_code == 2
    assert "Traceback" not in result.stderr and "missing.toml" in result.stderr.splitlines()[-1]
