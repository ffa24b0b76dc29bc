"""The HTML reports: every user string escaped, nothing loaded from outside, templates shipped."""

from __future__ import annotations

import re
import tomllib
from dataclasses import replace
from importlib.resources import files
from pathlib import Path

import jinja2
import numpy as np
import pytest

from smoothride.comfort.measured import analyze
from smoothride.comfort.ride import RideMetrics
from smoothride.report.analysis import write_analysis
from smoothride.report.compare import write_compare
from smoothride.report.design import write_report
from smoothride.report.html import environment
from smoothride.report.reproduce import write_index
from smoothride.reproduce.base import Claim, Section, exactly

HOSTILE = "<script>alert(1)</script>&\"'"
ESCAPED = "&lt;script&gt;alert(1)&lt;/script&gt;&amp;&#34;&#39;"
PAGES = ("design.html.j2", "reproduce.html.j2", "compare.html.j2", "analysis.html.j2")


class FakeResponse:
    """What write_compare reads of a response: ``.time``, ``.signals`` and ``[name]``."""

    def __init__(self, time, jerk):
        self.time, self.signals = time, {"body_jerk": jerk}

    def __getitem__(self, name):
        return self.signals[name]


@pytest.fixture(scope="module")
def pages(tmp_path_factory) -> dict[str, str]:
    """The four pages, written with the hostile string wherever a user can put a string."""
    from smoothride.cars import design_inputs
    from smoothride.design.procedure import design_valve
    from smoothride.designer.comparison import check_valve, compare
    from smoothride.designer.job import DesignStudy
    from smoothride.designer.optimize import OptimizedDesign

    out = tmp_path_factory.mktemp("report")
    car, reference, others = design_inputs(None, None)  # the thesis's car against shock #3, as `smoothride design`
    design = replace(design_valve(car, reference), warnings=(HOSTILE,))
    cars = {HOSTILE: design.designed_car, "shock #3": others["shock #3"]}
    optimized = OptimizedDesign(design, 300.0, 341.3, 48.0, 49.8, 1.02, 120, 3.5)  # not run: its page text only
    study = DesignStudy(design, optimized, cars, compare(cars, design.design_step, design.amplitude),
                        check_valve(design.designed_car, design.design_step))
    design_page = write_report(out / "design", study, "si")

    section = Section(key="fig<1>", title=HOSTILE, claim=HOSTILE, findings=[HOSTILE],
                      claims=[Claim(HOSTILE, 1.0, HOSTILE, exactly(2.0, HOSTILE))], convention=HOSTILE,
                      captions={"fig.png": HOSTILE},
                      figures={"fig.png": b"\x89PNG\r\n\x1a\n"},
                      tables={"t.csv": ([HOSTILE, "value"], [[HOSTILE, 1.0]])})
    write_index(out / "index.html", [section])

    t = np.linspace(0.0, 2.0, 201)
    metrics = {"weighted_rms": 0.5, "vibration_dose_value": 1.0, "rms_jerk": 3.0, "rms_dynamic_tire_load": 200.0,
               "comfort": ["a little uncomfortable"]}
    doc = {"road": HOSTILE, "model": "quarter", "speed_m_s": 22.2, "duration_s": 2.0, "seed": 7,
           "units": {f: RideMetrics.UNITS[f] for f in metrics},
           "dampers": {HOSTILE: metrics, "shock #3": {**metrics, "rms_jerk": 4.0}}}
    responses = {HOSTILE: FakeResponse(t, np.sin(t)), "shock #3": FakeResponse(t, np.cos(t))}
    write_compare(out / "compare", doc, responses)

    t = np.arange(0.0, 4.0, 0.002)
    result, jerk = analyze(t, 0.8 * np.sin(2 * np.pi * 2.0 * t), notes=[HOSTILE])
    a = 0.8 * np.sin(2 * np.pi * 2.0 * t)
    write_analysis(out / "analysis", t, a, jerk, {"file": HOSTILE, "units": result.UNITS, "metrics": result.as_dict()})

    return {"design": design_page.read_text(), "reproduce": (out / "index.html").read_text(),
            "compare": (out / "compare" / "report.html").read_text(),
            "analysis": (out / "analysis" / "report.html").read_text()}


@pytest.mark.parametrize("name", ["design", "reproduce", "compare", "analysis"])
def test_user_strings_are_escaped_in_every_page(pages, name):
    page = pages[name]
    assert "<script" not in page and "alert(1)</script>" not in page
    assert ESCAPED in page


@pytest.mark.parametrize("name", ["design", "reproduce", "compare", "analysis"])
def test_page_loads_no_external_resource(pages, name):
    page = pages[name]
    assert not re.search(r"""(?:src|href)\s*=\s*["']?\s*(?:https?:)?//""", page)
    assert all(uri.startswith("data:image/png;base64,") for uri in re.findall(r'src="([^"]*)"', page))
    assert all(ref.startswith("#") for ref in re.findall(r'href="([^"]*)"', page))
    assert "@import" not in page and "url(" not in page


@pytest.mark.parametrize("name, n", [("design", 3), ("reproduce", 1), ("compare", 2), ("analysis", 2)])
def test_every_figure_is_embedded_with_a_caption(pages, name, n):
    page = pages[name]
    assert page.count("data:image/png;base64,") == page.count("<figure>") == n
    assert len(re.findall(r"<figcaption>[^<]{10,}</figcaption>", page)) == n


def test_compare_page_states_model_road_speed_duration_and_seed(pages):
    page = pages["compare"]
    for fact in ("quarter car", ESCAPED, "79.92 km/h", "22.2 m/s", "<dd>2 s</dd>", "<dd>7</dd>"):
        assert fact in page


def test_design_page_keeps_its_sections_and_the_toml(pages):
    page = pages["design"]
    for heading in ("Design sheet", "Warnings and notes", "Checks", "Comparison", "Design by simulation", "Figures",
                    "Design file"):
        assert f"<h2>{heading}</h2>" in page
    assert "<pre># smoothride design" in page and "[vehicle]" in page
    text = " ".join(page.split())
    assert "(120 candidates, 3.5 s)" in text and "(12.1 % less)" in text


def test_templates_are_package_data():
    folder = files("smoothride.report") / "templates"
    shipped = {p.name for p in folder.iterdir()}
    assert {"base.html.j2", *PAGES} <= shipped
    assert set(PAGES) <= set(environment().list_templates())
    pyproject = Path(__file__).parents[1] / "pyproject.toml"
    package_data = tomllib.loads(pyproject.read_text())["tool"]["setuptools"]["package-data"]
    assert "templates/*" in package_data["smoothride.report"]


def test_environment_escapes_everything_and_refuses_missing_names():
    env = environment()
    assert env.from_string("{{ x }}").render(x=HOSTILE) == ESCAPED
    assert env.get_template("base.html.j2").render(title=HOSTILE).count(ESCAPED) == 1
    with pytest.raises(jinja2.UndefinedError):
        env.get_template("base.html.j2").render()
