"""Results folders are verified, never trusted (issue 14, section 3), and the sweep's edges
(Dask addresses, --workers, a case that overflows) end in one line, never a traceback or a hang.

One test per kind of damage: each copies a finished folder, damages it, and checks that the next
run recomputes exactly what was damaged and ends with the results of an undamaged run.
"""

from __future__ import annotations

import json
import os
import shutil
import socket
import subprocess
import sys
import time

import pandas as pd
import pyarrow.parquet as pq
import pytest

import smoothride as sr
from smoothride import parallel
from smoothride.studies import engine, lock, read_results, store
from smoothride.studies.spec import load_study, parse_study
from tests.conftest import run_cli

STUDY = """
[study]
duration = "0.3 s"
chunk_size = 2

[base]
{base}

[vary]
"vehicle.tire_rate" = {{ values = ["600 lbf/in", "900 lbf/in", "1200 lbf/in", "1500 lbf/in", "1800 lbf/in"] }}

[metrics]
keep = ["max_jerk", "overshoot_percent"]
"""
CAR = """
[vehicle]
sprung_mass = "3.0 lbf*s^2/in"
unsprung_mass = "0.3 lbf*s^2/in"
suspension_rate = "100 lbf/in"
tire_rate = "1200 lbf/in"

[dampers.soft]
type = "orifice"
piston_area = "1 in^2"
orifice_area = "0.014 in^2"
viscous_coefficient = "0.1 lbf*s/in"
bernoulli_coefficient = "0.0001 lbf*s^2/in^2"
"""


def _study_file(folder, base="preset = 1"):
    folder.mkdir(parents=True, exist_ok=True)
    path = folder / "study.toml"
    path.write_text(STUDY.format(base=base))
    return path


@pytest.fixture(scope="module")
def finished(tmp_path_factory):
    """(study, a finished results folder of 5 cases in 3 chunks, its results)."""
    root = tmp_path_factory.mktemp("finished")
    study = load_study(_study_file(root))
    out = root / "out"
    assert engine.run(study, out) == 3
    return study, out, read_results(out)


@pytest.fixture
def copy(finished, tmp_path):
    """A fresh copy of the finished folder, and the study and results it holds."""
    study, out, results = finished
    shutil.copytree(out, tmp_path / "out")
    return study, tmp_path / "out", results


def _one_line(proc, needle):
    """The command ended with status 2 and one line on stderr that holds ``needle``."""
    assert proc.exit_code == 2 and proc.stderr.count("\n") == 1 and needle in proc.stderr, proc


def _rerun(study, out, results, recomputed):
    """Resume: exactly ``recomputed`` chunks are computed, and the results are the undamaged ones."""
    assert engine.run(study, out) == recomputed
    pd.testing.assert_frame_equal(read_results(out), results)
    st = engine.status(out)
    assert (st["chunks_done"], st["cases_done"], st["chunks_damaged"]) == (3, 5, 0)
    assert engine.run(study, out) == 0


def test_the_manifest_is_written_once_a_while_and_lists_every_chunk_however_the_run_ends(finished, tmp_path,
                                                                                        monkeypatch):
    """A run rewrites the manifest at most once every MANIFEST_SECONDS (not after every chunk: O(chunks^2)),
    and lists every chunk written when it ends: at its end, and when it is interrupted (the resume then
    computes only what is left)."""
    study, _, results = finished
    writes = []
    original = store.write_manifest
    monkeypatch.setattr(store, "write_manifest", lambda out, m, e: (writes.append(len(e)), original(out, m, e)))
    monkeypatch.setattr(engine, "MANIFEST_SECONDS", 3600.0)
    assert engine.run(study, tmp_path / "whole") == 3
    assert writes == [0, 3]  # the new manifest, then once at the end
    pd.testing.assert_frame_equal(read_results(tmp_path / "whole"), results)

    def interrupt(index, rows):
        if index == 1:
            raise KeyboardInterrupt

    writes.clear()
    with pytest.raises(KeyboardInterrupt):
        engine.run(study, tmp_path / "cut", progress=interrupt)
    assert writes == [0, 2] and engine.status(tmp_path / "cut")["chunks_done"] == 2
    assert engine.run(study, tmp_path / "cut") == 1
    pd.testing.assert_frame_equal(read_results(tmp_path / "cut"), results)


def test_manifest_records_each_chunk_and_every_unit(finished):
    study, out, results = finished
    manifest = json.loads((out / "manifest.json").read_text())
    entries = manifest["chunks"]
    assert [e["cases"] for e in entries] == [[0, 2], [2, 4], [4, 5]]
    assert [e["rows"] for e in entries] == [2, 2, 1]
    for e in entries:
        import hashlib

        assert e["sha256"] == hashlib.sha256((out / e["file"]).read_bytes()).hexdigest()
    assert manifest["units"] == {"case": "", "vehicle.tire_rate": "N/m", "max_jerk": "m/s^3",
                                 "overshoot_percent": "%", "status": "", "message": ""}
    schema = pq.read_schema(out / entries[0]["file"])
    assert schema.field("max_jerk").metadata[b"unit"] == b"m/s^3"
    meta = json.loads(schema.metadata[b"smoothride"])
    assert meta["study"] == study.digest == manifest["hash"] and meta["cases"] == [0, 2]
    assert list(results["case"]) == [0, 1, 2, 3, 4] and (results["status"] == "ok").all()
    proc = run_cli("sweep", out, "--status")
    assert proc.exit_code == 0 and "3/3 chunks, 5/5 cases done" in proc.stdout
    assert "vehicle.tire_rate [N/m], max_jerk [m/s^3], overshoot_percent [%]" in proc.stdout


def test_truncated_chunk_is_recomputed(copy):
    study, out, results = copy
    path = store.chunk_path(out, 1)
    path.write_bytes(path.read_bytes()[:-100])
    assert engine.status(out)["chunks_damaged"] == 1
    _rerun(study, out, results, recomputed=1)


def test_chunk_with_flipped_bytes_is_recomputed(copy):
    """Same length, one byte changed in the data (a footer check alone would not see it)."""
    study, out, results = copy
    path = store.chunk_path(out, 0)
    data = bytearray(path.read_bytes())
    data[len(data) // 3] ^= 0xFF
    path.write_bytes(bytes(data))
    with pytest.warns(UserWarning, match="damaged"):
        assert len(read_results(out)) == 3  # the verified cases only
    _rerun(study, out, results, recomputed=1)


def test_deleted_chunk_is_recomputed(copy):
    study, out, results = copy
    store.chunk_path(out, 2).unlink()
    assert "1 chunks damaged or missing" in engine.status_line(engine.status(out))
    _rerun(study, out, results, recomputed=1)


def test_stray_files_in_chunks_are_ignored(copy):
    """Copies, backups and foreign Parquet files are not results; the documented glob skips them."""
    import glob

    study, out, results = copy
    chunks = out / "chunks"
    shutil.copy(chunks / "chunk-000000.parquet", chunks / "chunk-000000 (1).parquet")
    shutil.copy(chunks / "chunk-000001.parquet", chunks / "chunk-000001.parquet.bak")
    (chunks / "notes.parquet").write_bytes(b"not parquet")
    shutil.copy(chunks / "chunk-000002.parquet", chunks / "chunk-000007.parquet")  # beyond the study
    pd.testing.assert_frame_equal(read_results(out), results)
    assert engine.status(out)["files_ignored"] == 4
    assert len(glob.glob(str(chunks / store.CHUNK_GLOB))) == 4  # only the out-of-range copy slips in
    _rerun(study, out, results, recomputed=0)


def test_deleted_manifest_is_rebuilt_from_the_verified_chunks(copy):
    study, out, results = copy
    (out / "manifest.json").unlink()
    store.chunk_path(out, 1).write_bytes(b"PAR1 half a chunk")
    with pytest.raises(sr.ConfigError, match=r"no manifest\.json"):
        engine.status(out)
    _rerun(study, out, results, recomputed=1)  # chunks 0 and 2 kept after reading them


def test_garbage_manifest_is_rebuilt_or_refused_in_one_line(copy):
    study, out, results = copy
    (out / "manifest.json").write_bytes(b"\x00\xff{garbage")
    _one_line(run_cli("sweep", out, "--status"), "manifest.json cannot be read")
    with pytest.raises(sr.ConfigError, match="cannot be read"):
        read_results(out)
    _rerun(study, out, results, recomputed=0)


def test_manifest_entry_whose_hash_mismatches_is_recomputed(copy):
    study, out, results = copy
    manifest = json.loads((out / "manifest.json").read_text())
    manifest["chunks"][1]["sha256"] = "0" * 64
    (out / "manifest.json").write_text(json.dumps(manifest))
    before = store.chunk_path(out, 1).stat().st_ino
    _rerun(study, out, results, recomputed=1)
    assert store.chunk_path(out, 1).stat().st_ino != before  # written again


def test_folder_without_manifest_holding_another_studys_chunks_is_refused(copy, tmp_path):
    _, out, _ = copy
    (out / "manifest.json").unlink()
    other = parse_study({"study": {"chunk_size": 2, "duration": "0.2 s"}, "base": {"preset": 2},
                         "vary": {"vehicle.tire_rate": {"values": ["700 lbf/in"]}}})
    with pytest.raises(sr.ConfigError, match="another study"):
        engine.run(other, out)


def test_referenced_config_is_resolved_from_the_study_file_and_its_change_refused(tmp_path):
    folder = tmp_path / "project"
    path = _study_file(folder, base='config = "car.toml"\ndamper = "soft"')
    (folder / "car.toml").write_text(CAR)
    elsewhere = tmp_path / "elsewhere"
    elsewhere.mkdir()
    proc = run_cli("sweep", path, "--out", tmp_path / "out", cwd=elsewhere)  # car.toml is not in the cwd
    assert proc.exit_code == 0, proc.stderr
    assert (read_results(tmp_path / "out")["status"] == "ok").all()
    (folder / "car.toml").write_text(CAR.replace('"100 lbf/in"', '"110 lbf/in"'))
    proc = run_cli("sweep", path, "--out", tmp_path / "out", cwd=elsewhere)
    _one_line(proc, "another study")
    assert "base.config (car.toml) changed" in proc.stderr
    assert load_study(path).digest != json.loads((tmp_path / "out" / "manifest.json").read_text())["hash"]


def test_second_sweep_is_refused_while_the_lock_is_held_and_a_dead_holders_lock_taken_over(copy):
    study, out, results = copy
    store.chunk_path(out, 0).unlink()
    holder = subprocess.Popen([sys.executable, "-c", "import time; time.sleep(60)"])
    try:
        held = {"pid": holder.pid, "host": lock.HOST, "started": "now"}
        (out / lock.LOCK).write_text(json.dumps(held))
        with pytest.raises(sr.ConfigError, match=f"in use by another sweep \\(pid {holder.pid}"):
            engine.run(study, out)
        _one_line(run_cli("sweep", _study_file(out.parent / "s"), "--out", out), "in use by another sweep")
    finally:
        holder.kill()
        holder.wait()
    _rerun(study, out, results, recomputed=1)  # the holder is gone: its lock is stale
    assert not (out / lock.LOCK).exists()


def test_overflowing_cases_fail_alone_and_the_study_and_its_resume_complete(tmp_path):
    raw = {"study": {"chunk_size": 2, "duration": "0.3 s"}, "base": {"preset": 1},
           "vary": {"vehicle.sprung_mass": {"values": ["1e308 kg", "500 kg"]},
                    "valve.natural_frequency": {"values": ["1e308 rad/s", "60 rad/s"]}},
           "metrics": {"keep": ["max_jerk"]}}
    study = parse_study(raw)
    out = tmp_path / "o"
    assert engine.run(study, out) == 2
    df = read_results(out)
    assert list(df["status"]) == ["failed", "failed", "failed", "ok"]
    assert all("overflow" in m.lower() or "out of range" in m for m in df["message"][:3])
    assert "vehicle.sprung_mass = 1e+308 kg" in df["message"][0]
    store.chunk_path(out, 0).unlink()
    assert engine.run(study, out) == 1
    pd.testing.assert_frame_equal(read_results(out), df)


# --------------------------------------------------------------------------- the CLI's options


def test_workers_below_one_and_bad_connect_timeouts_are_refused_in_one_line(tmp_path):
    path = _study_file(tmp_path)
    for option, value in [("--workers", "0"), ("--workers", "-2"), ("--connect-timeout", "0"),
                          ("--connect-timeout", "nan")]:
        _one_line(run_cli("sweep", path, "--out", tmp_path / "o", option, value), option)
    assert "x>=1" in run_cli("sweep", path, "--workers", "0").stderr
    assert not (tmp_path / "o").exists()
    with pytest.raises(sr.ParameterError, match="workers = 0"):
        parallel.Dask(workers=0)


def test_workers_on_a_finished_study_start_nothing(finished, monkeypatch, tmp_path):
    pytest.importorskip("dask.distributed")
    _, out, _ = finished
    started = []
    # a lambda, not started.append: set on the class it must bind as a method and receive self
    monkeypatch.setattr(parallel.Dask, "start", lambda self: started.append(self))  # noqa: PLW0108
    shutil.copy(out.parent / "study.toml", tmp_path / "study.toml")
    proc = run_cli("sweep", tmp_path / "study.toml", "--out", out, "--workers", "4")
    assert proc.exit_code == 0 and "nothing to run: 3/3 chunks" in proc.stdout and not started


def _closed_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


@pytest.fixture
def silent_port():
    """A local socket that accepts connections and never says a word."""
    server = socket.socket()
    server.bind(("127.0.0.1", 0))
    server.listen(8)
    yield server.getsockname()[1]
    server.close()


@pytest.mark.parametrize("address, needle", [
    ("foo://127.0.0.1:8786", "not a Dask scheduler address"),
    ("tcp://127.0.0.1:notaport", "not a Dask scheduler address"),
    ("tcp://127.0.0.1:99999", "not a Dask scheduler address"),
    ("tcp://", "not a Dask scheduler address"),
    ("closed", "refused the connection"),
    ("tcp://nonexistent.invalid:8786", "nonexistent.invalid"),
    ("silent", "did not answer within 1.5 s"),
])
def test_dask_scheduler_that_cannot_be_used_gives_one_line_in_bounded_time(address, needle, tmp_path,
                                                                          silent_port):
    pytest.importorskip("dask.distributed")
    local = {"closed": f"tcp://127.0.0.1:{_closed_port()}", "silent": f"tcp://127.0.0.1:{silent_port}"}
    address = local.get(address, address)
    path = _study_file(tmp_path)
    start = time.monotonic()
    proc = run_cli("sweep", path, "--out", tmp_path / "o", "--scheduler", address, "--connect-timeout", "1.5")
    elapsed = time.monotonic() - start
    _one_line(proc, needle)
    assert proc.stderr.startswith("SchedulerError: ")
    assert elapsed < 1.5 + 3.0
    assert not os.path.exists(tmp_path / "o" / lock.LOCK)


def test_a_running_scheduler_is_connected_to_and_gives_the_in_process_results(finished, tmp_path):
    pytest.importorskip("dask.distributed")
    from dask.distributed import LocalCluster

    study, _, results = finished
    with LocalCluster(n_workers=1, threads_per_worker=1, processes=False, dashboard_address=None) as cluster:
        executor = parallel.executor(cluster.scheduler_address, connect_timeout=5)
        try:
            assert engine.run(study, tmp_path / "o", executor) == 3
        finally:
            executor.close()
    pd.testing.assert_frame_equal(read_results(tmp_path / "o"), results)


def test_both_executors_map_each_job_to_its_position_and_dask_starts_only_for_jobs():
    pytest.importorskip("dask.distributed")
    jobs = [-3.0, 1.0, -2.0, 0.5]
    assert list(parallel.InProcess().map(abs, jobs)) == [(0, 3.0), (1, 1.0), (2, 2.0), (3, 0.5)]
    pool = parallel.Dask(workers=2)
    try:
        assert list(pool.map(abs, [])) == [] and pool.client is None
        assert sorted(pool.map(abs, jobs, retries=1)) == [(0, 3.0), (1, 1.0), (2, 2.0), (3, 0.5)]
    finally:
        pool.close()


def test_manifest_of_an_older_smoothride_is_refused_in_one_line(copy):
    study, out, _ = copy
    (out / "manifest.json").write_text(json.dumps({"hash": "ab" * 32, "n_cases": 5, "n_chunks": 3}))
    with pytest.raises(sr.ConfigError, match="another smoothride"):
        engine.run(study, out)
    _one_line(run_cli("sweep", out, "--status"), "manifest format 1")


def test_foreign_parquet_in_a_folder_without_manifest_is_refused(copy):
    study, out, results = copy
    (out / "manifest.json").unlink()
    results.to_parquet(store.chunk_path(out, 1))  # readable, but not a chunk this smoothride wrote
    with pytest.raises(sr.ConfigError, match="did not write"):
        engine.run(study, out)


def test_a_study_too_large_for_memory_is_refused_before_any_case(tmp_path):
    """Study sizes are checked before the case table or a chunk is made (issue 14, "Resources")."""
    import tomllib

    from smoothride.errors import ResourceLimitError

    text = """
[study]
name = "huge"
duration = "0.5 s"
[base]
preset = 1
[vary]
"vehicle.tire_rate" = { grid = ["1000 lbf/in", "1400 lbf/in", 100000] }
"vehicle.sprung_mass" = { grid = ["2 lbf*s^2/in", "4 lbf*s^2/in", 100000] }
[metrics]
keep = ["max_jerk"]
"""
    huge = tomllib.loads(text)
    start = time.perf_counter()
    with pytest.raises(ResourceLimitError, match=r"1e\+10 cases x 2 parameters.*coarser grid"):
        parse_study(huge)
    assert time.perf_counter() - start < 5.0  # refused from the counts, nothing allocated
    chunky = dict(huge, vary={"vehicle.tire_rate": {"values": ["1200 lbf/in"] * 3}},
                  study={"name": "chunky", "duration": "0.5 s", "chunk_size": 10**9},
                  optimize={"parameter": "valve.natural_frequency", "range": ["20 rad/s", "120 rad/s"],
                            "objective": "max_jerk", "points": 10**6})
    with pytest.raises(ResourceLimitError, match=r"lower study\.chunk_size"):
        parse_study(chunky)
    (tmp_path / "huge.toml").write_text(text)
    result = run_cli("sweep", tmp_path / "huge.toml", "--out", tmp_path / "o")
    assert result.exit_code == 2 and "ResourceLimitError" in result.stderr and not (tmp_path / "o").exists()
