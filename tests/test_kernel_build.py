"""How the kernels are compiled: the vector-width choice changes speed, never a result."""

from __future__ import annotations

import json
import os
import subprocess
import sys

import llvmlite.binding as llvm
import numpy as np
import pytest

import smoothride.kernel as kernel

_BATCH = """
import json, sys
import smoothride as sr
from smoothride.presets import thesis_car
from dataclasses import replace
cars = [replace(thesis_car(1), sprung_mass=thesis_car(1).sprung_mass * f) for f in (0.9, 1.0, 1.1)] + [thesis_car(3)]
out = [s.as_dict() for s in sr.simulate_batch(cars, sr.Step(0.0254), 0.3)]
json.dump({"features": __import__("os").environ.get("NUMBA_CPU_FEATURES", ""), "out": out}, sys.stdout)
"""


def _run(env_extra: dict[str, str]) -> dict:
    env = {k: v for k, v in os.environ.items() if k not in ("NUMBA_CPU_FEATURES", "NUMBA_CPU_NAME")}
    env.update(env_extra)
    proc = subprocess.run([sys.executable, "-c", _BATCH], capture_output=True, text=True, env=env, timeout=600,
                          check=True)
    return json.loads(proc.stdout)


def test_512_bit_vectors_change_no_result():
    wide = _run({})
    narrow = _run({"SMOOTHRIDE_PREFER_512_BIT": "0"})
    assert "prefer-256-bit" not in narrow["features"]
    if llvm.get_host_cpu_features().get("avx512f", False):
        assert wide["features"].endswith(",-prefer-256-bit")
    assert wide["out"] == narrow["out"]  # every metric of every case, to the last bit


@pytest.mark.parametrize(
    ("env", "expect_set"),
    [({}, None), ({"SMOOTHRIDE_PREFER_512_BIT": "0"}, False), ({"NUMBA_CPU_FEATURES": "+sse2"}, False),
     ({"NUMBA_CPU_NAME": "generic"}, False)],
)
def test_vector_width_respects_the_user(monkeypatch, env, expect_set):
    for name in ("NUMBA_CPU_FEATURES", "NUMBA_CPU_NAME", "SMOOTHRIDE_PREFER_512_BIT"):
        monkeypatch.delenv(name, raising=False)
    for name, value in env.items():
        monkeypatch.setenv(name, value)
    kernel._prefer_512_bit_vectors()
    features = os.environ.get("NUMBA_CPU_FEATURES")
    if expect_set is None:  # the default: set exactly when the CPU has AVX-512
        expect_set = bool(llvm.get_host_cpu_features().get("avx512f", False))
    if expect_set:
        assert features is not None and features.endswith(",-prefer-256-bit")
    else:
        assert features == env.get("NUMBA_CPU_FEATURES")


def test_packed_rows_equal_single_packing():
    import smoothride as sr
    from smoothride.presets import thesis_car
    from smoothride.solvers.packing import pack, pack_many

    cars = [thesis_car(i) for i in (1, 2, 3)]
    road = sr.Ramp(0.0254, 0.39)
    rows, rt, rz = pack_many(cars, road)
    for row, car in zip(rows, cars, strict=True):
        p, rt1, rz1 = pack(car, road)
        assert np.array_equal(row, p) and np.array_equal(rt, rt1) and np.array_equal(rz, rz1)


def test_cached_kernels_of_other_sources_are_dropped(tmp_path, monkeypatch):
    """A cache compiled from other kernel sources (here: another layout.py) is deleted; one
    compiled from these stays."""
    package = tmp_path / "kernel"
    (package / "__pycache__").mkdir(parents=True)
    (package / "layout.py").write_text("P_M1 = 0\n")
    stale = package / "__pycache__" / "quarter_car.evaluate-1.py311.nbi"
    stale.write_text("old")
    monkeypatch.setattr(kernel, "__file__", str(package / "__init__.py"))
    kernel._drop_caches_of_other_sources()
    assert not stale.exists() and (package / "__pycache__" / "sources.sha256").exists()
    fresh = package / "__pycache__" / "quarter_car.evaluate-1.py311.nbc"
    fresh.write_text("new")
    kernel._drop_caches_of_other_sources()
    assert fresh.exists()
    (package / "layout.py").write_text("P_M1 = 1\n")
    kernel._drop_caches_of_other_sources()
    assert not fresh.exists()
