"""`smoothride reproduce` on a reduced setting: files, JSON fields and a few numbers."""

from __future__ import annotations

import csv
import json

import pytest

from smoothride.reproduce.chapter2 import retuned_valve_car
from smoothride.reproduce.report import SECTIONS, select
from smoothride.thesis.presets import thesis_car
from tests.conftest import run_cli

_QUICK_REPORT: dict = {}


def quick_report(tmp_path_factory):
    """The one quick report this file and tests/test_claims.py read (run once per session)."""
    if "out" not in _QUICK_REPORT:
        out = tmp_path_factory.mktemp("repro")
        proc = run_cli("reproduce", "--quick", "--out", out, "--only", "fig5_6,fig10,table1_2,table4,fig30_31")
        assert proc.exit_code == 0, proc.stderr
        _QUICK_REPORT["out"] = out
    return _QUICK_REPORT["out"]


@pytest.fixture(scope="module")
def report(tmp_path_factory):
    return quick_report(tmp_path_factory)


def test_report_files_and_summary_fields(report):
    summary = json.loads((report / "summary.json").read_text())
    assert list(summary["sections"]) == ["fig5_6", "fig10", "table1_2", "table4", "fig30_31"]
    for entry in summary["sections"].values():
        assert {"title", "claim", "verdict", "claims", "convention", "findings", "numbers", "figures",
                "tables"} <= set(entry)
        for name in entry["figures"] + entry["tables"]:
            assert (report / name).stat().st_size > 0
    page = (report / "index.html").read_text()
    assert page.count("data:image/png;base64,") == sum(len(e["figures"]) for e in summary["sections"].values())
    assert 'src="http' not in page  # self-contained
    assert summary["sections"]["fig30_31"]["numbers"]["heave_jerk_reduction"]["ours"] > 0


def test_report_numbers(report):
    s = json.loads((report / "summary.json").read_text())["sections"]
    for n in (1, 2, 3):
        assert abs(s["fig5_6"]["numbers"][f"overshoot_shock{n}"]["ours"] - 50.0) <= 1.5
    assert s["fig5_6"]["numbers"]["jerk_ratio_2_over_1"]["ours"] == pytest.approx(3.32, abs=0.02)
    fig10 = s["fig10"]["numbers"]
    assert fig10["max_jerk_60"]["ours"] < fig10["max_jerk_20"]["ours"] < fig10["max_jerk_120"]["ours"]
    fixed_mass = fig10["fixed_mass"]
    assert fixed_mass["max_jerk_60"]["ours"] < fixed_mass["max_jerk_20"]["ours"] < fixed_mass["max_jerk_120"]["ours"]
    with (report / "table1_2.csv").open() as fh:
        assert len(list(csv.reader(fh))) == 21  # header and every row of Tables 1 and 2


def test_only_rejects_unknown_sections():
    assert select(None) == list(SECTIONS)
    with pytest.raises(ValueError, match="fig99"):
        select("fig5_6,fig99")


def test_retuned_valve_at_the_thesis_frequency_is_shock_1():
    """The Figure 9/10 valve family contains the preset: same omega_n gives the same valve."""
    preset = thesis_car(1)
    again = retuned_valve_car(preset.damper.valve.natural_frequency)
    for field in ("spring_rate", "damping", "max_area", "max_opening", "mass"):
        assert getattr(again.damper.valve, field) == pytest.approx(getattr(preset.damper.valve, field), rel=1e-12)


def test_table4_rows_are_all_simulated(report):
    with (report / "table4.csv").open() as fh:
        rows = list(csv.reader(fh))[1:]
    assert len(rows) == 11
    assert all(0.0 <= float(r[4]) < 100.0 for r in rows)


def test_packaged_table5_equals_the_transcription_in_tests_data():
    from pathlib import Path

    from smoothride.thesis.data import COMFORT_SURVEY

    path = Path(__file__).parent / "data" / "table5.csv"
    rows = [r for r in csv.reader(path.open()) if r and not r[0].startswith("#")]
    assert [[float(x) for x in row] for row in rows[1:]] == [[float(x) for x in row] for row in COMFORT_SURVEY]


def test_appendix_sections():
    from smoothride.reproduce import appendices

    b = appendices.comfort_cams()
    assert b.numbers["rows_within_5_percent"]["ours"] == 12
    assert b.numbers["chose_smoother_at_750"]["ours"] == pytest.approx(92, abs=1)
    assert [c.holds for c in b.claims] == [False, True, True, True]  # Table 5's two misprinted rows
    a = appendices.jerk_meter_section()
    assert a.numbers["jerk_at_34_rpm"]["ours"] == pytest.approx(119, rel=0.01)
    assert a.numbers["jerk_at_213_rpm"]["ours"] == pytest.approx(29300, rel=0.01)
    assert [c.holds for c in a.claims] == [False, False, True]  # 119.8 and 29,455 against 119 and 29,300
    indices = appendices.comfort_indices()
    assert not indices.numbers["rankings_agree"] and indices.verdict == "reproduced"


def test_a_second_run_into_the_same_folder_keeps_every_section_and_removes_only_its_own_stale_files(tmp_path):
    """``--only`` into a folder with an earlier report: the index lists every section present; a rerun
    section's earlier files that no longer belong are removed, and nothing else is (issue 14)."""
    out = tmp_path / "r"
    assert run_cli("reproduce", "--quick", "--out", out, "--only", "chapter1").exit_code == 0
    first = json.loads((out / "summary.json").read_text())["sections"]["chapter1"]
    (out / "my_notes.txt").write_text("mine")
    stale = "chapter1_from_an_older_version.png"
    (out / stale).write_bytes(b"\x89PNG old")
    summary = json.loads((out / "summary.json").read_text())
    summary["sections"]["chapter1"]["figures"].append(stale)  # as an older run would have listed it
    (out / "summary.json").write_text(json.dumps(summary))
    assert run_cli("reproduce", "--quick", "--out", out, "--only", "appendixA").exit_code == 0
    assert run_cli("reproduce", "--quick", "--out", out, "--only", "chapter1").exit_code == 0
    again = json.loads((out / "summary.json").read_text())
    assert set(again["sections"]) == {"chapter1", "appendixA"}
    assert not (out / stale).exists() and (out / "my_notes.txt").read_text() == "mine"
    page = (out / "index.html").read_text()
    assert first["title"] in page and again["sections"]["appendixA"]["title"] in page
    assert page.count("data:image/png;base64,") == sum(len(e["figures"]) for e in again["sections"].values())
    assert sum(again["verdicts"].values()) == 2


def test_figure_10_is_in_the_thesis_program_s_convention_with_the_fixed_mass_variant_beside_it(report):
    """Issue 15 s.2: the valve's spring held (K = 1.0 lb/in, M = K/omega_n^2, the text's f_v): at 120
    rad/s the two conventions' peak jerks are about 9 % apart, and the difference is f_v/M alone."""
    entry = json.loads((report / "summary.json").read_text())["sections"]["fig10"]
    assert "K = 1.0 lb/in held" in entry["convention"] and "M = K/omega_n^2" in entry["convention"]
    n = entry["numbers"]
    assert n["max_jerk_120_fixed_mass_over_fixed_spring"]["ours"] == pytest.approx(9.7, abs=1.0)
    assert n["max_jerk_120_fixed_mass_flow_scaled"]["ours"] == pytest.approx(n["max_jerk_120"]["ours"], rel=1e-3)
    for name in ("fig10_jerk.png", "fig10_sweep.png"):
        assert "K = 1.0 lb/in held" in entry["captions"][name] and "fixed mass" in entry["captions"][name]
    page = (report / "index.html").read_text()
    assert "K = 1.0 lb/in held" in page


def test_the_fixed_spring_valve_keeps_k_and_scales_m():
    from smoothride.design.procedure import retune_valve
    from smoothride.errors import ParameterError

    car = thesis_car(1)
    k = car.damper.valve.spring_rate
    for wn in (20.0, 120.0):
        spring = retune_valve(car, wn, keep="spring").damper.valve
        mass = retune_valve(car, wn).damper.valve
        assert spring.spring_rate == pytest.approx(k, rel=1e-12) and spring.mass == pytest.approx(k / wn**2)
        assert mass.mass == car.damper.valve.mass
        for v in (spring, mass):
            assert v.natural_frequency == pytest.approx(wn) and v.damping_ratio == pytest.approx(0.25)
        assert spring.max_opening == mass.max_opening and spring.flow_coefficient == mass.flow_coefficient
    with pytest.raises(ParameterError, match="keep"):
        retune_valve(car, 60.0, keep="damping")  # type: ignore[arg-type]
