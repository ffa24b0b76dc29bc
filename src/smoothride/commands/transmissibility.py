"""``smoothride transmissibility``: road-to-body gains of several dampers over frequency."""

from __future__ import annotations

import sys
from pathlib import Path

import click

from smoothride.commands._options import echo_json, json_option, out_option


def _band(text: str) -> tuple[float, float]:
    from smoothride.errors import ParameterError

    try:
        lo, hi = (float(v) for v in text.split(":"))
    except ValueError:
        raise ParameterError(f"--band = {text!r} must be LOW:HIGH in Hz, e.g. 0.1:30") from None
    return lo, hi


@click.command()
@click.argument("vehicle", required=False, type=click.Path(dir_okay=False))
@click.option("--damper", "damper_names", default=None, help="Only these dampers of the file (a comma list of names).")
@click.option("--band", "band_text", default="0.1:30", show_default=True, help="Frequency band LOW:HIGH [Hz].")
@click.option("--points", default=40, show_default=True, type=click.IntRange(min=2),
              help="Frequencies, spaced evenly in log over the band.")
@click.option("--road-class", default="C", show_default=True, type=click.Choice(list("ABCDEFGH")),
              help="ISO 8608 class of the random road of the nonlinear dampers' estimate.")
@click.option("--speed", default="20 m/s", show_default=True, help="Speed over the random road.")
@click.option("--seed", default=0, show_default=True, type=click.IntRange(min=0), help="Seed of the random road.")
@json_option("the gains")
@out_option("transmissibility.png, transmissibility.json and report.html")
def transmissibility(vehicle, damper_names, band_text, points, road_class, speed, seed, as_json, out_dir) -> None:
    """Gain from road displacement to body acceleration, body jerk, suspension travel and dynamic
    tire load over frequency: exact for linear dampers, by stepped sine and by Welch's H1 on an
    ISO 8608 road for the others.

    Dampers: those of VEHICLE.toml, or by default the thesis's shocks #1-#3 and a passive_linear
    damper equivalent to #3 at the body frequency.
    """
    from smoothride.cars import cars_from_config
    from smoothride.errors import ParameterError
    from smoothride.frequency.transmissibility import (
        RandomRoadTest,
        default_cars,
        default_frequencies,
        transmissibility_document,
    )
    from smoothride.report.transmissibility import write_transmissibility
    from smoothride.units import quantity

    cars = default_cars() if vehicle is None else cars_from_config(vehicle)
    if damper_names:
        wanted = [n.strip() for n in damper_names.split(",") if n.strip()]
        missing = [n for n in wanted if n not in cars]
        if missing:
            raise ParameterError(f"--damper {', '.join(missing)}: no such damper; choose from {', '.join(cars)}")
        cars = {n: cars[n] for n in wanted}
    f = default_frequencies(points, _band(band_text))
    test = RandomRoadTest(road_class=road_class, speed=quantity(speed, "m/s", "--speed"), seed=seed)
    with click.progressbar(length=len(cars), label=f"{len(cars)} dampers, {points} frequencies", file=sys.stderr,
                           item_show_func=lambda name: name or "") as bar:
        doc, _ = transmissibility_document(cars, f, test, progress=lambda name: bar.update(1, name))
    if out_dir:
        write_transmissibility(Path(out_dir), doc)
    if as_json:
        echo_json(doc)
        return
    lines = [f"Transmissibility {f[0]:g}-{f[-1]:g} Hz, peak gains per metre of road:"]
    for name, entry in doc["dampers"].items():
        peaks = ", ".join(f"{k} {max(entry[k]):.4g} {u}" for k, u in doc["units"].items())
        lines.append(f"  {name} ({entry['method'].replace('_', ' ')}): {peaks}")
        if "estimates" in entry:
            lines.append(f"    {entry['estimates']['verdict']}")
    click.echo("\n".join(lines))
