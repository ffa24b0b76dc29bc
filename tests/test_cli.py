"""The command line: the README's main job, JSON, CSV, plots, TOML files.

The commands run in this process (tests.conftest.run_cli); the last tests start the installed
`smoothride` command end to end.
"""

from __future__ import annotations

import json
import os
import re
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import smoothride
from tests.conftest import run_cli

README = Path(__file__).resolve().parents[1] / "README.md"


def _run(*args, check=True):
    proc = run_cli(*args)
    if check:
        assert proc.exit_code == 0, proc.stderr
    return proc


def test_simulate_without_arguments_compares_three_shocks(tmp_path):
    proc = run_cli("simulate", cwd=tmp_path)
    assert proc.exit_code == 0, proc.stderr
    header = proc.stdout.splitlines()[1]
    assert header.split() == ["shock", "#1", "shock", "#2", "shock", "#3"]
    assert "overshoot_percent [%]" in proc.stdout and "max_jerk [m/s^3]" in proc.stdout
    assert list(tmp_path.iterdir()) == []  # writes nothing


def test_json_has_documented_fields_and_units():
    out = json.loads(_run("simulate", "--json", "--units", "ips").stdout)
    assert out["units"]["max_jerk"] == "in/s^3" and out["units"]["overshoot_percent"] == "%"
    names = [d["name"] for d in out["dampers"]]
    assert names == ["shock #1", "shock #2", "shock #3"]
    documented = re.findall(r"`(\w+)`", README.read_text().split("### `--json`")[1].split("##")[0])
    for entry in out["dampers"]:
        for field in entry["summary"]:
            assert field in documented, f"{field} not documented in the README"
    s1, s2 = (out["dampers"][i]["summary"] for i in (0, 1))
    assert abs(s1["overshoot_percent"] - 50.0) < 1.5
    assert s2["max_valve_opening"] is None
    assert s2["max_jerk"] > 3 * s1["max_jerk"]


def test_csv_and_plot_are_written(tmp_path):
    csv = tmp_path / "run.csv"
    png = tmp_path / "run.png"
    _run("simulate", "--shock", "1", "--input", "ramp", "--duration", "0.5 s", "--csv", str(csv), "--plot", str(png))
    header = csv.read_text().splitlines()[0]
    assert header.startswith("time [s],body_displacement [m]") and "body_jerk [m/s^3]" in header
    data = np.loadtxt(csv, delimiter=",", skiprows=1)
    assert data.shape[1] == len(header.split(",")) and data[-1, 0] >= 0.5
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_readme_toml_example_runs(tmp_path):
    text = README.read_text()
    toml = re.search(r"```toml\n(.*?)```", text, re.S).group(1)
    path = tmp_path / "car.toml"
    path.write_text(toml)
    out = json.loads(_run("simulate", str(path), "--json").stdout)
    assert [d["name"] for d in out["dampers"]] == ["conventional", "inertial"]
    # the example restates shocks #3 and #1 (natural frequency rounded to 65 rad/s)
    assert abs(out["dampers"][0]["summary"]["overshoot_percent"] - 49.84) < 0.05
    assert abs(out["dampers"][1]["summary"]["overshoot_percent"] - 50.7) < 0.2


def test_readme_python_example_runs():
    code = re.search(r"```python\n(.*?)```", README.read_text(), re.S).group(1)
    namespace: dict = {}
    exec(compile(code, "README.md", "exec"), namespace)
    assert namespace["summary"].overshoot_percent == pytest.approx(50.73, abs=0.05)
    assert namespace["frame"].index.name == "time"


def test_profile_input_from_csv(tmp_path):
    prof = tmp_path / "road.csv"
    prof.write_text("time [s],height [in]\n0,0\n0.05,0\n0.1,1\n2,1\n")
    out = json.loads(_run("simulate", "--shock", "2", "--input", "profile", "--profile", str(prof), "--json").stdout)
    assert out["input"]["type"] == "SampledProfile"
    summary = out["dampers"][0]["summary"]
    assert summary["overshoot_percent"] is None  # a measured profile has no settled height (issue 14)
    assert summary["peak_jerk"] > 0 and summary["peak_jerk"] == max(abs(summary["max_jerk"]), abs(summary["min_jerk"]))
    assert out["warnings"] == []  # the default duration covers the profile (2 s)
    short = json.loads(_run("simulate", "--shock", "2", "--input", "profile", "--profile", str(prof), "--duration",
                            "1 s", "--json").stdout)
    assert any("before the profile does" in w for w in short["warnings"])


@pytest.mark.parametrize("args, needle", [
    (["--dt", "0.05 s"], "too large for the"),
    (["--height", "3 kg"], "--height"),
    (["--solver", "adaptive", "--method", "Euler"], "method"),
])
def test_bad_options_give_one_line(args, needle):
    proc = _run("simulate", *args, check=False)
    assert proc.exit_code != 0
    lines = [line for line in proc.stderr.splitlines() if line.strip()]
    assert len(lines) == 1 and needle in lines[0] and "Traceback" not in proc.stderr


def test_library_errors_name_the_parameter_and_the_cli_its_flag(tmp_path):
    """A library error names the Python parameter (``shocks``, ``bounds``, ``fit_names``, ``only``); the
    command line prints the same message with the command's flag in its place."""
    from smoothride.cars import parse_shocks
    from smoothride.errors import ParameterError
    from smoothride.identify.parameters import parse_bounds, parse_fit
    from smoothride.reproduce.report import select

    record = tmp_path / "record.csv"
    record.write_text("velocity [m/s],force [N]\n0,0\n1,1\n")
    cases = [
        (lambda: parse_shocks("4"), "shocks = '4': each shock must be 1, 2 or 3",
         ["simulate", "--shock", "4"], "--shock = '4': each shock must be 1, 2 or 3"),
        (lambda: parse_bounds(["valve.area_ratio=4:1"]),
         "bounds 'valve.area_ratio=4:1': the lower bound must be below the upper",
         ["identify", record, "--fit", "valve.area_ratio", "--bounds", "valve.area_ratio=4:1"],
         "--bounds 'valve.area_ratio=4:1': the lower bound must be below the upper"),
        (lambda: parse_fit(""), "fit_names names no parameter; give e.g. fit_names='valve.natural_frequency'",
         ["identify", record, "--fit", ""], "--fit names no parameter; give e.g. --fit='valve.natural_frequency'"),
        (lambda: select("fig99"), "only: unknown section 'fig99'; choose from ",
         ["reproduce", "--only", "fig99"], "--only: unknown section 'fig99'; choose from "),
    ]
    for call, message, args, line in cases:
        with pytest.raises(ParameterError) as info:
            call()
        assert str(info.value).startswith(message)
        proc = run_cli(*args, cwd=tmp_path)
        assert proc.exit_code == 2 and proc.stderr.startswith(f"ParameterError: {line}")
        assert proc.stderr.count("\n") == 1 and proc.stderr[len("ParameterError: " + line):] == \
            str(info.value)[len(message):] + "\n"


def test_a_parameter_is_shown_under_its_flag_only_where_it_stands_as_a_word():
    """Not inside a path or a quoted value; only the parameters the error lists, only those the names give."""
    from smoothride.errors import ConfigError

    exc = ConfigError("/tmp/out/x holds 'out' results; use another out folder (out), out=1: out",
                      parameter=("out", "memory_limit"))
    assert exc.named({"out": "--out"}) == ("/tmp/out/x holds 'out' results; use another --out folder (--out), "
                                           "--out=1: --out")
    assert exc.named({}) == str(exc) and ConfigError("out folder").named({"out": "--out"}) == "out folder"


def _installed(*args, cwd=None):
    """Start the installed `smoothride` command (this interpreter's, else the PATH's, else -m)."""
    exe = shutil.which("smoothride", path=os.path.dirname(sys.executable)) or shutil.which("smoothride")
    cmd = [exe] if exe else [sys.executable, "-m", "smoothride.cli"]
    return subprocess.run([*cmd, *args], capture_output=True, text=True, cwd=cwd, timeout=600, check=False)


def test_installed_command_runs_the_readme_main_job(tmp_path):
    proc = _installed("design", cwd=tmp_path)
    assert proc.returncode == 0, proc.stderr
    assert "fixed orifice area Ac" in proc.stdout and "inertial valve (designed)" in proc.stdout
    assert list(tmp_path.iterdir()) == []


def test_installed_command_bad_option_is_one_line_and_status_2():
    proc = _installed("simulate", "--height", "3 kg")
    lines = [line for line in proc.stderr.splitlines() if line.strip()]
    assert proc.returncode == 2 and len(lines) == 1 and "--height" in lines[0] and "Traceback" not in proc.stderr


def test_installed_command_version():
    proc = _installed("--version")
    assert proc.returncode == 0 and proc.stdout.strip().endswith(f"version {smoothride.__version__}")
