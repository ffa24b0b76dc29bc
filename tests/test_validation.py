"""Bad input gives a clear, typed error naming the parameter: never a traceback, never a silent NaN.

Covers the parameter records (QuarterCar, OrificeDamper, Valve), the TOML configuration
(``load_config`` + ``vehicle_from_table``) and the ``smoothride simulate`` command line.
The tests from test_quantity_garbage_* on reproduce bugs a review found (pint parser errors escaping,
unchecked valve values, Hz read as rad/s, step-count overflow); they are fixed.
"""

from __future__ import annotations

import json
import math
import subprocess
import sys
import uuid
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest
from hypothesis import HealthCheck, assume, given, settings
from hypothesis import strategies as st

from smoothride.config import load_config, vehicle_from_table
from smoothride.errors import ConfigError, ParameterError, SmoothrideError
from smoothride.thesis import presets
from smoothride.units import quantity, registry

SETTINGS = settings(
    max_examples=40,
    deadline=None,
    database=None,  # write nothing into the repository
    suppress_health_check=[HealthCheck.function_scoped_fixture, HealthCheck.too_slow],
)

LBF_S2_PER_IN = 4.4482216152605 / 0.0254  # 1 lbf*s^2/in in kg (~175.1268)
LBF_PER_IN = 4.4482216152605 / 0.0254  # 1 lbf/in in N/m
IN2 = 0.0254**2  # 1 in^2 in m^2


# --------------------------------------------------------------------------------------------
# 1. Parameter records
# --------------------------------------------------------------------------------------------

#: qualified-name prefix: (valid record, its positive fields)
RECORDS = {
    "vehicle": (presets.thesis_car(1), ("sprung_mass", "unsprung_mass", "suspension_rate", "tire_rate")),
    "damper": (presets.thesis_shock(2), ("piston_area", "orifice_area")),
    "valve": (presets.thesis_shock(1).valve, ("mass", "spring_rate", "max_area", "max_opening")),
}
POSITIVE_FIELDS = [(prefix, field) for prefix, (_, fields) in RECORDS.items() for field in fields]

bad_numbers = st.one_of(
    st.sampled_from([math.nan, -math.nan, math.inf, -math.inf, 0.0, -0.0, 0]),
    st.floats(max_value=0.0),  # negative, zero, -inf, NaN
    st.integers(max_value=0),
    st.booleans(),
    st.text(max_size=10),
    st.none(),
)


@SETTINGS
@given(target=st.sampled_from(POSITIVE_FIELDS), value=bad_numbers)
def test_record_rejects_bad_positive_value(target, value):
    """One bad value in a positive field of a valid preset raises ParameterError naming the field."""
    prefix, field = target
    record, _ = RECORDS[prefix]
    with pytest.raises(ParameterError) as info:
        replace(record, **{field: value})
    assert f"{prefix}.{field}" in str(info.value)


@SETTINGS
@given(
    target=st.sampled_from(POSITIVE_FIELDS),
    value=st.floats(min_value=1e-6, max_value=1e6) | st.integers(min_value=1, max_value=10**6),
)
def test_record_accepts_positive_value(target, value):
    """Control: a finite positive number is accepted unchanged."""
    prefix, field = target
    record, _ = RECORDS[prefix]
    new = replace(record, **{field: value})
    assert getattr(new, field) == value


# --------------------------------------------------------------------------------------------
# 2. TOML configuration
# --------------------------------------------------------------------------------------------

BASE = {
    "vehicle": {
        "sprung_mass": "3.0 lbf*s^2/in",
        "unsprung_mass": "0.3 lbf*s^2/in",
        "suspension_rate": "100 lbf/in",
        "tire_rate": "1200 lbf/in",
    },
    "dampers.iv": {
        "piston_area": "1 in^2",
        "orifice_area": "0.0183 in^2",
        "viscous_coefficient": "0.1 lbf*s/in",
        "bernoulli_coefficient": "0.0001 lbf*s^2/in^2",
    },
    "dampers.iv.valve": {
        "mass": "0.000237 lbf*s^2/in",
        "spring_rate": "1 lbf/in",
        "damping": "0.0077 lbf*s/in",  # explicit, so a bad mass is not first used in a sqrt
        "max_area": "0.0458 in^2",
        "max_opening": "0.1 in",
    },
}

#: (table, field): SI unit and some units of the same dimension
FIELDS = {
    ("vehicle", "sprung_mass"): ("kg", ["kg", "g", "lbf*s^2/in", "lb"]),
    ("vehicle", "unsprung_mass"): ("kg", ["kg", "g", "lbf*s^2/in", "lb"]),
    ("vehicle", "suspension_rate"): ("N/m", ["N/m", "lbf/in", "kN/mm"]),
    ("vehicle", "tire_rate"): ("N/m", ["N/m", "lbf/in", "kN/mm"]),
    ("vehicle", "gravity"): ("m/s^2", ["m/s^2", "in/s^2", "ft/s^2"]),
    ("dampers.iv", "piston_area"): ("m^2", ["m^2", "in^2", "mm^2"]),
    ("dampers.iv", "orifice_area"): ("m^2", ["m^2", "in^2", "mm^2"]),
    ("dampers.iv.valve", "mass"): ("kg", ["kg", "g", "lbf*s^2/in"]),
    ("dampers.iv.valve", "spring_rate"): ("N/m", ["N/m", "lbf/in"]),
    ("dampers.iv.valve", "max_area"): ("m^2", ["m^2", "in^2", "mm^2"]),
    ("dampers.iv.valve", "max_opening"): ("m", ["m", "in", "mm"]),
}
OTHER_UNITS = ["kg", "lbf*s^2/in", "m", "in", "s", "N", "lbf", "N/m", "lbf/in", "m^2", "in^2", "Pa", "m/s",
               "m/s^2", "N*s/m", "J", "W", "K"]


def _same_dimension(a: str, b: str) -> bool:
    ureg = registry()
    return ureg.Quantity(1, a).dimensionality == ureg.Quantity(1, b).dimensionality


def _toml_value(value) -> str:
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, int):
        return str(value)
    if isinstance(value, float):
        if math.isnan(value):
            return "nan"
        if math.isinf(value):
            return "inf" if value > 0 else "-inf"
        return repr(value)
    if isinstance(value, str):
        return json.dumps(value)  # a valid TOML basic string for printable text
    if isinstance(value, list):
        return "[" + ", ".join(_toml_value(v) for v in value) + "]"
    if isinstance(value, dict):
        return "{" + ", ".join(f"{k} = {_toml_value(v)}" for k, v in value.items()) + "}"
    raise TypeError(value)


def _toml(tables: dict) -> str:
    parts = []
    for name, table in tables.items():
        parts.append(f"[{name}]")
        parts += [f"{key} = {_toml_value(value)}" for key, value in table.items()]
        parts.append("")
    return "\n".join(parts)


def _with(table: str, key: str, value, base: dict = BASE) -> dict:
    tables = {name: dict(t) for name, t in base.items()}
    tables[table][key] = value
    return tables


@pytest.fixture(scope="module")
def cfg_dir(tmp_path_factory) -> Path:
    return tmp_path_factory.mktemp("configs")


def _write(directory: Path, text: str) -> Path:
    path = directory / f"{uuid.uuid4().hex}.toml"
    path.write_text(text)
    return path


def _load_all(path: Path) -> None:
    """What the CLI does with a file: read it, then pair the vehicle with each damper."""
    vehicle, dampers = load_config(path)
    for damper in dampers.values():
        vehicle_from_table(vehicle, damper)


@st.composite
def wrong_dimension(draw, si_unit):
    unit = draw(st.sampled_from([u for u in OTHER_UNITS if not _same_dimension(u, si_unit)]))
    return f"{draw(st.floats(min_value=1e-3, max_value=1e6))!r} {unit}"


@st.composite
def non_positive(draw, units):
    number = draw(st.floats(max_value=0.0, allow_nan=False, allow_infinity=False) | st.integers(-10**6, 0))
    return f"{number!r} {draw(st.sampled_from(units))}"


@st.composite
def non_finite(draw, units):
    number = draw(st.sampled_from(["nan", "NaN", "inf", "-inf", "infinity", "1e400", "-1e400"]))
    return f"{number} {draw(st.sampled_from(units))}"


bare_numbers = st.integers(-(2**63), 2**63 - 1) | st.floats()  # valid TOML numbers, NaN and inf included
wrong_types = st.one_of(
    st.booleans(),
    st.lists(st.integers(0, 10), max_size=3),
    st.just(["3 kg"]),
    st.just({"value": 3, "unit": "kg"}),
)

#: unit strings that must be refused (none has the dimension of any field below)
GARBAGE = ["", "abc", "3 foo", "kg kg", "3 kg kg", "3 kg + 2 m", "3 degC", "[mass]", "3 %", "0x10 kg",
           "three kg"]


def _defined(word: str) -> bool:
    """Whether pint knows ``word`` as a unit ("nan" and "inf" make ``in`` raise: count them as known)."""
    try:
        return word in registry()
    except Exception:  # noqa: BLE001 - whatever pint raises for the word, the word is not undefined
        return True


@st.composite
def undefined_unit(draw):
    word = draw(st.from_regex(r"\A[a-z]{1,8}\Z"))
    assume(not _defined(word))
    return f"{draw(st.floats(min_value=1e-3, max_value=1e6))!r} {word}"


@st.composite
def bad_field(draw):
    """(table, field, bad TOML value) for a positive dimensional field."""
    table, field = draw(st.sampled_from(sorted(FIELDS)))
    si_unit, units = FIELDS[table, field]
    value = draw(
        st.one_of(
            wrong_dimension(si_unit),
            non_positive(units),
            non_finite(units),
            bare_numbers,
            wrong_types,
            st.sampled_from(GARBAGE),
            undefined_unit(),
        )
    )
    return table, field, value


@SETTINGS
@given(case=bad_field())
def test_config_rejects_bad_value(cfg_dir, case):
    """A bad value in any positive field of a config file raises ConfigError naming the field."""
    table, field, value = case
    path = _write(cfg_dir, _toml(_with(table, field, value)))
    with pytest.raises(ConfigError) as info:
        _load_all(path)
    assert field in str(info.value), (value, str(info.value))


@SETTINGS
@given(table=st.sampled_from(sorted(BASE)), key=st.from_regex(r"\A[a-z][a-z0-9_]{0,15}\Z"))
def test_config_rejects_unknown_key(cfg_dir, table, key):
    """An unknown key in the vehicle, damper or valve table raises ConfigError quoting the key."""
    from smoothride import config

    allowed = {
        "vehicle": config._VEHICLE,
        "dampers.iv": {**config._ORIFICE_COMMON, **config._ORIFICE_DIRECT, **config._ORIFICE_GEOMETRY},
        "dampers.iv.valve": config._VALVE,
    }[table]
    assume(key not in allowed)
    path = _write(cfg_dir, _toml(_with(table, key, "1 kg")))
    with pytest.raises(ConfigError) as info:
        _load_all(path)
    assert repr(key) in str(info.value)


@pytest.mark.parametrize(
    "tables, name",
    [
        ({"vehicles": {"sprung_mass": "1 kg"}}, "vehicles"),
        (_with("vehicle", "tire_can_lift", "yes"), "tire_can_lift"),
        (_with("dampers.iv", "type", "magic"), "type"),
        (_with("dampers.iv", "compression_factor", math.nan), "compression_factor"),
        (_with("dampers.iv", "compression_factor", "1 m"), "compression_factor"),
        (_with("dampers.iv", "holes", 1.5), "holes"),
        (_with("dampers.iv.valve", "damping_ratio", 0.3), "damping"),
        ({name: t for name, t in BASE.items() if name != "vehicle"} | {"vehicle": {"sprung_mass": "1 kg"}},
         "unsprung_mass"),
    ],
    ids=["unknown-table", "bool-field", "damper-type", "nan-factor", "dimensionless-factor", "holes",
         "damping-twice", "missing-field"],
)
def test_config_rejects_other_mistakes(cfg_dir, tables, name):
    """Unknown tables, wrong types, conflicts and missing keys raise ConfigError naming the entry."""
    path = _write(cfg_dir, _toml(tables))
    with pytest.raises(ConfigError) as info:
        _load_all(path)
    assert name in str(info.value)


def test_config_error_is_a_parameter_error():
    """ConfigError is a ParameterError (and a ValueError), so one except clause catches both."""
    assert issubclass(ConfigError, ParameterError)
    assert issubclass(ParameterError, ValueError)
    assert issubclass(ParameterError, SmoothrideError)


def test_missing_file_raises_config_error(tmp_path):
    """A file that does not exist raises ConfigError naming the path."""
    path = tmp_path / "nope.toml"
    with pytest.raises(ConfigError, match=r"nope\.toml"):
        load_config(path)


# --- known bugs: exceptions other than ParameterError escape ------------------------------------

ESCAPING_UNITS = [
    pytest.param("3 kg)", id="unbalanced-paren-TokenError"),
    pytest.param("(3 kg", id="open-paren-TokenError"),
    pytest.param("3 **", id="trailing-operator-AssertionError"),
    pytest.param(" ", id="blank-AssertionError"),
    pytest.param("1/0 kg", id="division-by-zero-ZeroDivisionError"),
    pytest.param("10**400 kg", id="huge-int-OverflowError"),
]


@pytest.mark.parametrize("text", ESCAPING_UNITS)
def test_quantity_garbage_raises_parameter_error(text):
    """Any unparsable unit string raises ParameterError naming the parameter."""
    with pytest.raises(ParameterError, match="sprung_mass"):
        quantity(text, "kg", "sprung_mass")


@pytest.mark.parametrize("text", ESCAPING_UNITS)
def test_config_garbage_unit_raises_config_error(cfg_dir, text):
    """The same strings in a config file raise ConfigError naming the field."""
    path = _write(cfg_dir, _toml(_with("vehicle", "sprung_mass", text)))
    with pytest.raises(ConfigError, match="sprung_mass"):
        _load_all(path)


@pytest.mark.parametrize("field, value", [("mass", "-0.000237 lbf*s^2/in"), ("spring_rate", "-1 lbf/in")])
def test_config_negative_valve_value_with_default_damping(cfg_dir, field, value):
    """A negative valve mass or spring rate without an explicit damping raises ConfigError."""
    tables = _with("dampers.iv.valve", field, value)
    del tables["dampers.iv.valve"]["damping"]
    path = _write(cfg_dir, _toml(tables))
    with pytest.raises(ConfigError, match=field):
        _load_all(path)


def test_config_negative_natural_frequency(cfg_dir):
    """A negative valve natural_frequency raises ConfigError naming it."""
    tables = _with("dampers.iv.valve", "natural_frequency", "-10 rad/s")
    del tables["dampers.iv.valve"]["spring_rate"]
    path = _write(cfg_dir, _toml(tables))
    with pytest.raises(ConfigError, match="natural_frequency"):
        _load_all(path)


@pytest.mark.parametrize("value", ["3", '"ab"'])
def test_config_dampers_not_a_table(cfg_dir, value):
    """``dampers = <not a table>`` raises ConfigError naming dampers."""
    path = _write(cfg_dir, f"dampers = {value}\n")
    with pytest.raises(ConfigError, match="dampers"):
        load_config(path)


def test_config_not_utf8(tmp_path):
    """A file that is not UTF-8 raises ConfigError naming the path."""
    path = tmp_path / "latin1.toml"
    path.write_bytes(b'[vehicle]\nsprung_mass = "3 kg \xb5"\n')
    with pytest.raises(ConfigError, match=r"latin1\.toml"):
        load_config(path)


@pytest.mark.parametrize("field, value", [("sprung_mass", 1e-300), ("tire_rate", 1e300)])
def test_extreme_but_positive_value_gives_typed_error(field, value):
    """A positive but absurd value fails with a SmoothrideError, not a numba or overflow error."""
    from smoothride.roads import Step
    from smoothride.simulation import simulate

    car = replace(presets.thesis_car(2), **{field: value})
    with pytest.raises(SmoothrideError):
        simulate(car, Step(0.0254), 0.05)


# --------------------------------------------------------------------------------------------
# 3. Command line
# --------------------------------------------------------------------------------------------


def _cli(tmp_path: Path, tables: dict | None, *options: str, raw: bytes | None = None):
    args = [sys.executable, "-m", "smoothride.cli", "simulate"]
    if tables is not None or raw is not None:
        path = tmp_path / "case.toml"
        if raw is not None:
            path.write_bytes(raw)
        else:
            path.write_text(_toml(tables))
        args.append(str(path))
    return subprocess.run(args + list(options), capture_output=True, text=True, cwd=tmp_path, timeout=120,
                          check=False)


def _assert_one_line_error(result, name: str) -> None:
    lines = [line for line in result.stderr.splitlines() if line.strip()]
    assert result.returncode != 0, result.stdout
    assert "Traceback" not in result.stderr, result.stderr
    assert len(lines) == 1, result.stderr
    assert name in lines[0], lines[0]


SHORT = ("--duration", "0.01 s")


@pytest.mark.parametrize(
    "tables, options, name",
    [
        (_with("vehicle", "sprung_mass", "3 m"), SHORT, "sprung_mass"),
        (_with("vehicle", "spring_mass", "3 kg"), SHORT, "spring_mass"),
        (_with("vehicle", "tire_rate", 1200), SHORT, "tire_rate"),
        (_with("vehicle", "unsprung_mass", "-1 kg"), SHORT, "unsprung_mass"),
        (_with("dampers.iv", "orifice_area", "nan in^2"), SHORT, "orifice_area"),
        (BASE, ("--height", "3 kg") + SHORT, "--height"),
        (BASE, ("--dt", "-1 s") + SHORT, "dt"),
        (BASE, ("--duration", "nan s"), "duration"),
    ],
    ids=["wrong-dimension", "unknown-key", "bare-number", "negative-mass", "nan-area", "height-kg",
         "negative-dt", "nan-duration"],
)
def test_cli_bad_input_one_line(tmp_path, tables, options, name):
    """Bad config or options: non-zero exit, one stderr line naming the parameter, no traceback."""
    _assert_one_line_error(_cli(tmp_path, tables, *options), name)


@pytest.mark.parametrize(
    "tables, options, name, raw",
    [
        (BASE, ("--height", "1 in)") + SHORT, "--height", None),
        (_with("vehicle", "sprung_mass", "1/0 kg"), SHORT, "sprung_mass", None),
        (None, ("--input", "sine", "--frequency", "abc") + SHORT, "--frequency", None),
        (None, SHORT, "dampers", b"dampers = 3\n"),
        (None, SHORT, "case.toml", b'[vehicle]\nsprung_mass = "3 kg \xb5"\n'),
    ],
    ids=["height-TokenError", "mass-ZeroDivisionError", "frequency-UndefinedUnitError",
         "dampers-TypeError", "latin1-UnicodeDecodeError"],
)
def test_cli_bad_input_one_line_regressions(tmp_path, tables, options, name, raw):
    """Known escapes: these inputs still print a traceback instead of one line."""
    _assert_one_line_error(_cli(tmp_path, tables, *options, raw=raw), name)


def test_cli_frequency_wrong_dimension(tmp_path):
    """``--frequency "3 kg"`` is refused with a message naming --frequency and its dimension."""
    result = _cli(tmp_path, None, "--input", "sine", "--frequency", "3 kg", *SHORT)
    _assert_one_line_error(result, "--frequency")
    assert "NaN" not in result.stderr


def test_cli_frequency_in_hz(tmp_path):
    """``--frequency "1 Hz"`` (the help says rad/s or Hz) gives a 1 Hz sine."""
    result = _cli(tmp_path, None, "--input", "sine", "--frequency", "1 Hz", "--json", "--shock", "2", *SHORT)
    assert result.returncode == 0, result.stderr
    assert json.loads(result.stdout)["input"]["frequency"] == pytest.approx(1.0)


# --------------------------------------------------------------------------------------------
# 4. A valid configuration converts to SI
# --------------------------------------------------------------------------------------------

VALID_IPS = {
    "vehicle": {
        "sprung_mass": "3.0 lbf*s^2/in",
        "unsprung_mass": "0.3 lbf*s^2/in",
        "suspension_rate": "100 lbf/in",
        "tire_rate": "1200 lbf/in",
        "tire_can_lift": False,
    },
    "dampers.soft": {
        "type": "orifice",
        "piston_area": "1 in^2",
        "orifice_area": "0.014 in^2",
        "viscous_coefficient": "0.1 lbf*s/in",
        "bernoulli_coefficient": "0.0001 lbf*s^2/in^2",
        "compression_factor": 0.5,
    },
}
EXPECTED_SI = {
    "sprung_mass": 3.0 * 175.1268,
    "unsprung_mass": 0.3 * 175.1268,
    "suspension_rate": 100 * LBF_PER_IN,
    "tire_rate": 1200 * LBF_PER_IN,
    "piston_area": IN2,
    "orifice_area": 0.014 * IN2,
    "viscous_coefficient": 0.1 * LBF_PER_IN,  # lbf*s/in in N*s/m
    "bernoulli_coefficient": 1e-4 * 4.4482216152605 / IN2,
    "compression_factor": 0.5,
}
VALID_SI = {
    "vehicle": {"sprung_mass": f"{EXPECTED_SI['sprung_mass']} kg", "unsprung_mass": "52.53804 kg",
                "suspension_rate": f"{EXPECTED_SI['suspension_rate'] / 1000} kN/m",
                "tire_rate": f"{EXPECTED_SI['tire_rate']} N/m"},
    "dampers.soft": {"piston_area": "645.16 mm^2", "orifice_area": f"{0.014 * IN2} m^2",
                     "viscous_coefficient": f"{0.1 * LBF_PER_IN} N*s/m",
                     "bernoulli_coefficient": f"{1e-4 * 4.4482216152605 / IN2} N*s^2/m^2",
                     "compression_factor": 0.5},
}


@pytest.mark.parametrize("tables", [VALID_IPS, VALID_SI], ids=["inch-pound-second", "si"])
def test_valid_config_converts_to_si(cfg_dir, tables):
    """A minimal valid file loads, and every value arrives in SI (3.0 lbf*s^2/in = 525.38 kg)."""
    vehicle_table, dampers = load_config(_write(cfg_dir, _toml(tables)))
    assert list(dampers) == ["soft"]
    car = vehicle_from_table(vehicle_table, dampers["soft"])
    for name, expected in EXPECTED_SI.items():
        record = car if hasattr(car, name) else car.damper
        assert getattr(record, name) == pytest.approx(expected, rel=1e-4), name
    assert car.tire_can_lift is False
    assert car.damper.rebound_factor == 1.0


def test_valid_config_matches_thesis_preset(cfg_dir):
    """The config-file example of the docs is the thesis's car with shock #3."""
    vehicle_table, dampers = load_config(_write(cfg_dir, _toml(VALID_IPS)))
    car = vehicle_from_table(vehicle_table, dampers["soft"])
    preset = presets.thesis_car(3)
    for name in ("sprung_mass", "unsprung_mass", "suspension_rate", "tire_rate"):
        assert getattr(car, name) == pytest.approx(getattr(preset, name), rel=1e-12)
    for name in ("piston_area", "orifice_area", "viscous_coefficient", "bernoulli_coefficient",
                 "compression_factor"):
        assert getattr(car.damper, name) == pytest.approx(getattr(preset.damper, name), rel=1e-12)


def test_cli_valid_config_runs(tmp_path):
    """Control: the valid file simulates with exit status 0 and nothing on stderr."""
    result = _cli(tmp_path, VALID_IPS, *SHORT)
    assert result.returncode == 0, result.stderr
    assert result.stderr.strip() == ""
    assert "soft" in result.stdout


@pytest.mark.parametrize("value", [1.5, 0.0, -0.0, -2.0, 1e308, 5e-324, math.inf, -math.inf, math.nan, True, 3, 0,
                                   np.float64(2.0), np.float64(math.inf), "1.0", None])
def test_the_checks_accept_exactly_the_finite_numbers_of_their_range(value):
    """finite, positive and non_negative (with their fast path for plain floats) against the rule."""
    from smoothride.validation import finite, non_negative, positive

    number = not isinstance(value, bool) and isinstance(value, (int, float))
    for check, allowed in ((finite, lambda v: True), (positive, lambda v: v > 0.0), (non_negative, lambda v: v >= 0.0)):
        if number and math.isfinite(value) and allowed(float(value)):
            result = check("p", value, "m")
            assert type(result) in (float, np.float64) and result == value
        else:
            with pytest.raises(ParameterError, match="p"):
                check("p", value, "m")


def test_adaptive_solver_stops_at_its_budget_with_a_clear_error():
    """Issue 14: the adaptive solver has a step and time budget and says so instead of running on."""
    import smoothride as sr
    from smoothride.errors import SolverError
    from smoothride.thesis.presets import thesis_car

    car = thesis_car(1)
    with pytest.raises(SolverError, match=r"budget of 500 right-hand-side evaluations at t = .* of 1\.3 s"):
        sr.simulate(car, sr.Step(0.0254), 1.3, sr.Adaptive(max_evaluations=500))
    with pytest.raises(sr.ParameterError, match="max_evaluations"):
        sr.Adaptive(max_evaluations=0)
    with pytest.raises(sr.ParameterError, match="max_seconds"):
        sr.Adaptive(max_seconds=-1.0)
    full = sr.simulate(car, sr.Step(0.0254), 0.05, sr.Adaptive(max_evaluations=200_000))  # ample: it runs
    assert full.time[-1] > 0.05 - (full.time[1] - full.time[0])  # to the last output sample
