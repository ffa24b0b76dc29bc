"""``smoothride explore`` in a real browser: Playwright driving Debian's Chromium, headless (issue 19).

The app is served in-process on a free localhost port; one page is opened for the module and every
request it makes is recorded.  Skipped where Panel, Playwright or a Chromium executable is missing
(``.ci/run`` installs Chromium with apt).  Each view's screenshot goes to the test's tmp folder; with
``SMOOTHRIDE_SCREENSHOT=docs/explore.png`` the Response view is also written there (for the README), with
``SMOOTHRIDE_CONCEPTS_SCREENSHOT=docs/explore-concepts.png`` the Concepts view with a benchmark loaded.
The Concepts view's benchmark is made here by the library: every concept, tuned on two tiny roads (a few
seconds).
"""

from __future__ import annotations

import itertools
import json
import os
import shutil
import socket
import time
import urllib.request
from pathlib import Path
from urllib.parse import urlparse

import pytest

from tests.conftest import run_cli

try:
    from playwright import sync_api
except ImportError:  # the browser tests skip
    sync_api = None

CHROMIUM = next((p for p in (os.environ.get("SMOOTHRIDE_CHROMIUM"), "/usr/bin/chromium", shutil.which("chromium"),
                             shutil.which("chromium-browser")) if p and Path(p).exists()), None)
TIMEOUT_MS = 20_000
JERK = "run:inertial valve (designed)"


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def _tiny_settings():
    """Every concept on a 1.5 s ISO 8608 C road at 80 km/h (two seeds) and a 1 s square edge, four sweep
    points each, three candidates per road (as tests/test_benchmark.py's tiny benchmark)."""
    from smoothride.benchmark import BenchmarkSettings
    from smoothride.benchmark.roads import KM_H, RoadCase
    from smoothride.benchmark.tuning import TuningSettings
    from smoothride.roads.events import BumpRoad
    from smoothride.roads.iso8608 import ISO8608Road

    roads = (RoadCase("iso8608:C", ISO8608Road("C"), 80 * KM_H, 1.5, (0, 1)),
             RoadCase("edge", BumpRoad(0.0254, 30.0), 20 * 0.44704, 1.0, comfort="vibration_dose_value"))
    return BenchmarkSettings(roads, TuningSettings(base_exponent=2, max_exponent=2, candidates=3), "tiny")


@pytest.fixture(scope="module")
def tiny_benchmark(tmp_path_factory):
    """A benchmark.json of the tiny benchmark, computed as the Concepts view computes one, and the
    progress it reported."""
    from smoothride.explore.concepts_state import compute_benchmark

    seen: list[tuple[float, str]] = []
    results = compute_benchmark(None, _tiny_settings(), progress=lambda share, line: seen.append((share, line)))
    path = tmp_path_factory.mktemp("benchmark") / "benchmark.json"
    path.write_text(json.dumps(results.document, allow_nan=False))
    return path, seen


@pytest.fixture(scope="module")
def server():
    pytest.importorskip("panel")
    import smoothride.cli  # noqa: F401 - imported before the server's thread starts (see warm_up)
    from smoothride.explore.app import start, warm_up
    from smoothride.explore.design_state import Workbench

    bench = Workbench.load()
    warm_up(bench)
    port = _free_port()
    thread = start(bench, port, "127.0.0.1", show=False, threaded=True)
    url = f"http://127.0.0.1:{port}/"
    deadline = time.monotonic() + 30
    while True:
        try:
            with urllib.request.urlopen(url, timeout=5) as response:
                if response.status == 200:
                    break
        except OSError:
            if time.monotonic() > deadline:
                raise
            time.sleep(0.2)
    yield url
    thread.stop()


@pytest.fixture(scope="module")
def browser():
    if sync_api is None:
        pytest.skip("Playwright is not installed (pip install playwright)")
    if CHROMIUM is None:
        pytest.skip("no Chromium executable (apt-get install chromium)")
    with sync_api.sync_playwright() as playwright:
        try:
            chromium = playwright.chromium.launch(executable_path=CHROMIUM, headless=True,
                                                  args=["--no-sandbox", "--disable-gpu"], timeout=TIMEOUT_MS)
        except sync_api.Error as exc:
            pytest.skip(f"Chromium at {CHROMIUM} does not start: {str(exc).splitlines()[0]}")
        yield chromium
        chromium.close()


@pytest.fixture(scope="module")
def session(server, browser):
    """The page, loaded once, with every request and every console error it produced."""
    context = browser.new_context(viewport={"width": 1500, "height": 1000}, accept_downloads=True)
    page = context.new_page()
    page.set_default_timeout(TIMEOUT_MS)
    requests, errors = [], []
    page.on("request", lambda r: requests.append(r.url))
    page.on("console", lambda m: errors.append(m.text) if m.type == "error" else None)
    page.on("pageerror", lambda e: errors.append(str(e)))
    page.goto(server, wait_until="load")
    page.wait_for_function(f"() => window.Bokeh && Bokeh.documents.length > 0 && "
                           f"Bokeh.documents[0].get_model_by_name({JERK!r}) && "
                           f"Bokeh.documents[0].get_model_by_name({JERK!r}).data.t.length > 0")
    yield page, requests, errors
    context.close()


def test_an_uploaded_profile_is_read_as_simulate_reads_the_file(tmp_path):
    from smoothride.errors import ConfigError
    from smoothride.explore.response_state import profile_from_upload
    from smoothride.roads.inputs import read_profile_csv

    text = "distance [ft],height [in]\n0,0\n10,0\n10.5,1\n40,1\n"
    (tmp_path / "road.csv").write_text(text)
    ours = profile_from_upload(text.encode(), "road.csv", "20 mph")
    theirs = read_profile_csv(tmp_path / "road.csv", 8.9408)
    assert ours.times.tolist() == pytest.approx(theirs.times.tolist(), rel=1e-12)
    assert ours.heights.tolist() == theirs.heights.tolist()
    for bad in ("time,height\n0,0\n1,1\n", "time [s],height [m]\n0,0\n", "time [s],height [m]\n0,0\n1,x\n"):
        (tmp_path / "bad.csv").write_text(bad)
        with pytest.raises(ConfigError) as expected:
            read_profile_csv(tmp_path / "bad.csv")
        with pytest.raises(ConfigError) as got:
            profile_from_upload(bad.encode(), str(tmp_path / "bad.csv"))
        assert str(got.value) == str(expected.value)
    with pytest.raises(ConfigError, match="not UTF-8"):
        profile_from_upload(b"\xff\xfe", "x.csv")


def test_every_bad_upload_gets_a_one_line_message(tmp_path):
    """An empty file (Panel hands it over as no value), blank rows, a bad speed: each its one line, the file
    reader's where it reads the same text."""
    from smoothride.errors import ConfigError, ParameterError
    from smoothride.explore.common import one_line
    from smoothride.explore.response_state import profile_from_upload
    from smoothride.roads.inputs import read_profile_csv

    short = "ConfigError: profile empty.csv: needs a header and at least two rows of two columns"
    for data in (None, b""):
        with pytest.raises(ConfigError) as got:
            profile_from_upload(data, "empty.csv")
        assert one_line(got.value) == short
    blank = "time [s],height [m]\n\n\n\n"
    (tmp_path / "blank.csv").write_text(blank)
    with pytest.raises(ConfigError) as expected:
        read_profile_csv(tmp_path / "blank.csv")
    with pytest.raises(ConfigError) as got:
        profile_from_upload(blank.encode(), str(tmp_path / "blank.csv"))
    assert str(got.value) == str(expected.value)
    assert str(got.value).endswith("blank.csv: needs a header and at least two rows of two columns")
    with pytest.raises(ParameterError, match="--speed"):
        profile_from_upload(b"distance [m],height [m]\n0,0\n1,0.01\n", "road.csv", "fast")
    with pytest.raises(ConfigError, match="a speed is needed"):
        profile_from_upload(b"distance [m],height [m]\n0,0\n1,0.01\n", "road.csv", " ")


def test_a_picked_front_point_simulated_again_gives_the_benchmarks_numbers(tiny_benchmark):
    """On the one-seed edge the re-simulated run's measures are the front point's, every concept."""
    from smoothride.benchmark.measures import MEASURES
    from smoothride.explore.benchmark_reader import BenchmarkResults
    from smoothride.explore.concepts_state import concept_run

    results = BenchmarkResults.read(tiny_benchmark[0])
    assert results.car is None  # rebuilt from the document's car table
    key = results.roads()["edge at 32 km/h"]
    fronts = results.front_columns(key)
    assert len(fronts) >= 5
    for concept, index in ((c, i) for c, columns in fronts.items() for i in columns["point"]):
        point = results.point(key, concept, index)
        run = concept_run(results, key, concept, index)
        assert run.response.time[-1] == pytest.approx(1.0, abs=1e-3)  # the edge road lasts 1 s
        for name in MEASURES:
            assert getattr(run.measures, name) == pytest.approx(point[name], rel=1e-9, abs=1e-12), (concept, name)
        assert [r[0] for r in results.parameter_rows(concept, point)] == list(point["parameters"])
    random_road = results.roads()["iso8608:C at 80 km/h, 2 seeds"]
    concept, index = next(iter(results.front_columns(random_road))), 0
    one, two = (concept_run(results, random_road, concept, index, seed) for seed in (0, 1))
    assert one.measures.comfort_weighted_rms != two.measures.comfort_weighted_rms
    mean = (one.measures.comfort_weighted_rms + two.measures.comfort_weighted_rms) / 2
    assert mean == pytest.approx(results.point(random_road, concept, index)["comfort_weighted_rms"], rel=1e-9)


def test_the_benchmark_option_opens_the_concepts_view_on_its_file(tiny_benchmark):
    """``smoothride explore --benchmark PATH`` loads the file with the vehicle; each page starts on its fronts."""
    pytest.importorskip("panel")
    from smoothride.explore.design_state import Workbench
    from smoothride.explore.views import Explorer

    bench = Workbench.load(benchmark=tiny_benchmark[0])
    assert bench.benchmark is not None and bench.benchmark.source == str(tiny_benchmark[0])
    explorer = Explorer(bench)
    assert explorer.road_case.value == "iso8608:C@80km/h"
    shown = {c: list(s.data["tire_load_ratio"]) for c, s in explorer.front_sources.items() if s.data["point"]}
    fronts = bench.benchmark.front_columns("iso8608:C@80km/h")
    assert shown == {c: columns["tire_load_ratio"] for c, columns in fronts.items()}
    concept = next(iter(shown))
    explorer.front_sources[concept].selected.indices = [0]  # as a tap does
    assert len(explorer.concept_sources["tuned"].data["body_jerk"]) > 100
    assert "<td" in explorer.concept_parameters.object and explorer.messages["concepts"].object == ""


def test_a_benchmark_computed_here_reports_real_progress(tiny_benchmark):
    from smoothride.explore.concepts_state import benchmark_stages

    shares = [share for share, _ in tiny_benchmark[1]]
    assert len(shares) == benchmark_stages() and shares[-1] == 1.0
    assert all(a < b for a, b in itertools.pairwise(shares))
    assert "reference damper" in tiny_benchmark[1][0][1] and "tuned" in tiny_benchmark[1][-1][1]


def test_the_optimiser_reports_its_progress():
    from smoothride.designer.optimize import optimize_design
    from smoothride.explore.design_state import DesignChoice, Workbench

    base, _ = Workbench.load().design(DesignChoice())
    shares: list[float] = []
    result = optimize_design(base, maxiter=3, popsize=4, progress=shares.append)
    assert shares[-1] == 1.0 and 2 <= len(shares) <= 4 and shares == sorted(shares)
    assert result.evaluations > 0


def test_a_bad_benchmark_file_gets_a_one_line_message(tmp_path):
    from smoothride.errors import ConfigError
    from smoothride.explore.benchmark_reader import BenchmarkResults
    from smoothride.explore.common import one_line

    cases = {None: "ConfigError: benchmark b.json: the file is empty",
             b"{not json": "ConfigError: benchmark b.json: not JSON (",
             b"[1, 2]": "ConfigError: benchmark b.json: a JSON object is needed, got list",
             b'{"car": {}, "concepts": [], "settings": {"roads": []}}': "ConfigError: benchmark b.json: no 'fronts'"}
    for data, message in cases.items():
        with pytest.raises(ConfigError) as got:
            BenchmarkResults.from_upload(data, "b.json")
        assert one_line(got.value).startswith(message) and "\n" not in one_line(got.value)
    result = run_cli("explore", "--benchmark", tmp_path / "none.json", "--no-browser")
    assert result.exit_code == 2 and result.stderr.startswith(f"ConfigError: benchmark {tmp_path / 'none.json'}: ")


def test_the_plotted_samples_keep_every_peak_of_a_long_run():
    from smoothride.explore.design_state import DesignChoice, Workbench
    from smoothride.explore.response_state import InputChoice, plotted_columns, ride, road_for

    bench = Workbench.load()
    design, _ = bench.design(DesignChoice())
    run = ride({"valve": design.designed_car}, *road_for(InputChoice(kind="iso8608", duration="5 s")))["valve"]
    columns = plotted_columns(run, max_points=2000)
    assert run.time.size > 10_000 and columns["t"].size <= 2000
    for name in ("body_acceleration", "body_jerk", "suspension_travel", "valve_opening"):
        assert columns[name].max() == run[name].max() and columns[name].min() == run[name].min()


def test_only_loopback_hosts_count_as_local():
    from smoothride.explore.app import is_loopback

    assert all(map(is_loopback, ("127.0.0.1", "localhost", "::1", "127.0.0.2")))
    assert not any(map(is_loopback, ("0.0.0.0", "192.168.1.5", "example.org")))


def _jerk(page) -> list[float]:
    return page.evaluate(f"() => Array.from(Bokeh.documents[0].get_model_by_name({JERK!r}).data.body_jerk)")


def _tab(page, name: str) -> None:
    page.locator(".bk-tab", has_text=name).first.click()
    page.wait_for_timeout(300)


def _enter(page, css: str, text: str) -> None:
    box = page.locator(f"{css} input").first
    box.fill(text)
    box.press("Enter")


def _wait_for_change(page, before, read, what: str):
    deadline = time.monotonic() + TIMEOUT_MS / 1000
    while time.monotonic() < deadline:
        now = read()
        if now != before:
            return now
        page.wait_for_timeout(50)
    raise AssertionError(f"{what} did not change within {TIMEOUT_MS} ms")


def test_page_loads_with_no_console_error_and_no_external_request(session, tmp_path_factory):
    page, requests, errors = session
    shots = tmp_path_factory.mktemp("explore-screens")
    for name in ("Design", "Response", "Concepts", "Export"):
        _tab(page, name)
        page.screenshot(path=str(shots / f"{name.lower()}.png"), full_page=True)
        assert (shots / f"{name.lower()}.png").stat().st_size > 10_000
        if name == "Response" and os.environ.get("SMOOTHRIDE_SCREENSHOT"):
            page.screenshot(path=os.environ["SMOOTHRIDE_SCREENSHOT"], full_page=False)
    assert "smoothride benchmark" in page.locator(".sr-concepts").inner_text()
    assert requests, "no request recorded"
    external = [u for u in requests if urlparse(u).scheme not in ("data", "blob")
                and urlparse(u).hostname not in ("127.0.0.1", "localhost")]
    assert external == []
    assert errors == []


def _wait_for_value(page, read, expected):
    """``read()`` once it equals ``expected`` (the page may still be drawing what it was sent), or its
    last value after the timeout, for the caller's assertion to show what differs."""
    deadline = time.monotonic() + TIMEOUT_MS / 1000
    now = read()
    while now != expected and time.monotonic() < deadline:
        page.wait_for_timeout(50)
        now = read()
    return now


def _model_data(page, name: str, column: str) -> list:
    return page.evaluate(f"() => Array.from(Bokeh.documents[0].get_model_by_name({name!r}).data[{column!r}])")


def _click_front_point(page, concept: str, row: int) -> None:
    """Click, with the mouse, row ``row`` of ``concept``'s front (its place computed by the plot's own scales)."""
    x, y = page.evaluate("""([concept, row]) => {
        const doc = Bokeh.documents[0];
        const fig = doc.get_model_by_name('figure:fronts'), src = doc.get_model_by_name('front:' + concept);
        let view = null;
        for (const root of Bokeh.index) { view = root.owner ? root.owner.find_one(fig) : null; if (view) break; }
        view.canvas_view.el.scrollIntoView({block: 'center'});
        const box = view.canvas_view.el.getBoundingClientRect();
        return [box.left + view.frame.x_scale.compute(src.data.tire_load_ratio[row]),
                box.top + view.frame.y_scale.compute(src.data.comfort[row])];
    }""", [concept, row])
    page.mouse.click(x, y)


def _fronts_shown(page, concepts) -> dict[str, list]:
    return {c: _model_data(page, f"front:{c}", "tire_load_ratio") for c in concepts}


def test_the_concepts_view_shows_the_fronts_and_a_picked_points_response(session, tiny_benchmark, tmp_path):
    page, _, errors = session
    path, _ = tiny_benchmark
    doc = json.loads(path.read_text())
    _tab(page, "Concepts")
    page.locator(".sr-benchmark-upload input[type=file]").set_input_files(
        files=[{"name": "bad.json", "mimeType": "application/json", "buffer": b"{}"}])
    sync_api.expect(page.locator(".sr-message-concepts")).to_contain_text(
        "ConfigError: benchmark bad.json: no 'car'", timeout=TIMEOUT_MS)
    page.locator(".sr-benchmark-upload input[type=file]").set_input_files(str(path))
    sync_api.expect(page.locator(".sr-benchmark-status")).to_contain_text("2 road cases", timeout=TIMEOUT_MS)
    sync_api.expect(page.locator(".sr-message-concepts")).to_have_text("", timeout=TIMEOUT_MS)
    names = [c["name"] for c in doc["concepts"]]

    def ours(key: str) -> dict[str, list]:
        fronts = {f["concept"]: [p["tire_load_ratio"] for p in f["points"]] for f in doc["fronts"] if f["key"] == key}
        return {c: fronts.get(c, []) for c in names}

    shown = _wait_for_value(page, lambda: _fronts_shown(page, names), ours("iso8608:C@80km/h"))
    assert shown == ours("iso8608:C@80km/h") and sum(map(bool, shown.values())) >= 5
    tuned = "concept:tuned"
    assert _model_data(page, tuned, "body_jerk") == []
    table = page.locator(".sr-concept-parameters table")  # none until a point is picked
    first, last = (c for c in (names[0], names[-1]) if shown[c])  # two concepts with points on this road
    picked = []
    for concept, index in ((first, 0), (last, len(shown[last]) - 1)):
        before_jerk, before_table = _model_data(page, tuned, "body_jerk"), table.all_inner_texts()
        _click_front_point(page, concept, index)
        jerk = _wait_for_change(page, before_jerk, lambda: _model_data(page, tuned, "body_jerk"),
                                "the picked point's jerk")
        text = _wait_for_change(page, before_table, table.all_inner_texts, "the parameter table")[0]
        front = next(f for f in doc["fronts"] if f["key"] == "iso8608:C@80km/h" and f["concept"] == concept)
        for name, value in front["points"][index]["parameters"].items():
            assert f"{name}\t{value:.6g}" in text
        assert len(jerk) > 100 and max(map(abs, _model_data(page, tuned, "suspension_travel"))) > 0
        sync_api.expect(page.locator(".sr-concept-title")).to_contain_text(f"{concept}, front point {index}")
        picked.append(jerk)
    assert picked[0] != picked[1]
    page.locator(".sr-concept-seed select").first.select_option("1")
    _wait_for_change(page, picked[1], lambda: _model_data(page, tuned, "body_jerk"), "the jerk on seed 1")
    page.locator(".sr-road-case select").first.select_option(label="edge at 32 km/h")
    sync_api.expect(page.locator(".sr-concept-title")).to_contain_text("Pick a point", timeout=TIMEOUT_MS)
    shown = _wait_for_value(page, lambda: _fronts_shown(page, names), ours("edge@32km/h"))
    assert shown == ours("edge@32km/h")
    _click_front_point(page, next(c for c in names if shown[c]), 0)
    sync_api.expect(page.locator(".sr-concept-title")).to_contain_text("on edge@32km/h, seed 0", timeout=TIMEOUT_MS)
    page.screenshot(path=str(tmp_path / "concepts.png"), full_page=True)
    assert (tmp_path / "concepts.png").stat().st_size > 10_000
    if os.environ.get("SMOOTHRIDE_CONCEPTS_SCREENSHOT"):
        page.screenshot(path=os.environ["SMOOTHRIDE_CONCEPTS_SCREENSHOT"], full_page=True)
    assert "Traceback" not in page.content()
    assert errors == []


def test_the_concepts_view_computes_a_benchmark_with_a_progress_bar(session, monkeypatch):
    """The compute button runs the benchmark in process (here the tiny one in place of --quick) and the bar
    follows its stages."""
    import smoothride.benchmark as bm

    page, _, errors = session
    monkeypatch.setattr(bm, "quick_settings", lambda seeds=2: _tiny_settings())
    _tab(page, "Concepts")
    bar = page.locator(".sr-benchmark-progress progress")
    page.locator(".sr-benchmark-compute button").first.click()
    bar.first.wait_for(state="visible")
    seen = set()
    deadline = time.monotonic() + 60
    while bar.first.is_visible() and time.monotonic() < deadline:  # the bar goes when the run ends
        seen.add(int(bar.first.get_attribute("value") or 0))
        page.wait_for_timeout(40)
    sync_api.expect(page.locator(".sr-benchmark-status")).to_contain_text("computed here (tiny", timeout=TIMEOUT_MS)
    assert any(0 < v < 100 for v in seen), seen
    assert sum(map(bool, _fronts_shown(page, bm.run.CONCEPT_NAMES).values())) >= 5
    assert errors == []


def test_moving_the_natural_frequency_changes_the_jerk_plot_and_the_design_sheet(session):
    page, _, errors = session
    _tab(page, "Design")
    sheet = page.locator(".sr-sheet table")
    sheet_before, jerk_before = sheet.inner_text(), _jerk(page)
    handle = page.locator(".sr-wn .noUi-handle").first
    handle.focus()
    for _ in range(10):
        handle.press("ArrowRight")
    jerk_after = _wait_for_change(page, jerk_before, lambda: _jerk(page), "the jerk plot's data")
    sheet_after = _wait_for_change(page, sheet_before, sheet.inner_text, "the design sheet")
    assert max(map(abs, jerk_after)) != pytest.approx(max(map(abs, jerk_before)), rel=1e-6)
    assert "chosen" in sheet_after.split("valve natural frequency")[1].splitlines()[0]
    page.locator(".sr-reset button").first.click()
    _wait_for_change(page, sheet_after, sheet.inner_text, "the design sheet after the reset")
    assert errors == []


def test_a_bad_value_shows_the_cli_message_beside_the_control(session):
    page, _, errors = session
    _enter(page, ".sr-travel", "3 parsecs per fortnight")
    message = page.locator(".sr-message-travel")
    sync_api.expect(message).to_contain_text("ParameterError: --travel = ", timeout=TIMEOUT_MS)
    _enter(page, ".sr-travel", "1 m")  # parses, but hangs the valve open: the design procedure's message
    sync_api.expect(message).to_contain_text("eq. 2.18", timeout=TIMEOUT_MS)
    assert "Traceback" not in page.content()
    _enter(page, ".sr-travel", "")
    sync_api.expect(message).to_have_text("", timeout=TIMEOUT_MS)
    assert errors == []


def test_a_profile_upload_runs(session):
    page, _, errors = session
    _tab(page, "Response")
    page.locator(".sr-kind button", has_text="profile CSV").first.click()
    rows = "\n".join(f"{0.01 * i:.2f},{0.0 if i < 30 else 20.0}" for i in range(200))
    before = _jerk(page)
    page.locator(".sr-upload input[type=file]").set_input_files(
        files=[{"name": "road.csv", "mimeType": "text/csv", "buffer": f"time [s],height [mm]\n{rows}\n".encode()}])
    sync_api.expect(page.locator(".sr-profile-note")).to_contain_text("road.csv: 200 samples", timeout=TIMEOUT_MS)
    _wait_for_change(page, before, lambda: _jerk(page), "the jerk after the upload")
    sync_api.expect(page.locator(".sr-title")).to_contain_text("uploaded profile")
    page.locator(".sr-upload input[type=file]").set_input_files(
        files=[{"name": "bad.csv", "mimeType": "text/csv", "buffer": b"time,height\n0,0\n1,1\n"}])
    sync_api.expect(page.locator(".sr-message-input")).to_contain_text(
        "ConfigError: profile bad.csv: header 'time' does not name its unit", timeout=TIMEOUT_MS)
    page.locator(".sr-upload input[type=file]").set_input_files(
        files=[{"name": "empty.csv", "mimeType": "text/csv", "buffer": b""}])
    sync_api.expect(page.locator(".sr-message-input")).to_contain_text(
        "ConfigError: profile empty.csv: needs a header and at least two rows", timeout=TIMEOUT_MS)
    page.locator(".sr-kind button", has_text="step").first.click()
    sync_api.expect(page.locator(".sr-title")).to_contain_text("step 1 in", timeout=TIMEOUT_MS)
    assert errors == []


def test_the_toml_export_round_trips_through_simulate(session, tmp_path):
    page, _, errors = session
    _tab(page, "Design")
    _enter(page, ".sr-mass", "50 g")  # a design of its own, not the default one
    sync_api.expect(page.locator(".sr-sheet table")).to_contain_text("chosen", timeout=TIMEOUT_MS)
    page.wait_for_timeout(300)
    _tab(page, "Response")
    table = page.locator(".sr-metrics table").inner_text()
    peak = float(next(line for line in table.splitlines() if line.startswith("inertial valve")).split("\t")[1])
    _tab(page, "Export")
    with page.expect_download(timeout=TIMEOUT_MS) as info:
        page.locator(".sr-export-toml").first.click()
    path = tmp_path / "design.toml"
    info.value.save_as(path)
    with page.expect_download(timeout=TIMEOUT_MS) as info:
        page.locator(".sr-export-png").first.click()
    info.value.save_as(tmp_path / "figures.png")
    assert (tmp_path / "figures.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    result = run_cli("simulate", path, "--json")
    assert result.exit_code == 0, result.stderr
    dampers = {d["name"]: d["summary"] for d in json.loads(result.stdout)["dampers"]}
    assert set(dampers) == {"inertial valve (designed)", "shock #2", "shock #3"}
    assert dampers["inertial valve (designed)"]["peak_jerk"] == pytest.approx(peak, rel=1e-3)
    _enter(page, ".sr-mass", "")
    assert errors == []


def test_the_optimiser_runs_and_sets_the_controls(session):
    page, _, errors = session
    _tab(page, "Design")
    page.locator(".sr-reset button").first.click()
    page.wait_for_timeout(300)
    sheet = page.locator(".sr-sheet table")
    before = sheet.inner_text()
    bar = page.locator(".sr-progress progress")
    page.locator(".sr-optimise button").first.click()
    bar.first.wait_for(state="visible")
    seen = set()
    deadline = time.monotonic() + 90
    while bar.first.is_visible() and time.monotonic() < deadline:  # a real bar: the generations done
        seen.add(int(bar.first.get_attribute("value") or 0))
        page.wait_for_timeout(40)
    assert any(0 < v < 100 for v in seen), seen
    sync_api.expect(page.locator(".sr-message-optimise")).to_contain_text("less peak step jerk", timeout=90_000)
    after = _wait_for_change(page, before, sheet.inner_text, "the design sheet after the optimisation")
    assert "eq. 2.14" not in after.split("valve natural frequency")[1].splitlines()[0]
    page.locator(".sr-reset button").first.click()
    assert errors == []


def test_the_command_refuses_a_busy_port_and_a_missing_file_in_one_line():
    pytest.importorskip("panel")
    with socket.socket() as busy:
        busy.bind(("127.0.0.1", 0))
        busy.listen()
        port = busy.getsockname()[1]
        result = run_cli("explore", "--port", port, "--no-browser")
    assert (result.exit_code, result.stderr.strip()) == (
        2, f"ParameterError: --port = {port}: the port is in use on 127.0.0.1; choose another (--port 8051)")
    result = run_cli("explore", "no-such-car.toml", "--no-browser")
    assert result.exit_code == 2 and result.stderr.startswith("ConfigError: no-such-car.toml")
    assert "Traceback" not in result.stderr
