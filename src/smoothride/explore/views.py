"""The explorer's page: the design controls beside four views (Design, Response, Concepts, Export).

One :class:`Explorer` per browser session holds the controls and the last design and runs; every
change recomputes through :mod:`.design_state` and :mod:`.response_state` (the Concepts view through
:mod:`.concepts_state` and :mod:`.benchmark_reader`) and pushes new data into the plots'
sources.  Errors become the CLI's one-line message beside the control that caused them.
"""

from __future__ import annotations

import asyncio
import html
import io
import time
from dataclasses import replace
from functools import partial
from typing import cast

import panel as pn
from bokeh.models import ColumnDataSource, Range1d, TapTool
from bokeh.models.annotations import Title
from bokeh.models.renderers import DataRenderer
from bokeh.palettes import Category10_10
from bokeh.plotting import figure
from panel.viewable import Viewable

from smoothride.explore.benchmark_reader import BenchmarkResults
from smoothride.explore.common import format_metric, one_line, optional_quantity
from smoothride.explore.concepts_state import CONCEPT_SIGNALS, compute_benchmark, concept_names, concept_run
from smoothride.explore.design_state import DESIGNED, DesignChoice, Workbench, design_sheet, design_toml
from smoothride.explore.response_state import (
    METRIC_COLUMNS,
    PLOTTED,
    ROAD_CLASSES,
    InputChoice,
    describe_input,
    figures_png,
    metrics_rows,
    plotted_columns,
    profile_from_upload,
    ride,
    road_for,
)
from smoothride.roads.inputs import SampledProfile

#: line colours: the designed valve first, then the reference dampers
COLOURS = ("#c0392b", "#2c3e50", "#2980b9", "#27ae60", "#8e44ad", "#7f8c8d")
_INPUT_LABELS = {"step": "step", "bump": "bump at a speed", "sine": "sine", "iso8608": "ISO 8608 road",
                 "profile": "profile CSV"}


def _label(text: str) -> dict:
    """A widget's label keyword: ``label`` where Panel has it (1.9 on), ``name`` before."""
    return {"label" if "label" in pn.widgets.Widget.param else "name": text}


def _colour(kind: str) -> dict:
    """A button's colour keyword: ``color`` where Panel has it, ``button_type`` before."""
    return {"color" if "color" in pn.widgets.Button.param else "button_type": kind}


def _message_pane(css: str) -> pn.pane.HTML:
    return pn.pane.HTML("", css_classes=["sr-message", css], styles={"color": "#b00020", "font-size": "12px"},
                        margin=(0, 10, 6, 10), sizing_mode="stretch_width")


def _table_html(header: tuple, rows: list) -> str:
    head = "".join(f"<th style='text-align:left;padding:2px 8px'>{html.escape(str(h))}</th>" for h in header)
    body = "".join("<tr>" + "".join(f"<td style='padding:2px 8px'>{html.escape(str(c))}</td>" for c in row) + "</tr>"
                   for row in rows)
    return (f"<table style='border-collapse:collapse;font-size:13px'><thead><tr>{head}</tr></thead>"
            f"<tbody>{body}</tbody></table>")


async def _with_progress(work, bar, status=None):
    """``work(report)`` in a worker thread, its ``report(share, line=None)`` shown on ``bar`` (0-100) and
    ``status`` from this session's event loop, polled every 0.2 s; returns what ``work`` returns."""
    shared: dict = {"share": 0.0, "line": None}

    def report(share: float, line: str | None = None) -> None:  # runs in the worker thread: no Panel here
        shared["share"], shared["line"] = share, line

    future = asyncio.get_running_loop().run_in_executor(None, lambda: work(report))
    while not future.done():
        await asyncio.wait([future], timeout=0.2)
        bar.value = round(100 * shared["share"])
        if status is not None and shared["line"]:
            status.object = html.escape(shared["line"])
    return future.result()


class Explorer:
    """One session of the explorer: its controls, views and the state behind them.

    Parameters
    ----------
    bench : Workbench
        The vehicle, the reference damper and the cars compared (shared by sessions, read only).
    """

    def __init__(self, bench: Workbench):
        self.bench = bench
        self._quiet = False
        self._wn_from_equation = True
        self._last_control = "wn"
        equation, _ = bench.design(DesignChoice())
        self._equation = equation
        self.design = equation
        self.responses: dict = {}
        #: the input the reference dampers last ran on, their runs and their metrics rows
        self._reference_key: tuple[InputChoice, int] | None = None
        self._reference_runs: dict = {}
        self._reference_rows: list[tuple] = []
        self.update_seconds = 0.0
        self._build_design_controls()
        self._build_response_controls()
        self._build_figures()
        self._build_concepts()
        # fixed sizes: new text in a pane of the same size needs no new layout in the browser
        rows = len(self._equation.rows())
        self.sheet = pn.pane.HTML("", css_classes=["sr-sheet"], sizing_mode="stretch_width", height=28 + 20 * rows)
        self.notes = pn.pane.HTML("", css_classes=["sr-notes"], sizing_mode="stretch_width")
        self.metrics = pn.pane.HTML("", css_classes=["sr-metrics"], sizing_mode="stretch_width",
                                    height=30 + 22 * (1 + len(bench.others)))
        self.title = pn.pane.HTML("", css_classes=["sr-title"], width=380, height=24)
        self.timing = pn.pane.HTML("", css_classes=["sr-timing"], styles={"color": "#777"}, width=160, height=24)
        self.input_choice = InputChoice()
        self.refresh()

    # ---- controls ------------------------------------------------------------------------------
    def _build_design_controls(self) -> None:
        eq = self._equation
        self.wn = pn.widgets.FloatSlider(**_label("valve natural frequency omega_n [rad/s]"), start=5.0, end=300.0,
                                         step=0.5, value=round(eq.natural_frequency, 3), css_classes=["sr-wn"],
                                         sizing_mode="stretch_width")
        self.ratio = pn.widgets.FloatSlider(**_label("area ratio Av_max/Ac [-]"), start=0.5, end=6.0, step=0.05,
                                            value=eq.area_ratio, css_classes=["sr-ratio"], sizing_mode="stretch_width")
        self.ac = pn.widgets.TextInput(**_label("fixed orifice area Ac"),
                                       placeholder=f"eq. 2.13: {eq.orifice_area * 1e6:.4g} mm^2",
                                       css_classes=["sr-ac"], sizing_mode="stretch_width")
        self.travel = pn.widgets.TextInput(**_label("valve travel r_max"), css_classes=["sr-travel"],
                                           placeholder=f"needed A2/omega_n^2 ({eq.max_opening * 1e3:.3g} mm)",
                                           sizing_mode="stretch_width")
        self.mass = pn.widgets.TextInput(**_label("valve mass M"), css_classes=["sr-mass"], sizing_mode="stretch_width",
                                         placeholder=f"the thesis's valve ({eq.valve.mass * 1e3:.3g} g)")
        self.step = pn.widgets.TextInput(**_label("design step s_t"), value="1 in", css_classes=["sr-step"],
                                         sizing_mode="stretch_width")
        self.messages = {key: _message_pane(f"sr-message-{key}")
                         for key in ("wn", "ratio", "ac", "travel", "mass", "step", "input", "optimise", "concepts")}
        self.reset = pn.widgets.Button(**_label("reset to the equation design"), css_classes=["sr-reset"],
                                       sizing_mode="stretch_width")
        self.optimise = pn.widgets.Button(**_label("optimise by full simulation"), **_colour("primary"),
                                          css_classes=["sr-optimise"], sizing_mode="stretch_width")
        self.progress = pn.indicators.Progress(active=False, value=0, max=100, visible=False,
                                               sizing_mode="stretch_width", css_classes=["sr-progress"])

        def on_ratio(event) -> None:
            if self._live(event):
                self._on_design("ratio")

        for name in ("value", "value_throttled"):  # live for the step and the bump, on release for the rest
            self.wn.param.watch(self._on_wn, name)
            self.ratio.param.watch(on_ratio, name)
        for key in ("ac", "travel", "mass", "step"):
            getattr(self, key).param.watch(lambda e, key=key: self._on_design(key), "value")
        self.reset.on_click(self._on_reset)
        self.optimise.on_click(self._on_optimise)

    def _build_response_controls(self) -> None:
        self.kind = pn.widgets.RadioButtonGroup(options={v: k for k, v in _INPUT_LABELS.items()}, value="step",
                                                css_classes=["sr-kind"])
        text = dict(width=220)
        self.inputs = {
            "height": pn.widgets.TextInput(**_label("height"), value="1 in", css_classes=["sr-height"], **text),
            "length": pn.widgets.TextInput(**_label("bump length"), value="1 ft", css_classes=["sr-length"], **text),
            "speed": pn.widgets.TextInput(**_label("bump speed"), value="20 mph", css_classes=["sr-speed"], **text),
            "amplitude": pn.widgets.TextInput(**_label("amplitude"), value="1 in", css_classes=["sr-amplitude"],
                                              **text),
            "frequency": pn.widgets.TextInput(**_label("frequency"), value="18 rad/s", css_classes=["sr-frequency"],
                                              **text),
            "road_speed": pn.widgets.TextInput(**_label("speed"), value="80 km/h", css_classes=["sr-road-speed"],
                                               **text),
            "duration": pn.widgets.TextInput(**_label("duration"), value="10 s", css_classes=["sr-duration"], **text),
        }
        self.road_class = pn.widgets.Select(**_label("ISO 8608 class"), options=list(ROAD_CLASSES), value="C",
                                            css_classes=["sr-class"])
        self.upload = pn.widgets.FileInput(accept=".csv,text/csv", multiple=False, css_classes=["sr-upload"])
        self.profile: SampledProfile | None = None
        self.profile_note = pn.pane.HTML("", css_classes=["sr-profile-note"], margin=(0, 10))
        self.kind.param.watch(lambda e: self._show_inputs(), "value")
        for w in (*self.inputs.values(), self.road_class):
            w.param.watch(lambda e: self._on_input(), "value")
        self.upload.param.watch(self._on_upload, "value")
        self.input_box = pn.Column(sizing_mode="stretch_width")
        self._show_inputs(run=False)

    def _show_inputs(self, run: bool = True) -> None:
        shown = {"step": ["height"], "bump": ["height", "length", "speed"],
                 "sine": ["amplitude", "frequency", "duration"], "iso8608": ["road_speed", "duration"],
                 "profile": ["road_speed"]}[self.kind.value]
        widgets: list[Viewable] = [self.inputs[k] for k in shown]
        if self.kind.value == "iso8608":
            widgets.insert(0, self.road_class)
        if self.kind.value == "profile":
            widgets = [pn.pane.HTML("<small>CSV: a header naming the units (<code>time [s],height [mm]</code> or "
                                    "<code>distance [m],height [in]</code>), then two columns; a distance profile is "
                                    "met at the speed.</small>"), self.upload, self.profile_note, *widgets]
        self.input_box[:] = widgets
        if run:
            self._on_input()

    def _build_figures(self) -> None:
        names = [DESIGNED, *self.bench.others]
        self.sources = {name: ColumnDataSource({"t": [], **{k: [] for k in PLOTTED
                                                            if k != "valve_opening" or name == DESIGNED}},
                                               name=f"run:{name}") for name in names}
        self.figures = {}
        x_range = Range1d(start=0.0, end=1.3)
        for signal, label in PLOTTED.items():
            fig = figure(height=260, sizing_mode="stretch_width", x_range=x_range, title=label,
                         x_axis_label="time [s]", y_axis_label=label, tools="pan,wheel_zoom,box_zoom,reset,save",
                         name=f"figure:{signal}", output_backend="canvas")
            for name, colour in zip(names, COLOURS):
                if signal == "valve_opening" and name != DESIGNED:
                    continue
                fig.line("t", signal, source=self.sources[name], color=colour,
                         line_width=2.0 if name == DESIGNED else 1.3, legend_label=name)
            fig.legend.location = "top_right"
            fig.legend.label_text_font_size = "9pt"
            fig.legend.click_policy = "hide"
            self.figures[signal] = fig
        self.x_range = x_range

    def _build_concepts(self) -> None:
        """The Concepts view's widgets: the benchmark's source (upload, compute), the road selector, the
        fronts plot (a tap picks a point), the picked point's response plots and tables."""
        self.results: BenchmarkResults | None = None
        self.bench_upload = pn.widgets.FileInput(accept=".json,application/json", multiple=False,
                                                 css_classes=["sr-benchmark-upload"])
        self.bench_compute = pn.widgets.Button(**_label("compute a --quick benchmark here (about a minute)"),
                                               css_classes=["sr-benchmark-compute"])
        self.bench_progress = pn.indicators.Progress(value=0, max=100, visible=False, sizing_mode="stretch_width",
                                                     css_classes=["sr-benchmark-progress"])
        self.bench_status = pn.pane.HTML("", css_classes=["sr-benchmark-status"], sizing_mode="stretch_width",
                                         styles={"font-size": "12px", "color": "#333"})
        self.road_case = pn.widgets.Select(**_label("road case"), options={}, css_classes=["sr-road-case"], width=320)
        self.concept_seed = pn.widgets.Select(**_label("seed"), options=[0], visible=False,
                                              css_classes=["sr-concept-seed"], width=100)
        # one renderer per concept (a legend entry and a colour each, fixed across benchmarks)
        names = concept_names()
        self._concept_colours = {name: Category10_10[i % 10] for i, name in enumerate(names)}
        self.front_sources = {name: ColumnDataSource({"point": [], "tire_load_ratio": [], "comfort": [],
                                                      "peak_travel": []}, name=f"front:{name}") for name in names}
        self.reference_point = ColumnDataSource({"x": [], "y": []}, name="concepts:reference")
        fig = figure(height=420, sizing_mode="stretch_width", title="Pareto fronts: pick a point",
                     x_axis_label="r.m.s. dynamic tyre load / static load [-]", y_axis_label="comfort",
                     tools="pan,wheel_zoom,box_zoom,reset,save", name="figure:fronts", output_backend="canvas")
        dots: list[DataRenderer] = []
        for name, source in self.front_sources.items():
            colour = self._concept_colours[name]
            fig.line("tire_load_ratio", "comfort", source=source, color=colour, line_width=1.0, alpha=0.5,
                     legend_label=name)
            dots.append(fig.scatter("tire_load_ratio", "comfort", source=source, color=colour, size=10,
                                    legend_label=name, selection_line_color="black", nonselection_alpha=0.45))
            source.selected.on_change("indices", partial(self._on_pick, name))
        fig.scatter("x", "y", source=self.reference_point, marker="star", size=16, color="black",
                    legend_label="reference damper")
        fig.add_tools(TapTool(renderers=dots))
        fig.legend.label_text_font_size = "9pt"
        fig.legend.click_policy = "hide"
        fig.add_layout(fig.legend[0], "right")  # beside the plot: no point hidden under it
        self.fronts_figure = fig
        self.concept_sources = {name: ColumnDataSource({"t": [], **{k: [] for k in CONCEPT_SIGNALS}},
                                                       name=f"concept:{name}") for name in ("tuned", "reference")}
        x_range = Range1d(start=0.0, end=1.0)
        self.concept_figures = []
        for signal, label in CONCEPT_SIGNALS.items():
            f = figure(height=220, sizing_mode="stretch_width", x_range=x_range, title=label, x_axis_label="time [s]",
                       y_axis_label=label, tools="pan,wheel_zoom,box_zoom,reset,save", name=f"figure:concept:{signal}",
                       output_backend="canvas")
            f.line("t", signal, source=self.concept_sources["reference"], color="#7f8c8d", line_width=1.0,
                   legend_label="reference damper")
            f.line("t", signal, source=self.concept_sources["tuned"], color="#c0392b", line_width=1.6,
                   legend_label="picked concept")
            f.legend.location = "top_right"
            f.legend.label_text_font_size = "9pt"
            self.concept_figures.append(f)
        self.concept_x_range = x_range
        self.concept_title = pn.pane.HTML("<small>Pick a point on a front to see its time response.</small>",
                                          css_classes=["sr-concept-title"], sizing_mode="stretch_width")
        self.concept_parameters = pn.pane.HTML("", css_classes=["sr-concept-parameters"], width=380)
        self.concept_measures = pn.pane.HTML("", css_classes=["sr-concept-measures"], width=420)
        self._picked: tuple[str, int] | None = None
        self.bench_upload.param.watch(self._on_benchmark_upload, ["value", "filename"])
        self.bench_compute.on_click(self._on_benchmark_compute)
        self.road_case.param.watch(lambda e: self._show_fronts(), "value")
        self.concept_seed.param.watch(lambda e: self._show_pick(), "value")
        if self.bench.benchmark is not None:
            self._show_benchmark(self.bench.benchmark)

    def _show_benchmark(self, results: BenchmarkResults) -> None:
        """Show ``results``: its roads in the selector, the first road's fronts."""
        self.results = results
        roads = results.roads()
        unknown = [c for c in results.concepts if c not in self.front_sources]
        self.bench_status.object = html.escape(
            f"benchmark: {results.source}; car: {results.document['car'].get('name', '?')}; {len(roads)} road cases"
            + (f"; not shown (concepts this version does not know): {', '.join(unknown)}" if unknown else ""))
        self._quiet = True
        try:
            self.road_case.options = roads
            self.road_case.value = next(iter(roads.values()), None)
        finally:
            self._quiet = False
        self._show_fronts()

    def _show_fronts(self) -> None:
        """The fronts of the selected road case; the picked point and its response cleared."""
        if self._quiet or self.results is None or self.road_case.value is None:
            return
        key = self.road_case.value
        self.messages["concepts"].object = ""
        fronts = self.results.front_columns(key)
        reference = self.results.reference_point(key)
        seeds = self.results.road(key).get("seeds", [0])
        _, label = self.results.comfort(key)
        with pn.io.hold():
            for name, source in self.front_sources.items():
                source.selected.indices = []
                source.data = fronts.get(name, {k: [] for k in source.data})
            self.reference_point.data = {"x": [reference[0]] if reference else [],
                                         "y": [reference[1]] if reference else []}
            self.fronts_figure.yaxis.axis_label = label
            cast(Title, self.fronts_figure.title).text = f"Pareto fronts on {key}: pick a point"
            self._quiet = True
            try:
                self.concept_seed.options = list(seeds)
                self.concept_seed.value = seeds[0]
                self.concept_seed.visible = len(seeds) > 1
            finally:
                self._quiet = False
            self._picked = None
            for source in self.concept_sources.values():
                source.data = {"t": [], **{k: [] for k in CONCEPT_SIGNALS}}
            self.concept_title.object = "<small>Pick a point on a front to see its time response.</small>"
            self.concept_parameters.object = self.concept_measures.object = ""

    def _on_pick(self, concept: str, attr: str, old: list, indices: list) -> None:
        """A point of ``concept`` picked on the fronts plot (Bokeh's tap selection, ``indices`` the rows picked);
        the others unselected."""
        if not indices or self._quiet:
            return
        self._picked = (concept, int(self.front_sources[concept].data["point"][indices[0]]))
        self._quiet = True
        try:
            for name, source in self.front_sources.items():
                if name != concept:
                    source.selected.indices = []
        finally:
            self._quiet = False
        self._show_pick()

    def _show_pick(self) -> None:
        """Re-simulate the picked point on its road and seed; show its response and tables."""
        if self._quiet or self.results is None or self._picked is None:
            return
        concept, index = self._picked
        key = self.road_case.value
        self.messages["concepts"].object = ""
        try:
            run = concept_run(self.results, key, concept, index, self.concept_seed.value)
            point = self.results.point(key, concept, index)
        except Exception as exc:  # noqa: BLE001 - one line beside the view
            self.messages["concepts"].object = html.escape(one_line(exc))
            return
        measure, label = self.results.comfort(key)
        with pn.io.hold():
            self.concept_sources["tuned"].data = plotted_columns(run.response, signals=CONCEPT_SIGNALS)
            self.concept_sources["reference"].data = plotted_columns(run.reference, signals=CONCEPT_SIGNALS)
            self.concept_x_range.start, self.concept_x_range.end = 0.0, float(run.response.time[-1])
            self.concept_title.object = html.escape(
                f"{concept}, front point {index} on {key}, seed {run.seed}: {label.split(' [')[0]} of this run "
                f"{getattr(run.measures, measure):.4g} (the benchmark's mean over the seeds: "
                f"{format_metric(float(point[measure]))})")
            self.concept_parameters.object = ("<b>Tuned parameters</b>" + _table_html(
                ("parameter", "value", "SI unit"), self.results.parameter_rows(concept, point)))
            self.concept_measures.object = ("<b>Benchmark measures (mean over the seeds)</b>" + _table_html(
                ("measure", "value", "SI unit"), self.results.measure_rows(point)))

    def _on_benchmark_upload(self, *events) -> None:
        if self.bench_upload.value is None and self.bench_upload.filename is None:
            return
        self.messages["concepts"].object = ""
        try:
            results = BenchmarkResults.from_upload(self.bench_upload.value,
                                                   self.bench_upload.filename or "benchmark.json")
        except Exception as exc:  # noqa: BLE001 - the user's file: one line, no traceback
            self.messages["concepts"].object = html.escape(one_line(exc))
            return
        self._show_benchmark(results)

    async def _on_benchmark_compute(self, event) -> None:
        self.bench_compute.disabled = True
        self.bench_progress.value, self.bench_progress.visible = 0, True
        self.messages["concepts"].object = ""
        self.bench_status.object = "running the quick benchmark: the reference damper on every road ..."
        try:
            results = await _with_progress(lambda report: compute_benchmark(self.bench.path, progress=report),
                                           self.bench_progress, self.bench_status)
        except Exception as exc:  # noqa: BLE001 - shown as one line
            self.messages["concepts"].object = html.escape(one_line(exc))
            return
        finally:
            self.bench_compute.disabled = False
            self.bench_progress.visible = False
        self._show_benchmark(results)

    # ---- events --------------------------------------------------------------------------------
    def _live(self, event) -> bool:
        """Whether a slider's event should recompute: every move (``value``) on the step and the bump,
        the release (``value_throttled``) on the longer inputs."""
        return (event.name == "value") == (self.kind.value in ("step", "bump"))

    def _on_wn(self, event) -> None:
        if not self._live(event):
            return
        if not self._quiet:
            self._wn_from_equation = False
        self._on_design("wn")

    def _on_design(self, key: str) -> None:
        if self._quiet:
            return
        self._last_control = key
        self.refresh()

    def _on_input(self) -> None:
        if not self._quiet:
            self.refresh_response()

    def _on_reset(self, event) -> None:
        self._quiet = True
        try:
            self.wn.value = round(self._equation.natural_frequency, 3)
            self.ratio.value = self._equation.area_ratio
            self.ac.value = self.travel.value = self.mass.value = ""
            self.step.value = "1 in"
        finally:
            self._quiet = False
        self._wn_from_equation = True
        self.messages["optimise"].object = ""
        self.refresh()

    def _on_upload(self, event) -> None:
        if self.upload.value is None and self.upload.filename is None:
            return  # cleared, nothing chosen
        name = self.upload.filename or "upload.csv"
        try:  # an empty file comes as no value: profile_from_upload gives it the message of a short file
            self.profile = profile_from_upload(self.upload.value, name, self.inputs["road_speed"].value)
            self.profile_note.object = (f"{html.escape(name)}: {self.profile.times.size} samples, "
                                        f"{self.profile.end_time:.3g} s")
        except Exception as exc:  # noqa: BLE001 - any failure is the user's file: one line, no traceback
            self.profile = None
            self.profile_note.object = ""
            self.messages["input"].object = html.escape(one_line(exc))
            return
        if self.kind.value != "profile":
            self.kind.value = "profile"  # runs through _show_inputs
        else:
            self.refresh_response()

    async def _on_optimise(self, event) -> None:
        from smoothride.designer.optimize import optimize_design

        choice = self._choice()
        if choice is None:
            return
        self.optimise.disabled = True
        self.progress.value, self.progress.visible, self.progress.active = 0, True, True
        self.messages["optimise"].object = "optimising omega_n, Av_max/Ac and Ac by differential evolution ..."
        self.messages["optimise"].styles = {"color": "#333", "font-size": "12px"}
        try:
            base, _ = self.bench.design(choice)
            result = await _with_progress(
                lambda report: optimize_design(base, travel=choice.travel, seed=0, progress=report), self.progress)
        except Exception as exc:  # noqa: BLE001 - shown as one line
            self.messages["optimise"].styles = {"color": "#b00020", "font-size": "12px"}
            self.messages["optimise"].object = html.escape(one_line(exc))
            return
        finally:
            self.optimise.disabled = False
            self.progress.visible, self.progress.active = False, False
        d = result.design
        self._quiet = True
        try:
            self.wn.value = d.natural_frequency
            self.ratio.value = d.area_ratio
            self.ac.value = f"{d.orifice_area * 1e6:.9g} mm^2"
            if choice.travel is not None:
                self.travel.value = f"{d.max_opening * 1e3:.9g} mm"
        finally:
            self._quiet = False
        self._wn_from_equation = False
        self.messages["optimise"].object = html.escape(
            f"optimised: {result.jerk_reduction_percent:.1f} % less peak step jerk than the equation design "
            f"({result.evaluations} simulations in {result.elapsed:.1f} s)")
        self.refresh()

    # ---- computing -----------------------------------------------------------------------------
    def _choice(self) -> DesignChoice | None:
        """The design controls read as a :class:`DesignChoice`, or ``None`` after showing what is wrong."""
        for pane in self.messages.values():
            if pane not in (self.messages["optimise"], self.messages["input"], self.messages["concepts"]):
                pane.object = ""
        fields: dict[str, float | None] = {}
        for key, text_widget, unit, label, name in (
                ("ac", self.ac, "m^2", "Ac", "orifice_area"), ("travel", self.travel, "m", "--travel", "travel"),
                ("mass", self.mass, "kg", "--valve-mass", "valve_mass"),
                ("step", self.step, "m", "--step", "design_step")):
            try:
                fields[name] = optional_quantity(text_widget.value, unit, label)
            except Exception as exc:  # noqa: BLE001 - the CLI's one line, beside the control
                self.messages[key].object = html.escape(one_line(exc))
                return None
        design_step = fields["design_step"]
        if design_step is None:
            self.messages["step"].object = "ParameterError: --step needs a value, e.g. 1 in"
            return None
        # the sliders always hold a number (Panel types their value as optional)
        wn, ratio = cast(float, self.wn.value), cast(float, self.ratio.value)
        return DesignChoice(natural_frequency=None if self._wn_from_equation else float(wn), area_ratio=float(ratio),
                            orifice_area=fields["orifice_area"], travel=fields["travel"],
                            valve_mass=fields["valve_mass"], design_step=design_step)

    def refresh(self) -> None:
        """Recompute the design from the controls, then the runs (:meth:`refresh_response`)."""
        start = time.perf_counter()
        choice = self._choice()
        if choice is None:
            return
        try:
            design, notes = self.bench.design(choice)
        except Exception as exc:  # noqa: BLE001 - the design procedure's message, beside the last control moved
            self.messages[self._last_control].object = html.escape(one_line(exc))
            return
        self.design = design
        self.sheet.object = _table_html(("parameter", "value", "SI unit", "source"), design_sheet(design))
        items = "".join(f"<li>{html.escape(n)}</li>" for n in notes)
        self.notes.object = f"<b>Warnings</b><ul>{items}</ul>" if items else ""
        self.refresh_response(start)

    def refresh_response(self, start: float | None = None) -> None:
        """Run every car on the chosen input and update the plots and the metrics table.

        Parameters
        ----------
        start : float or None
            ``time.perf_counter()`` when the change began [s]; ``None``: now.
        """
        start = time.perf_counter() if start is None else start
        self.messages["input"].object = ""
        text = {k: cast(str, w.value) for k, w in self.inputs.items()}  # a TextInput always holds a str
        choice = InputChoice(kind=self.kind.value, road_class=self.road_class.value, profile=self.profile,
                             height=text["height"], length=text["length"], speed=text["speed"],
                             road_speed=text["road_speed"], amplitude=text["amplitude"], frequency=text["frequency"],
                             duration=text["duration"])
        key = (replace(choice, profile=None), id(choice.profile))
        try:
            road, duration = road_for(choice)
            if key != self._reference_key:  # the reference dampers run again only when the input changes
                self._reference_runs = ride(self.bench.others, road, duration)
                self._reference_rows = metrics_rows(self._reference_runs, self.bench.others)
                self._reference_key = None
            designed = {DESIGNED: self.design.designed_car}
            runs = ride(designed, road, duration)
            rows = metrics_rows(runs, designed) + self._reference_rows
        except Exception as exc:  # noqa: BLE001 - one line beside the input controls
            self.messages["input"].object = html.escape(one_line(exc))
            return
        changed = [DESIGNED] + (list(self.bench.others) if self._reference_key is None else [])
        self._reference_key = key
        self.responses, self.input_choice = {**runs, **self._reference_runs}, choice
        with pn.io.hold():
            for name in changed:
                self.sources[name].data = plotted_columns(self.responses[name])
            self.x_range.start, self.x_range.end = 0.0, float(duration)
            self.metrics.object = _table_html(("damper", *METRIC_COLUMNS),
                                              [(row[0], *map(format_metric, row[1:])) for row in rows])
            self.title.object = f"<b>{html.escape(describe_input(choice))}</b>, {duration:.3g} s"
        self.update_seconds = time.perf_counter() - start
        self.timing.object = f"computed in {self.update_seconds * 1e3:.0f} ms"

    # ---- views ---------------------------------------------------------------------------------
    def _labelled(self, widget, key: str):
        return pn.Column(widget, self.messages[key], sizing_mode="stretch_width", margin=0)

    def controls(self) -> pn.Column:
        """The design controls (always shown, beside the views).

        Returns
        -------
        panel.Column
            The sliders and fields, each with its message, reset and optimise.
        """
        return pn.Column(
            pn.pane.HTML("<h3 style='margin:4px 0'>Valve design</h3><small>Quantities take units "
                         "(<code>0.3 in</code>, <code>25 mm^2</code>, <code>40 g</code>); a bare number is SI; "
                         "a blank field takes the design procedure's value.</small>"),
            self._labelled(self.wn, "wn"), self._labelled(self.ratio, "ratio"), self._labelled(self.ac, "ac"),
            self._labelled(self.travel, "travel"), self._labelled(self.mass, "mass"), self._labelled(self.step, "step"),
            self.reset, self.optimise, self.progress, self.messages["optimise"],
            width=340, css_classes=["sr-controls"])

    def design_view(self) -> pn.Column:
        """Design: the vehicle's parameters, the live design sheet and its warnings.

        Returns
        -------
        panel.Column
            The view.
        """
        vehicle = _table_html(("parameter", "value", "SI unit"),
                              [(n, f"{v:.4g}", u) for n, v, u in self.bench.vehicle_rows()])
        return pn.Column(
            pn.pane.HTML(f"<h3>Vehicle</h3><small>{html.escape(self.bench.source)}</small>{vehicle}"),
            pn.pane.HTML("<h3>Design sheet</h3><small>The thesis's design procedure (eqs. 2.13-2.18), "
                         "recomputed on every change.</small>"),
            self.sheet, self.notes, sizing_mode="stretch_width", name="Design")

    def response_view(self) -> pn.Column:
        """Response: the input, the four signals with the reference dampers, the metrics table.

        Returns
        -------
        panel.Column
            The view.
        """
        figures = pn.GridBox(*[pn.pane.Bokeh(f, sizing_mode="stretch_width") for f in self.figures.values()],
                             ncols=2, sizing_mode="stretch_width")
        return pn.Column(
            pn.Row(self.kind, self.title, self.timing), self.input_box, self.messages["input"], figures,
            pn.pane.HTML("<h4 style='margin:4px 0'>Metrics</h4><small>tyre-load ratio: peak dynamic tire force over "
                         "the static load, max|F_t - (m1+m2) g| / ((m1+m2) g); a_w: ISO 2631-1 Wk.</small>"),
            self.metrics, sizing_mode="stretch_width", name="Response")

    def concepts_view(self) -> pn.Column:
        """Concepts: the damper-concepts benchmark's Pareto fronts; a picked point's time response and parameters.

        Returns
        -------
        panel.Column
            The view.
        """
        figures = pn.GridBox(*[pn.pane.Bokeh(f, sizing_mode="stretch_width") for f in self.concept_figures],
                             ncols=2, sizing_mode="stretch_width")
        return pn.Column(
            pn.pane.HTML("<h3 style='margin:4px 0'>Concepts</h3><p class='sr-concepts' style='font-size:13px'>"
                         "The Pareto fronts of <code>smoothride benchmark</code>: every damper concept tuned on its "
                         "own parameters, comfort (a_w, or VDV on the edge and pothole) against the r.m.s. tyre "
                         "load, one colour per concept, the reference damper a star. Open the "
                         "<code>benchmark.json</code> of <code>smoothride benchmark --out DIR</code> (or start with "
                         "<code>smoothride explore --benchmark DIR/benchmark.json</code>), or compute a quick one "
                         "here. Pick a point: its damper is simulated again on that road.</p>"),
            pn.Row(self.bench_upload, self.bench_compute), self.bench_progress, self.bench_status,
            self.messages["concepts"], pn.Row(self.road_case, self.concept_seed),
            pn.pane.Bokeh(self.fronts_figure, sizing_mode="stretch_width"), self.concept_title, figures,
            pn.Row(self.concept_parameters, self.concept_measures), sizing_mode="stretch_width", name="Concepts")

    def export_view(self) -> pn.Column:
        """Export: the design as TOML for ``smoothride simulate``, the figures as PNG.

        Returns
        -------
        panel.Column
            The download buttons and a preview of the TOML.
        """
        toml = pn.widgets.FileDownload(callback=self._toml_file, filename="design.toml", **_label("design.toml"),
                                       **_colour("primary"), css_classes=["sr-export-toml"])
        png = pn.widgets.FileDownload(callback=self._png_file, filename="figures.png", **_label("figures.png"),
                                      css_classes=["sr-export-png"])
        preview = pn.pane.HTML("", css_classes=["sr-toml-preview"], sizing_mode="stretch_width")

        def show_preview(event=None):
            text = design_toml(self.design, self.bench.others)
            preview.object = f"<pre style='font-size:12px'>{html.escape(text)}</pre>"

        show = pn.widgets.Button(**_label("show the TOML"), css_classes=["sr-show-toml"])
        show.on_click(show_preview)
        return pn.Column(
            pn.pane.HTML("<h3>Export</h3><p>The current design with the reference dampers, as a TOML file that "
                         "<code>smoothride simulate design.toml</code> reads; the four plots of the Response view as "
                         "one PNG. Files are made in memory and sent to the browser: nothing is written on the "
                         "server.</p>"), pn.Row(toml, png, show), preview, sizing_mode="stretch_width", name="Export")

    def _toml_file(self):
        return io.StringIO(design_toml(self.design, self.bench.others))

    def _png_file(self):
        return io.BytesIO(figures_png(self.responses, describe_input(self.input_choice)))

    def view(self) -> pn.Column:
        """The whole page: the controls beside the four views' tabs.

        Returns
        -------
        panel.Column
            The page.
        """
        tabs = pn.Tabs(self.design_view(), self.response_view(), self.concepts_view(), self.export_view(),
                       dynamic=False, sizing_mode="stretch_width", css_classes=["sr-tabs"])
        header = pn.pane.HTML("<h2 style='margin:4px 10px'>smoothride explore</h2>")
        return pn.Column(header, pn.Row(self.controls(), tabs, sizing_mode="stretch_width"),
                         sizing_mode="stretch_width")
