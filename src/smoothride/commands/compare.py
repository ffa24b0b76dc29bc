"""``smoothride compare``: ride comfort of several dampers on one road."""

from __future__ import annotations

import sys
from pathlib import Path

import click

from smoothride.commands._options import SEED, UNITS, echo_json, json_option, out_option
from smoothride.units import quantity


@click.command()
@click.argument("vehicle", required=False, type=click.Path(dir_okay=False))
@click.option("--road", "road_spec", default="iso8608:C", show_default=True,
              help="iso8608:A..H (random road); bump[:HEIGHT[:LENGTH]] and pothole[:DEPTH[:LENGTH]] (height or depth "
                   "in inches, default 1; length in metres, default 0.3); washboard[:AMPLITUDE] (inches, default 1); "
                   "or profile:FILE.csv.")
@click.option("--speed", default="80 km/h", show_default=True, help="Vehicle speed.")
@click.option("--duration", default="30 s", show_default=True, help="Simulated time.")
@click.option("--seed", default=0, show_default=True, type=SEED, help="Seed of the random road (a whole number >= 0).")
@click.option("--model", type=click.Choice(["quarter", "full"]), default="quarter", show_default=True,
              help="Quarter car, or the 7-degree-of-freedom full car (thesis corners, 126 in wheelbase, 60 in "
                   "track) with independent left and right ISO 8608 tracks.")
@click.option("--track-correlation", default=0.0, show_default=True, type=click.FloatRange(-1.0, 1.0),
              help="Correlation of the left and right ISO 8608 tracks (full car).")
@UNITS
@json_option("the comparison")
@out_option("report.html, comparison.json and the figures")
def compare(vehicle, road_spec, speed, duration, seed, model, track_correlation, units, as_json, out_dir) -> None:
    """Ride comfort of several dampers on the same road, side by side (ISO 2631-1 and jerk).

    Dampers: those of VEHICLE.toml, or by default the thesis's shocks #1-#3 and the inertial
    valve designed against #3. The tire cannot pull (lift-off is counted).
    """
    from smoothride.cars import cars_from_config, thesis_ride_cars
    from smoothride.comfort.ride import compare_dampers
    from smoothride.commands._roads import parse_road
    from smoothride.report.compare import compare_text, in_units, write_compare

    road = parse_road(road_spec)
    v = quantity(speed, "m/s", "--speed")
    t_end = quantity(duration, "s", "--duration")
    cars = thesis_ride_cars() if vehicle is None else cars_from_config(vehicle)
    with click.progressbar(length=len(cars), label=f"{road_spec} at {v * 3.6:.0f} km/h, {t_end:g} s",
                           file=sys.stderr, item_show_func=lambda name: name or "") as bar:
        doc, responses = compare_dampers(cars, road, v, t_end, seed, model, track_correlation,
                                         progress=lambda name: bar.update(1, name), vehicle_name=vehicle or "")
    if out_dir:
        write_compare(Path(out_dir), doc, responses)
    doc = in_units(doc, units)
    if as_json:
        echo_json(doc)
        return
    click.echo(compare_text(doc))
