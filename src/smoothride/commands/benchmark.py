"""``smoothride benchmark``: every damper concept tuned at its best, side by side, and the verdict."""

from __future__ import annotations

from pathlib import Path

import click

from smoothride.commands._options import echo_json, json_option, out_option


@click.command()
@click.argument("car", required=False)
@click.option("--quick", is_flag=True,
              help="Every concept on fewer roads (ISO 8608 C at 80 km/h, the edge, the pothole), seeds and "
                   "tuning points: about a minute on 2 cores.")
@click.option("--seeds", type=click.IntRange(min=1), default=None,
              help="Seeds of every random road [default: 5, or 2 with --quick].")
@click.option("--workers", type=click.IntRange(min=1), default=None,
              help="Tune the concepts on a local Dask cluster of this many worker processes.")
@click.option("--scheduler", default=None, help="Tune the concepts on this Dask scheduler (tcp://HOST:PORT).")
@click.option("--only", default=None, metavar="KEY[,KEY]",
              help="Only these road cases: iso8608:A@30km/h ... iso8608:E@130km/h (classes A-E at 30, 80, "
                   "130 km/h), edge@32km/h, pothole@32km/h, washboard@48km/h (--quick has iso8608:C@80km/h, "
                   "edge@32km/h and pothole@32km/h).")
@json_option("the benchmark")
@out_option("report.html, benchmark.json and the figures")
def benchmark(car, quick, seeds, workers, scheduler, only, as_json, out_dir) -> None:
    """Tune every damper concept on its own parameters for CAR and judge the thesis's claim.

    CAR: a car TOML file (its [vehicle] and, as the reference, its first damper), "thesis" (the
    thesis's medium car, reference shock #3; the default) or "modern" (the shipped modern car,
    MATLAB's active-suspension example, reference 1,000 N s/m).
    """
    from smoothride.benchmark import (
        benchmark_car,
        full_settings,
        json_document,
        only_roads,
        quick_settings,
        run_benchmark,
    )
    from smoothride.parallel import executor

    vehicle, name = benchmark_car(car)
    settings = quick_settings(seeds or 2) if quick else full_settings(seeds or 5)
    if only is not None:
        settings = only_roads(settings, only.split(","))
    pool = executor(scheduler, workers) if (scheduler or workers) else None
    try:
        doc = run_benchmark(vehicle, settings, name, executor=pool,
                            progress=lambda line: click.echo(line, err=True))
    finally:
        if pool is not None:
            pool.close()
    if out_dir:
        from smoothride.report.benchmark import transmissibility_figure, write_benchmark

        page = write_benchmark(Path(out_dir), doc, transmissibility_figure(vehicle, doc))
        click.echo(f"wrote {page}", err=True)
    if as_json:
        echo_json(json_document(doc))
        return
    click.echo(doc["verdict"]["text"])
    click.echo(f"({settings.label}: {len(settings.roads)} road cases, {doc['timing']['total_s']:.0f} s)", err=True)
