"""Parameter studies: chunks, resume after SIGKILL, Dask, failures kept, never lost."""

from __future__ import annotations

import itertools
import json
import os
import signal
import subprocess
import sys
import time
import warnings

import numpy as np
import pandas as pd
import pytest

import smoothride as sr
from smoothride import parallel
from smoothride.studies import engine, lock, store
from smoothride.studies.cases import apply
from smoothride.studies.spec import load_study, parse_study
from smoothride.thesis.presets import thesis_car

STUDY = """
[study]
name = "test"
duration = "{duration}"
chunk_size = {chunk}

[base]
preset = 1

[input]
type = "step"
height = "1 in"

[vary]
"valve.natural_frequency" = {{ grid = ["20 rad/s", "160 rad/s", {n_freq}] }}
"vehicle.tire_rate" = {{ values = ["600 lbf/in", "1200 lbf/in"] }}

[metrics]
keep = ["max_jerk", "overshoot_percent", "max_acceleration"]
"""


def _study(tmp_path, name="study.toml", duration="1.3 s", chunk=5, n_freq=8):
    path = tmp_path / name
    path.write_text(STUDY.format(duration=duration, chunk=chunk, n_freq=n_freq))
    return path


def test_grid_study_matches_direct_simulation(tmp_path):
    study = load_study(_study(tmp_path))
    out = tmp_path / "out"
    assert engine.run(study, out) == study.n_chunks == 4
    df = engine.read_results(out)
    assert list(df["case"]) == list(range(16)) and (df["status"] == "ok").all()
    base = thesis_car(1)
    cars = [apply(base, study.names, row, study.raw) for row in study.values]
    direct = sr.simulate_batch(cars, sr.Step(0.0254), 1.3)
    np.testing.assert_allclose(df["max_jerk"], [s.max_jerk for s in direct], rtol=1e-12)
    # the valve re-sized as the thesis's program does: r_max = A2 / omega_n^2
    car = cars[3]
    assert car.damper.valve.max_opening == pytest.approx(car.tire_rate * 0.0254 / car.unsprung_mass
                                                         / car.damper.valve.natural_frequency**2)
    assert engine.run(study, out) == 0  # complete: nothing recomputed


def test_sigkilled_sweep_resumes_to_the_uninterrupted_result(tmp_path):
    path = _study(tmp_path, duration="4 s", chunk=4, n_freq=60)
    cmd = [sys.executable, "-m", "smoothride.cli", "sweep", str(path), "--out"]
    killed = tmp_path / "killed"
    proc = subprocess.Popen(cmd + [str(killed)], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    deadline = time.time() + 300
    while time.time() < deadline and len(list((killed / "chunks").glob("chunk-*.parquet"))) < 3:
        time.sleep(0.02)
    proc.send_signal(signal.SIGKILL)
    proc.wait()
    partial = len(list((killed / "chunks").glob("chunk-*.parquet")))
    assert 3 <= partial < 30, "the kill must land mid-run"
    assert subprocess.run(cmd + [str(killed)], capture_output=True, timeout=600, check=False).returncode == 0
    clean = tmp_path / "clean"
    assert subprocess.run(cmd + [str(clean)], capture_output=True, timeout=600, check=False).returncode == 0
    a, b = engine.read_results(killed), engine.read_results(clean)
    assert list(a["case"]) == list(range(120)) and a["case"].is_unique
    pd.testing.assert_frame_equal(a, b)
    assert not list((killed / "chunks").glob(".*.tmp"))


def test_a_killed_write_leaves_no_temporary_behind(tmp_path):
    """A run killed inside a chunk's write leaves its temporary file; the next run on the same
    host deletes it (also one named with this very process's id), but not one that a live
    process is still writing, nor another host's or one of another form."""
    study = load_study(_study(tmp_path))
    out = tmp_path / "out"
    chunks = out / "chunks"
    chunks.mkdir(parents=True)
    gone = subprocess.Popen([sys.executable, "-c", "pass"])
    gone.wait()
    names = {
        "stale": f".chunk-000001.parquet.{lock.HOST}.{gone.pid}.tmp",
        "own id": f".chunk-000004.parquet.{lock.HOST}.{os.getpid()}.tmp",
        "live": f".chunk-000002.parquet.{lock.HOST}.{os.getppid()}.tmp",
        "other host": f".chunk-000003.parquet.elsewhere-0.{gone.pid}.tmp",
        "odd digits": f".chunk-000005.parquet.{lock.HOST}.\u00b2\u00b3.tmp",
        "huge pid": f".chunk-000006.parquet.{lock.HOST}.99999999999999999999.tmp",
        "too many digits": f".chunk-000007.parquet.{lock.HOST}.9999999999.tmp",
    }
    for name in names.values():
        (chunks / name).write_bytes(b"half a chunk")
    store.prepare(study, out)
    left = {label for label, name in names.items() if (chunks / name).exists()}
    assert left == {"live", "other host", "odd digits", "huge pid", "too many digits"}


def test_invalid_cases_are_recorded_not_dropped(tmp_path):
    raw = {"study": {"chunk_size": 3}, "base": {"preset": 2},
           "vary": {"vehicle.sprung_mass": {"values": ["0 kg", "500 kg", "-3 kg"]}}, "metrics": {"keep": ["max_jerk"]}}
    study = parse_study(raw)
    engine.run(study, tmp_path / "o")
    df = engine.read_results(tmp_path / "o")
    assert list(df["status"]) == ["invalid", "ok", "invalid"]
    assert "sprung_mass" in df["message"][0] and np.isnan(df["max_jerk"][0]) and df["max_jerk"][1] > 0
    assert engine.status(tmp_path / "o")["cases_not_ok"] == 2


def test_results_folder_belongs_to_one_study(tmp_path):
    engine.run(load_study(_study(tmp_path)), tmp_path / "o")
    other = load_study(_study(tmp_path, "other.toml", n_freq=3))
    with pytest.raises(sr.ConfigError, match="another study"):
        engine.run(other, tmp_path / "o")
    manifest = json.loads((tmp_path / "o" / "manifest.json").read_text())
    assert manifest["n_cases"] == 16 and manifest["version"] == sr.__version__


def test_dask_local_cluster_equals_in_process_and_survives_a_killed_worker(tmp_path):
    pytest.importorskip("dask.distributed")
    study = load_study(_study(tmp_path, chunk=2, n_freq=10))
    engine.run(study, tmp_path / "local")
    executor = parallel.Dask(workers=2)
    try:
        first = {"killed": False}
        real_map = executor.map

        def map_and_kill(fn, jobs):
            for item in real_map(fn, jobs):
                if not first["killed"]:  # kill one worker process after the first result
                    nanny = next(iter(executor._cluster.workers.values()))
                    os.kill(nanny.process.process.pid, signal.SIGKILL)
                    first["killed"] = True
                yield item

        executor.map = map_and_kill
        engine.run(study, tmp_path / "dask", executor)
    finally:
        executor.close()
    assert first["killed"]
    pd.testing.assert_frame_equal(engine.read_results(tmp_path / "dask"), engine.read_results(tmp_path / "local"))


def test_bad_study_files_give_clear_errors(tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_text('[vary]\n"vehicle.wings" = { values = [1] }\n')
    with pytest.raises(sr.ConfigError, match=r"vehicle\.wings"):
        load_study(bad)
    bad.write_text('[vary]\n"vehicle.tire_rate" = { grid = ["1 m", "2 m", 3] }\n')
    with pytest.raises(sr.ConfigError, match="tire_rate"):
        load_study(bad)


def test_samples_crossed_with_a_grid(tmp_path):
    """[sample] and [vary] together: every sample row meets every grid point, the grid innermost."""
    raw = {"study": {"chunk_size": 6, "seed": 3}, "base": {"preset": 1},
           "sample": {"method": "lhs", "n": 4, "vehicle.sprung_mass": {"range": ["400 kg", "600 kg"]}},
           "vary": {"valve.natural_frequency": {"values": ["40 rad/s", "60 rad/s", "80 rad/s"]}},
           "metrics": {"keep": ["max_jerk"]}}
    study = parse_study(raw)
    assert study.n_cases == 12 and study.names == ("vehicle.sprung_mass", "valve.natural_frequency")
    np.testing.assert_array_equal(study.values[:3, 1], [40.0, 60.0, 80.0])
    assert len(set(study.values[:3, 0])) == 1 and study.values[3, 0] != study.values[0, 0]
    raw["vary"]["vehicle.sprung_mass"] = {"values": ["500 kg"]}
    with pytest.raises(sr.ConfigError, match="both sampled and on the grid"):
        parse_study(raw)


@pytest.mark.parametrize("method", ["sobol", "lhs"])
def test_each_chunk_holds_the_rows_of_the_whole_draw(method):
    """A chunk's rows, made alone, are those of scipy's draw of all samples (scaled to the ranges),
    crossed with the grid, the grid innermost: to the bit, across chunks that split a sample's grid."""
    from scipy.stats import qmc

    raw = {"study": {"chunk_size": 7, "seed": 5}, "base": {"preset": 1},
           "sample": {"method": method, "n": 50, "vehicle.sprung_mass": {"range": ["400 kg", "600 kg"]},
                      "valve.natural_frequency": {"range": ["40 rad/s", "90 rad/s"]}},
           "vary": {"vehicle.tire_rate": {"values": ["100 kN/m", "200 kN/m", "300 kN/m"]}},
           "metrics": {"keep": ["max_jerk"]}}
    study = parse_study(raw)
    engine = (qmc.Sobol if method == "sobol" else qmc.LatinHypercube)(2, seed=5)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", UserWarning)  # Sobol's balance warning for 50 samples
        draw = qmc.scale(engine.random(50), [400.0, 40.0], [600.0, 90.0])
    expected = np.column_stack([np.repeat(draw, 3, axis=0), np.tile([1e5, 2e5, 3e5], 50)])
    chunks = [study.chunk(i) for i in range(study.n_chunks)]
    np.testing.assert_array_equal(np.concatenate([c for c, _ in chunks]), np.arange(150))
    np.testing.assert_array_equal(np.vstack([rows for _, rows in chunks]), expected)


def _last_chunk_traced(method: str, n: int):
    """A study of ``n`` samples of two parameters by ``method``, parsed and its last chunk made
    under tracemalloc (what they import imported before): the study, the chunk and the peak [B]."""
    import tracemalloc

    raw = {"study": {"chunk_size": 5000, "seed": 1}, "base": {"preset": 1},
           "sample": {"method": method, "n": n, "vehicle.sprung_mass": {"range": ["400 kg", "600 kg"]},
                      "valve.natural_frequency": {"range": ["40 rad/s", "90 rad/s"]}},
           "metrics": {"keep": ["max_jerk"]}}
    parse_study({**raw, "sample": {**raw["sample"], "n": 8}}).chunk(0)
    tracemalloc.start()
    try:
        study = parse_study(raw)
        cases, rows = study.chunk(study.n_chunks - 1)
        peak = tracemalloc.get_traced_memory()[1]
    finally:
        tracemalloc.stop()
    return study, cases, rows, peak


def test_a_sobol_study_of_ten_million_cases_takes_no_memory_for_its_table():
    """Sobol rows are drawn a chunk at a time: parsing 10^7 cases and making a chunk allocate
    kilobytes, not the 160 MB of the whole table (a Latin hypercube keeps its strata)."""
    study, cases, rows, peak = _last_chunk_traced("sobol", 10_000_000)
    assert study.n_cases == 10_000_000 and rows.shape == (5000, 2) and cases[-1] == 9_999_999
    assert peak < 5e6, peak


@pytest.mark.parametrize("dimension, n, seed", [(1, 1, 0), (2, 7, 3), (3, 1000, 12345), (5, 333, 1)])
def test_a_latin_hypercubes_strata_and_chunks_are_scipys_draw(dimension, n, seed):
    """lhs_strata keeps scipy's permutations (4-byte integers) and lhs_rows draws a chunk's
    offsets again: every chunk equals the rows of qmc.LatinHypercube's whole draw, to the bit."""
    from scipy.stats import qmc

    from smoothride.studies.sampling import lhs_rows, lhs_strata

    draw = qmc.LatinHypercube(dimension, seed=seed).random(n)
    strata = lhs_strata(dimension, n, seed)
    assert strata.dtype == np.int32 and strata.shape == (dimension, n)
    edges = sorted({0, n, *np.random.default_rng(0).integers(0, n + 1, 4).tolist()})
    chunks = [lhs_rows(strata, seed, lo, hi) for lo, hi in itertools.pairwise(edges)]
    np.testing.assert_array_equal(np.vstack(chunks), draw)
    # numpy integers, as a loop over np.arange gives them, are taken too
    np.testing.assert_array_equal(lhs_rows(strata, np.int64(seed), np.int64(0), np.int64(n)), draw)


def test_a_latin_hypercube_study_holds_its_strata_only():
    """Parsing a Latin hypercube of 10^6 samples of two parameters and making its last chunk
    allocates its strata (8 MB) and a chunk, not the whole draw and scipy's temporaries (48 MB)."""
    _, cases, rows, peak = _last_chunk_traced("lhs", 1_000_000)
    assert rows.shape == (5000, 2) and cases[-1] == 999_999
    assert peak < 16e6, peak


def test_a_sobol_study_is_sized_by_what_it_holds_and_limited_to_scipys_points():
    """Sobol rows are not held, so 10^9 samples pass the memory check (a Latin hypercube of 10^10
    is refused before it is drawn); more points than scipy's Sobol sequence has are refused by name."""
    from smoothride.errors import ResourceLimitError

    def raw(method: str, n: int) -> dict:
        return {"study": {"chunk_size": 1000}, "base": {"preset": 1},
                "sample": {"method": method, "n": n, "vehicle.sprung_mass": {"range": ["400 kg", "600 kg"]},
                           "valve.natural_frequency": {"range": ["40 rad/s", "90 rad/s"]}},
                "metrics": {"keep": ["max_jerk"]}}

    assert parse_study(raw("sobol", 10**9)).n_cases == 10**9
    with pytest.raises(ResourceLimitError, match=r"1e\+10 cases x 2 parameters"):
        parse_study(raw("lhs", 10**10))
    with pytest.raises(sr.ConfigError, match=r"sample\.n = 1073741825: a Sobol sequence has at most 2\*\*30"):
        parse_study(raw("sobol", 2**30 + 1))


def test_shipped_thesis_study_is_a_plain_study():
    import tomllib
    from importlib.resources import files

    raw = tomllib.loads(files("smoothride.thesis").joinpath("thesis_design_study.toml").read_text())
    study = parse_study(raw)
    assert study.n_cases == 669 * 9
    assert list(study.values[:9, study.names.index("valve.natural_frequency")]) == list(range(20, 181, 20))


def test_per_case_best_valve_frequency_and_comfort_metrics(tmp_path):
    raw = {"study": {"chunk_size": 2}, "base": {"preset": 1},
           "vary": {"vehicle.tire_rate": {"values": ["900 lbf/in", "1200 lbf/in"]}},
           "metrics": {"keep": ["max_jerk", "comfort.rms_jerk", "comfort.weighted_rms"]},
           "optimize": {"parameter": "valve.natural_frequency", "range": ["20 rad/s", "200 rad/s"], "points": 13}}
    study = parse_study(raw)
    engine.run(study, tmp_path / "o")
    df = engine.read_results(tmp_path / "o")
    base = thesis_car(1)
    names = study.names + ("valve.natural_frequency",)
    for i, row in enumerate(study.values):
        fine = np.linspace(20.0, 200.0, 181)
        cars = [apply(base, names, np.append(row, w), raw) for w in fine]
        jerks = np.array([s.max_jerk for s in sr.simulate_batch(cars, sr.Step(0.0254), 1.3)])
        # two grids of 13 resolve the optimum to 180 / 144 = 1.25 rad/s
        assert abs(df["best.valve.natural_frequency"][i] - fine[np.argmin(jerks)]) <= 2.5
        assert df["best.max_jerk"][i] <= jerks.min() * 1.01
        car = apply(base, study.names, row, raw)
        from smoothride.comfort.ride import ride_metrics

        r = ride_metrics(sr.simulate(car, sr.Step(0.0254), 1.3), car.static_tire_load)
        assert df["comfort.rms_jerk"][i] == pytest.approx(r.rms_jerk, rel=1e-12)


@pytest.mark.parametrize("patch, needle", [
    ({"study": {"model": "half_car"}}, "study.model"),
    ({"vary": {"vehicle.tire_rate": {"range": ["600 lbf/in", "600 lbf/in"]}}}, "low < high"),
    ({"vary": {"vehicle.tire_rate": {"values": []}}}, "tire_rate"),
    ({"metrics": {"keep": ["comfort.happiness"]}}, "comfort.happiness"),
    ({"optimize": {"parameter": "valve.natural_frequency", "range": ["20 rad/s", "2 m"]}}, "natural_frequency"),
])
def test_invalid_study_definitions(patch, needle):
    raw = {"vary": {"vehicle.tire_rate": {"values": ["1000 lbf/in"]}}}
    raw.update(patch)
    with pytest.raises(sr.ParameterError, match=needle):  # ConfigError is a ParameterError
        parse_study(raw)


@pytest.mark.parametrize("travel", ["needed", "fixed"])
@pytest.mark.parametrize("names, row", [
    ((), ()),
    (("vehicle.sprung_mass",), (500.0,)),
    (("damper.orifice_area",), (4e-6,)),
    (("valve.mass",), (0.08,)),
    (("vehicle.tire_rate", "valve.natural_frequency", "valve.damping_ratio"), (2.0e5, 60.0, 0.4)),
])
def test_a_case_changes_what_it_varies_and_keeps_the_rest(names, row, travel):
    """apply: the varied values are taken, every other value is the base car's, and the valve
    is sized as retune_valve sizes it (travel 'needed') or keeps its travel ('fixed')."""
    from smoothride.design.procedure import retune_valve

    base = thesis_car(1)
    raw = {"base": {"preset": 1, "valve_travel": travel}}
    car = apply(base, names, row, raw)
    varied = dict(zip(names, row))
    for name in ("sprung_mass", "unsprung_mass", "suspension_rate", "tire_rate"):
        assert getattr(car, name) == varied.get(f"vehicle.{name}", getattr(base, name))
    for name in ("piston_area", "orifice_area", "viscous_coefficient", "bernoulli_coefficient"):
        assert getattr(car.damper.orifice, name) == varied.get(f"damper.{name}", getattr(base.damper.orifice, name))
    valve, base_valve = car.damper.valve, base.damper.valve
    wn = varied.get("valve.natural_frequency", base_valve.natural_frequency)
    assert valve.mass == varied.get("valve.mass", base_valve.mass)
    assert valve.natural_frequency == pytest.approx(wn, rel=1e-12)
    assert valve.damping_ratio == pytest.approx(varied.get("valve.damping_ratio", base_valve.damping_ratio), rel=1e-12)
    assert valve.max_area / car.damper.orifice.orifice_area == pytest.approx(
        base_valve.max_area / base.damper.orifice.orifice_area, rel=1e-12)
    if travel == "fixed":
        assert valve.max_opening == base_valve.max_opening
    else:
        assert valve.max_opening == retune_valve(car, wn).damper.valve.max_opening
