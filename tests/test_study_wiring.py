"""The thesis study's products used elsewhere: `design --law fitted` and the reproduce link."""

from __future__ import annotations

import json

import pytest

from smoothride.design import laws
from smoothride.design.procedure import design_valve
from smoothride.thesis.presets import thesis_car, thesis_shock
from tests.conftest import run_cli


def _cli(*args, cwd=None):
    proc = run_cli(*args, cwd=cwd)
    assert proc.exit_code == 0, proc.stderr
    return proc.stdout


def test_design_with_the_fitted_law():
    law = laws.fitted_law(laws.thesis_study_coefficients())
    d = design_valve(thesis_car(1), thesis_shock(3), frequency_law=law, law_name="refit")
    expected = float(law(thesis_shock(3).piston_area / d.orifice_area, thesis_car(1).wheel_frequency))
    assert d.natural_frequency == pytest.approx(expected) and d.sources["natural_frequency"] == "refit"
    doc = json.loads(_cli("design", "--law", "fitted", "--json"))
    assert doc["design"]["valve natural frequency omega_n"]["value"] == pytest.approx(expected, rel=1e-9)


def test_design_with_a_law_file_equal_to_eq_2_14(tmp_path):
    path = laws.save_coefficients(laws.eq_2_14_coefficients(), tmp_path / "law.json")
    doc = json.loads(_cli("design", "--law", "fitted", "--law-file", str(path), "--json"))
    plain = json.loads(_cli("design", "--json"))
    key = "valve natural frequency omega_n"
    assert doc["design"][key]["value"] == pytest.approx(plain["design"][key]["value"], rel=1e-9)


def test_reproduce_links_the_study_when_its_results_exist(tmp_path):
    """``smoothride thesis-study`` writes the study's files and a short summary; reproduce links them."""
    out = _cli("thesis-study", "--n", "16", "--out", str(tmp_path / "thesis_study"))
    assert "16 combinations" in out and "recommended law:" in out and "penalty of eq. 2.14 as printed" in out
    assert {p.name for p in (tmp_path / "thesis_study").iterdir()} == {"results.parquet", "report.json",
                                                                      "fitted_law.json"}
    _cli("reproduce", "--only", "fig5_6", "--out", str(tmp_path / "r"), cwd=tmp_path)
    summary = json.loads((tmp_path / "r" / "summary.json").read_text())
    assert "design_study" in summary["sections"]
    assert summary["sections"]["design_study"]["numbers"]["combinations"] == 16
