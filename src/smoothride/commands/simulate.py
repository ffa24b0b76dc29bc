"""``smoothride simulate``: quarter cars on the thesis's inputs, compared."""

from __future__ import annotations

import json

import click

from smoothride.commands._options import MEMORY, UNITS, OutputFile, json_option
from smoothride.outputs import FIGURE_SUFFIXES
from smoothride.units import quantity


@click.command()
@click.argument("config", required=False, type=click.Path(dir_okay=False))
@click.option("--shock", "shocks", default="1,2,3", show_default=True,
              help="Thesis shocks to compare when no damper is configured (comma list of 1, 2, 3).")
@click.option("--input", "kind", type=click.Choice(["step", "ramp", "sine", "bump", "profile"]), default="step",
              show_default=True, help="Road input.")
@click.option("--height", default="1 in", show_default=True, help="Step, ramp or bump height, with units.")
@click.option("--velocity", default="15.4 in/s", show_default=True, help="Ramp rise velocity.")
@click.option("--amplitude", default="1 in", show_default=True, help="Sine amplitude.")
@click.option("--frequency", default="18 rad/s", show_default=True, help="Sine frequency (rad/s or Hz).")
@click.option("--length", default="1 ft", show_default=True, help="Bump length.")
@click.option("--speed", default=None, help="Bump crossing speed (default 20 mph); profile speed for distance CSVs.")
@click.option("--profile", type=click.Path(exists=True, dir_okay=False), default=None,
              help="CSV of time or distance vs height, units in the header (e.g. 'time [s],height [mm]').")
@click.option("--duration", default=None, help="Simulated time [default: 1.3 s; a profile: to its end].")
@click.option("--dt", default=None, help="RK4 time step (default: 1/300 of the fastest mode's period).")
@click.option("--solver", type=click.Choice(["rk4", "adaptive"]), default="rk4", show_default=True,
              help="Fixed-step RK4, or the solve_ivp reference with exact valve-stop events.")
@click.option("--method", default="LSODA", show_default=True, help="solve_ivp method for --solver adaptive.")
@click.option("--rtol", default=1e-8, show_default=True, type=click.FloatRange(0, 0.1, min_open=True),
              help="Relative tolerance for --solver adaptive.")
@click.option("--fd-jerk", is_flag=True, help="Report the thesis's finite-difference jerk instead of the analytic one.")
@click.option("--tire-can-lift", is_flag=True, help="Let the wheel leave the road (tire cannot pull).")
@UNITS
@json_option("the summaries")
@click.option("--csv", "csv_path", type=OutputFile(), default=None,
              help="Write the time histories (SI) to this CSV; with several dampers, one file each: NAME inserted.")
@click.option("--plot", "plot_path", type=OutputFile(FIGURE_SUFFIXES), default=None,
              help=f"Write displacement, acceleration and jerk plots to this figure ({', '.join(FIGURE_SUFFIXES)}).")
@MEMORY
def simulate(config, shocks, kind, height, velocity, amplitude, frequency, length, speed, profile, duration, dt,
             solver, method, rtol, fd_jerk, tire_can_lift, units, as_json, csv_path, plot_path, memory_limit) -> None:
    """Simulate quarter cars and compare their dampers.

    With no arguments: the thesis's medium car with shocks #1 (inertial valve), #2 and #3
    (conventional) on the 1-inch step, printed as a table; nothing is written.

    CONFIG is an optional TOML file with a [vehicle] table and [dampers.NAME] tables (values
    with units, e.g. "3.0 lbf*s^2/in" or "525 kg").
    """
    from smoothride.cars import cars_from_config, parse_shocks
    from smoothride.commands._roads import option_road
    from smoothride.report.summaries import summary_document, summary_text, write_histories
    from smoothride.roads.registry import default_duration
    from smoothride.simulation import run_warnings, simulate_many
    from smoothride.solvers import RK4, Adaptive

    road = option_road(kind, {"height": height, "velocity": velocity, "amplitude": amplitude,
                              "angular_frequency": frequency, "length": length, "speed": speed}, profile)
    step = None if dt is None else quantity(dt, "s", "--dt")
    t_end = default_duration(road) if duration is None else quantity(duration, "s", "--duration")
    chosen = RK4(dt=step) if solver == "rk4" else Adaptive(method=method, rtol=rtol, output_dt=step)
    cars = cars_from_config(config, parse_shocks(shocks), tire_can_lift)
    notes = run_warnings(cars, road, t_end)
    responses = simulate_many(cars, road, t_end, chosen, finite_difference_jerk=fd_jerk, memory_limit=memory_limit)
    write_histories(responses, csv_path, plot_path)
    click.echo(json.dumps(summary_document(responses, road, units, notes), indent=2, allow_nan=False) if as_json
               else summary_text(responses, road, t_end, units))
