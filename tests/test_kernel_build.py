"""How the kernels are compiled: the vector width changes speed, never a result; the cache
never serves a kernel compiled from other kernel sources."""

from __future__ import annotations

import json
import os
import subprocess
import sys

import llvmlite.binding as llvm
import numpy as np
import pytest
from numba.core import caching, config

from smoothride.kernel import compiler

_HAS_AVX512 = bool(llvm.get_host_cpu_features().get("avx512f", False))

_BATCH = """
import json, math, sys
import smoothride as sr
from numba.core.registry import cpu_target
from smoothride.thesis.presets import thesis_car
from dataclasses import replace
cars = [replace(thesis_car(1), sprung_mass=thesis_car(1).sprung_mass * f) for f in (0.9, 1.0, 1.1)] + [thesis_car(3)]
out = [{k: (None if isinstance(v, float) and math.isnan(v) else v) for k, v in s.as_dict().items()}
       for s in sr.simulate_batch(cars, sr.Step(0.0254), 0.3)]
features = cpu_target.target_context.codegen().magic_tuple()[2]  # what the kernels were compiled for
json.dump({"features": features, "out": out}, sys.stdout)
"""

_USER_CHOICES = ("NUMBA_CPU_FEATURES", "NUMBA_CPU_NAME", "NUMBA_ENABLE_AVX", "SMOOTHRIDE_PREFER_512_BIT")


def _run(env_extra: dict[str, str]) -> dict:
    env = {k: v for k, v in os.environ.items() if k not in _USER_CHOICES}
    env.update(env_extra)
    proc = subprocess.run([sys.executable, "-c", _BATCH], capture_output=True, text=True, env=env, timeout=600,
                          check=True)
    return json.loads(proc.stdout)


def test_512_bit_vectors_change_no_result():
    wide = _run({})
    narrow = _run({"SMOOTHRIDE_PREFER_512_BIT": "0"})
    assert "prefer-256-bit" not in narrow["features"]
    assert wide["features"].endswith(",-prefer-256-bit") == _HAS_AVX512
    assert wide["out"] == narrow["out"]  # every metric of every case, to the last bit


@pytest.mark.parametrize(
    "env",
    [{}, {"SMOOTHRIDE_PREFER_512_BIT": "0"}, {"SMOOTHRIDE_PREFER_512_BIT": "off"}, {"NUMBA_CPU_FEATURES": "+sse2"},
     {"NUMBA_CPU_NAME": "generic"}, {"NUMBA_ENABLE_AVX": "0"}],
    ids=["default", "opt-out", "opt-out-off", "user-features", "user-cpu", "user-avx"],
)
def test_vector_width_respects_the_user(monkeypatch, env):
    for name in _USER_CHOICES:
        monkeypatch.delenv(name, raising=False)
    for name, value in env.items():
        monkeypatch.setenv(name, value)
    monkeypatch.setattr(config, "CPU_FEATURES", None)
    compiler.prefer_512_bit_vectors()
    if not env and _HAS_AVX512:
        assert config.CPU_FEATURES.endswith(",-prefer-256-bit")
    else:
        assert config.CPU_FEATURES is None
    assert "NUMBA_CPU_FEATURES" not in os.environ or env.get("NUMBA_CPU_FEATURES")  # nothing leaks to children


def test_features_set_in_code_are_kept(monkeypatch):
    for name in _USER_CHOICES:
        monkeypatch.delenv(name, raising=False)
    monkeypatch.setattr(config, "CPU_FEATURES", "+avx2")
    compiler.prefer_512_bit_vectors()
    assert config.CPU_FEATURES == "+avx2"


def test_kernel_caches_are_stamped_with_every_kernel_source(tmp_path):
    """numba checks a cache entry's stamp against its locator's: the kernels' locator is ours,
    it stamps with the hash of all kernel sources, and it leaves other modules alone."""
    from smoothride.kernel import batch, events, metrics, model, rk4, vehicle

    for dispatcher in (model.evaluate, events.initial_modes, rk4.integrate, metrics.metrics_of, batch._plain_batch,
                       vehicle.integrate):
        locator = dispatcher._cache._impl.locator
        assert isinstance(locator, compiler.KernelSourcesLocator)
        assert locator.get_source_stamp() == compiler.kernel_sources_hash()
        numba_own = next(loc for cls in compiler._LOCATORS._locator_classes[1:]
                         if (loc := cls.from_function(dispatcher.py_func, dispatcher.py_func.__code__.co_filename)))
        assert locator.get_cache_path() == numba_own.get_cache_path()  # the same directory numba would use
    outside = tmp_path / "elsewhere.py"
    outside.write_text("def f():\n    return 1\n")
    assert compiler.KernelSourcesLocator.from_function(lambda: 1, str(outside)) is None


def test_a_stale_entry_is_obsolete_to_numba(tmp_path):
    """An index written under another stamp is not loaded: numba's IndexDataCacheFile compares
    the stamp it finds with its locator's, as for an edited source file."""
    from smoothride.kernel import model

    old = caching.IndexDataCacheFile(str(tmp_path), "evaluate", "hash of other kernel sources")
    old.save("key", "compiled from other kernel sources")
    assert old.load("key") == "compiled from other kernel sources"
    stamp = model.evaluate._cache._impl.locator.get_source_stamp()
    fresh = caching.IndexDataCacheFile(str(tmp_path), "evaluate", stamp)
    assert fresh.load("key") is None


def test_packed_rows_equal_single_packing():
    import smoothride as sr
    from smoothride.solvers.packing import pack, pack_many
    from smoothride.thesis.presets import thesis_car

    cars = [thesis_car(i) for i in (1, 2, 3)]
    road = sr.Ramp(0.0254, 0.39)
    rows, rt, rz = pack_many(cars, road)
    for row, car in zip(rows, cars, strict=True):
        p, rt1, rz1 = pack(car, road)
        assert np.array_equal(row, p) and np.array_equal(rt, rt1) and np.array_equal(rz, rz1)


def test_packing_cars_made_on_the_fly_keeps_each_its_own_orifice():
    """Rows are memoised by orifice identity within one packing; cars from a generator are
    freed as they go, and a new orifice may take a freed one's address."""
    from dataclasses import replace

    from smoothride.solvers.packing import car_params, cars_params
    from smoothride.thesis.presets import thesis_car

    base = thesis_car(1)

    def car(i):
        orifice = replace(base.damper.orifice, orifice_area=1e-6 * (i + 1))
        return replace(base, damper=replace(base.damper, orifice=orifice))

    rows = cars_params(car(i) for i in range(200))
    assert np.array_equal(rows, np.array([car_params(car(i)) for i in range(200)]))


def test_numba_is_configured_once():
    """Every compiled function is made by compiler.njit, which configures numba on its first
    call only: the kernels' cache locator is ahead of numba's own, once."""
    import smoothride.kernel.batch  # noqa: F401  (makes compiled functions)

    compiler.configure()
    assert compiler._LOCATORS._locator_classes.count(compiler.KernelSourcesLocator) == 1
    assert compiler._LOCATORS._locator_classes[0] is compiler.KernelSourcesLocator


def test_equation_map_names_functions_that_exist():
    import importlib
    import re

    import smoothride.kernel

    refs = re.findall(r":(func|mod):`~?(?:smoothride\.kernel\.)?([\w.]+)`", smoothride.kernel.__doc__)
    assert len(refs) > 10
    for role, name in refs:
        module, _, attr = name.partition(".") if role == "func" else (name, "", "")
        target = importlib.import_module(f"smoothride.kernel.{module}")
        assert not attr or callable(getattr(target, attr)), name


_PRUNED = """
import json, sys
import numpy as np
from numba.core import event
from smoothride.thesis.presets import thesis_car
from smoothride.solvers.packing import pack
import smoothride as sr

compiled = []
class _Seen(event.Listener):
    def on_start(self, ev):
        f = getattr(ev.data.get("dispatcher"), "py_func", None)
        if f is not None:
            compiled.append(f.__module__)
    def on_end(self, ev):
        pass
event.register("numba:compile", _Seen())
from smoothride.kernel.layout import N_OUTPUTS, N_STATES, N_VALVES
from smoothride.kernel.model import concepts_of, evaluate
p, rt, rz = pack(thesis_car(1), sr.Step(0.0254))
s, ds, o = np.zeros(N_STATES), np.empty(N_STATES), np.empty(N_OUTPUTS)
mode = np.zeros(N_VALVES, dtype=np.int64)
evaluate(0.0, s, mode, p, rt, rz, ds, o, concepts_of(p))
valves_only = list(compiled)
evaluate(0.0, s, mode, p, rt, rz, ds, o, True)
json.dump({"concepts": concepts_of(p), "valves_only": valves_only, "all": compiled}, sys.stdout)
"""


def test_a_valve_run_compiles_none_of_the_concepts_code(tmp_path):
    """The kernels' ``concepts=None`` (what the solvers pass for an orifice or valve damper) makes numba
    prune the concepts' branches before typing: evaluating a valve damper compiles no function of
    kernel/concepts.py, while ``concepts=True`` compiles them (fresh cache, so both compile)."""
    env = {**os.environ, "NUMBA_CACHE_DIR": str(tmp_path), "SMOOTHRIDE_QUIET": "1"}
    proc = subprocess.run([sys.executable, "-c", _PRUNED], capture_output=True, text=True, env=env, timeout=600,
                          check=True)
    seen = json.loads(proc.stdout)
    assert seen["concepts"] is None
    assert "smoothride.kernel.model" in seen["valves_only"]
    assert "smoothride.kernel.concepts" not in seen["valves_only"]
    assert "smoothride.kernel.concepts" in seen["all"]
