"""The schema language of the TOML files (smoothride.schemas) and the JSON Schemas it ships.

The car file's and the study file's tables are pydantic models; pydantic's errors become one
ConfigError line naming table.key, the value, the unit and what is allowed; the shipped JSON Schemas
are what the models generate, and accept what the loaders accept.
"""

from __future__ import annotations

import json
import re
import tomllib
from importlib.resources import files
from pathlib import Path

import pytest
from pydantic import ValidationError

from smoothride.config import CarFile, DamperTable, VehicleTable, damper_from_table, load_config
from smoothride.errors import ConfigError
from smoothride.schemas import error_line, validate
from smoothride.schemas.files import HERE as SCHEMA_HOME
from smoothride.schemas.files import SCHEMAS, generated, main, stale
from smoothride.studies import spec
from smoothride.studies.spec import StudyFile, parse_study

README = Path(__file__).resolve().parents[1] / "README.md"
VEHICLE = {"sprung_mass": "3.0 lbf*s^2/in", "unsprung_mass": "0.3 lbf*s^2/in", "suspension_rate": "100 lbf/in",
           "tire_rate": "1200 lbf/in"}
ORIFICE = {"piston_area": "1 in^2", "orifice_area": "0.014 in^2", "viscous_coefficient": "0.1 lbf*s/in",
           "bernoulli_coefficient": "0.0001 lbf*s^2/in^2"}
STUDY = {"vary": {"vehicle.tire_rate": {"values": ["1000 lbf/in"]}}}


def _pydantic_errors(model, data) -> list[dict]:
    with pytest.raises(ValidationError) as info:
        model.model_validate(data)
    return info.value.errors(include_url=False)


# --------------------------------------------------------------------------- the translator


@pytest.mark.parametrize("model, data, where, line", [
    (VehicleTable, VEHICLE | {"tire_rate": 1200}, "vehicle",
     'vehicle.tire_rate = 1200 needs a unit, e.g. "1200 N/m"'),
    (VehicleTable, VEHICLE | {"tire_rate": "1200 m"}, "vehicle",
     "vehicle.tire_rate = '1200 m' has dimension [length], expected that of N/m"),
    (VehicleTable, VEHICLE | {"tyre_rate": "1 N/m"}, "vehicle",
     ("vehicle: unknown key 'tyre_rate'; allowed: sprung_mass, unsprung_mass, suspension_rate, tire_rate, "
      "tire_can_lift, gravity")),
    (VehicleTable, {"sprung_mass": "1 kg"}, "vehicle", "vehicle: missing unsprung_mass, suspension_rate, tire_rate"),
    (VehicleTable, VEHICLE | {"tire_can_lift": "yes"}, "vehicle",
     "vehicle.tire_can_lift = 'yes' must be true or false"),
    (DamperTable, ORIFICE | {"type": "magic"}, "dampers.soft",
     "dampers.soft.type = 'magic' must be 'orifice' or 'inertial_valve'"),
    (DamperTable, ORIFICE | {"holes": 1.5}, "dampers.soft", "dampers.soft.holes = 1.5 must be a whole number"),
    (DamperTable, ORIFICE | {"valve": {"mass": "1 g", "max_area": "1 mm^2", "max_opening": "nan mm"}},
     "dampers.soft", "dampers.soft.valve.max_opening = 'nan mm' is not finite"),
    (CarFile, {"dampers": 3}, "", "dampers = 3 must be a table: one table per damper, e.g. [dampers.soft]"),
    (CarFile, {"vehicles": {}}, "", "unknown table 'vehicles'; allowed: vehicle, dampers, damper"),
    (StudyFile, {"vary": {"vehicle.tire_rate": {"grid": ["1 N/m", "2 N/m", 1]}}}, "",
     "vary.vehicle.tire_rate.grid[2] = 1 must be >= 2"),
    (StudyFile, {"vary": {"vehicle.tire_rate": {"grid": ["1 N/m", "2 N/m"]}}}, "",
     "vary.vehicle.tire_rate.grid = ['1 N/m', '2 N/m'] has too few items: "
     "[low, high, n] for n values from low to high"),
    (StudyFile, {"input": {"type": "ramp", "heigth": "1 in"}}, "",
     "input: unknown key 'heigth'; allowed: type, height, velocity"),
    (StudyFile, {"input": {"type": "rmp"}}, "", "input.type = 'rmp' must be 'step', 'ramp', 'sine' or 'bump'"),
    (StudyFile, {"tables": {}}, "",
     "study: unknown table 'tables'; allowed: study, base, input, vary, sample, metrics, optimize"),
])
def test_error_line_names_table_key_value_unit_and_what_is_allowed(model, data, where, line):
    """Each kind of pydantic error becomes one line naming table.key, the value and what is allowed."""
    assert error_line(model, _pydantic_errors(model, data), where) == line


def test_error_line_reports_an_unknown_key_first_and_a_missing_one_last():
    """A misspelt key gives an unknown and a missing key: the unknown one explains both."""
    data = {k: v for k, v in VEHICLE.items() if k != "tire_rate"} | {"tyre_rate": "1 N/m", "gravity": "1 m"}
    errors = _pydantic_errors(VehicleTable, data)
    assert {e["type"] for e in errors} >= {"extra_forbidden", "missing"}
    assert error_line(VehicleTable, errors, "vehicle").startswith("vehicle: unknown key 'tyre_rate'")
    errors = [e for e in errors if e["type"] != "extra_forbidden"]
    assert error_line(VehicleTable, errors, "vehicle").startswith("vehicle.gravity = '1 m' has dimension")


def test_validate_raises_one_config_error_line():
    with pytest.raises(ConfigError) as info:
        validate(VehicleTable, VEHICLE | {"sprung_mass": ["3 kg"]}, "vehicle")
    assert str(info.value) == "vehicle.sprung_mass must be a quantity such as '1.0 kg', got ['3 kg']"
    assert "\n" not in str(info.value)


def test_a_table_that_is_not_a_table():
    with pytest.raises(ConfigError, match=r"^dampers\.soft = 3 must be a table$"):
        damper_from_table(3, "dampers.soft")


# --------------------------------------------------------------------------- the loaders


@pytest.mark.parametrize("table, key", [("study", "nmae"), ("metrics", "kep"), ("base", "presets"),
                                        ("optimize", "point")])
def test_study_refuses_unknown_keys_in_every_table(table, key):
    raw = STUDY | {table: {key: 1}}
    if table == "optimize":
        raw[table] |= {"parameter": "valve.mass", "range": ["1 g", "2 g"]}
    with pytest.raises(ConfigError, match=rf"^{table}: unknown key '{key}'; allowed: "):
        parse_study(raw)


def test_study_bare_numbers_follow_the_one_switch():
    """``duration = 0.5`` is 0.5 s while BARE_NUMBERS_ARE_SI (as study files have always been read)."""
    duration = json.loads(generated()["study.schema.json"])["$defs"]["StudyTable"]["properties"]["duration"]
    assert ("anyOf" in duration) == spec.BARE_NUMBERS_ARE_SI
    if spec.BARE_NUMBERS_ARE_SI:
        assert parse_study(STUDY | {"study": {"duration": 0.5}}).duration == 0.5
    else:
        with pytest.raises(ConfigError, match="needs a unit"):
            parse_study(STUDY | {"study": {"duration": 0.5}})


def test_study_values_arrive_in_si():
    study = parse_study({"study": {"duration": "1 s"},
                         "vary": {"vehicle.sprung_mass": {"grid": ["1 lbf*s^2/in", "2 lbf*s^2/in", 3]}},
                         "optimize": {"parameter": "valve.mass", "range": ["1 g", "2 oz"]}})
    assert study.values[:, 0] == pytest.approx([175.1268, 262.6902, 350.2535], rel=1e-6)
    assert (study.optimisation.low, study.optimisation.high) == pytest.approx((0.001, 0.0566990), rel=1e-6)


def test_hole_geometry_missing_a_key_is_a_config_error():
    """Was a TypeError from OrificeDamper.from_geometry."""
    with pytest.raises(ConfigError, match=r"dampers.lab: missing hole_length, viscosity, density"):
        damper_from_table({"piston_area": "1 in^2", "holes": 2, "hole_diameter": "1 mm"}, "dampers.lab")


def test_single_damper_table_is_named_as_written(tmp_path):
    path = tmp_path / "car.toml"
    path.write_text('[damper]\npiston_area = "1 in^2"\norifice_area = 3\n')
    with pytest.raises(ConfigError, match=r"car.toml: damper.orifice_area = 3 needs a unit"):
        load_config(path)


# --------------------------------------------------------------------------- the shipped JSON Schemas


def test_shipped_schemas_are_what_the_models_generate():
    """Regenerate with ``python -m smoothride.schemas`` when a model changes."""
    assert stale() == [], "run: python -m smoothride.schemas"
    for name, text in generated().items():
        assert files("smoothride.schemas").joinpath(name).read_text(encoding="utf-8") == text
    assert main(["--check"]) == 0


def test_schema_says_each_unit():
    car = json.loads(generated()["car.schema.json"])
    mass = car["$defs"]["VehicleTable"]["properties"]["sprung_mass"]
    assert mass["unit"] == "kg" and mass["type"] == "string" and mass["description"].endswith("[kg]")
    study = json.loads(generated()["study.schema.json"])
    grid = study["$defs"]["VaryTable"]["properties"]["valve.natural_frequency"]
    axis = study["$defs"][grid["$ref"].rsplit("/", 1)[1]]
    assert axis["properties"]["grid"]["prefixItems"][0]["unit"] == "rad/s"


def _schema_validator(name):
    jsonschema = pytest.importorskip("jsonschema")
    return jsonschema.Draft202012Validator(json.loads(generated()[name]))


def test_car_schema_accepts_the_readme_example_and_refuses_a_misspelt_key():
    validator = _schema_validator("car.schema.json")
    car = tomllib.loads(re.search(r"```toml\n(.*?)```", README.read_text(), re.DOTALL).group(1))
    assert list(validator.iter_errors(car)) == []
    car["dampers"]["inertial"]["valve"]["natral_frequency"] = "65 rad/s"
    assert [e.validator for e in validator.iter_errors(car)] == ["additionalProperties"]
    car["dampers"]["inertial"]["valve"].pop("natral_frequency")
    car["vehicle"]["tire_rate"] = 1200  # a bare number: the loader asks for a unit, the schema for a string
    assert [e.validator for e in validator.iter_errors(car)] == ["type"]


def test_study_schema_accepts_the_shipped_study_and_the_module_example():
    validator = _schema_validator("study.schema.json")
    shipped = tomllib.loads(files("smoothride.thesis").joinpath("thesis_design_study.toml").read_text())
    example = tomllib.loads(re.sub(r"^    ", "", spec.__doc__.split("::\n", 1)[1].split('\n``[study]', 1)[0],
                                   flags=re.MULTILINE))
    for raw in (shipped, example):
        assert list(validator.iter_errors(raw)) == []
        parse_study(raw)
    example["vary"]["valve.natural_frequency"]["values"] = ["1 rad/s"]  # two kinds at once
    assert [e.validator for e in validator.iter_errors(example)] == ["maxProperties"]


@pytest.mark.parametrize("name", sorted(SCHEMAS))
def test_schema_refuses_unknown_keys_in_every_table(name):
    """Every object of the schema is closed, as every model is."""
    schema = json.loads(generated()[name])
    objects = [schema, *schema["$defs"].values()]
    assert all(o.get("additionalProperties") is False for o in objects if "properties" in o)


def test_docs_example_names_the_shipped_schema_and_loads(tmp_path):
    """The example of docs/config-schema.md: its #:schema line finds the car schema; the file loads."""
    docs = README.parent / "docs" / "config-schema.md"
    text = re.search(r"```toml\n(.*?)```", docs.read_text(), re.DOTALL).group(1)
    directive = re.match(r"#:schema (\S+)\n", text).group(1)
    in_repo = (docs.parent / directive).resolve()
    assert in_repo == README.parent / "src" / "smoothride" / "schemas" / "car.schema.json"
    # the installed package (editable or not) ships the same file
    assert in_repo.read_text() == (Path(SCHEMA_HOME) / "car.schema.json").read_text()
    assert list(_schema_validator("car.schema.json").iter_errors(tomllib.loads(text))) == []
    (tmp_path / "car.toml").write_text(text)
    vehicle, dampers = load_config(tmp_path / "car.toml")
    assert vehicle["tire_rate"] == "1200 lbf/in" and dampers == {}
