"""``smoothride sweep``: parameter studies, chunk by chunk, resumable."""

from __future__ import annotations

import sys
from pathlib import Path

import click


def _seconds(ctx, param, value):
    """--connect-timeout: a finite number of seconds > 0 (click's FloatRange lets nan through)."""
    import math

    if not (math.isfinite(value) and value > 0):
        raise click.BadParameter(f"{value} must be a finite number of seconds > 0", ctx, param)
    return value


@click.command()
@click.argument("target", type=click.Path())
@click.option("--out", "out_dir", type=click.Path(file_okay=False), default=None,
              help="Results folder (manifest.json and chunks/*.parquet). Default: the study file's name.")
@click.option("--status", "show_status", is_flag=True,
              help="TARGET is a results folder: verify it, report its progress and units.")
@click.option("--scheduler", default=None, help="Run on a Dask cluster, e.g. tcp://HOST:8786.")
@click.option("--workers", default=None, type=click.IntRange(min=1),
              help="Start a local Dask cluster of N (>= 1) worker processes.")
@click.option("--connect-timeout", default=10.0, show_default=True, type=float, callback=_seconds,
              help="Seconds to wait for the --scheduler to answer.")
def sweep(target, out_dir, show_status, scheduler, workers, connect_timeout) -> None:
    """Run the parameter study TARGET (a TOML file) chunk by chunk into Parquet files.

    Interrupted runs (Ctrl-C, a killed process, a lost Dask worker) resume with the same
    command: every chunk is verified against the manifest, and only missing or damaged ones are
    computed. Results: smoothride.studies.read_results(OUT) (verified), or the files
    OUT/chunks/chunk-[0-9][0-9][0-9][0-9][0-9][0-9].parquet with pandas or DuckDB.
    """
    import time

    from smoothride import parallel
    from smoothride.studies import engine, lock
    from smoothride.studies.spec import load_study

    if show_status:
        st = engine.status(Path(target))
        click.echo(engine.status_line(st))
        click.echo(engine.units_line(st))
        return
    study = load_study(target)
    out = Path(out_dir) if out_dir else Path(Path(target).stem)
    executor = parallel.executor(scheduler, workers, connect_timeout)  # checks the options, starts nothing
    with lock.locked(out):
        todo, chunks = engine.cases_to_run(study, out)
        if not chunks:
            click.echo(f"nothing to run: {engine.status_line(engine.status(out))}")
            return
        start = time.perf_counter()
        try:
            executor.start()  # connects (within --connect-timeout) or starts the local cluster
            with click.progressbar(length=todo, label=f"{study.n_cases} cases, {chunks} chunks to run",
                                   file=sys.stderr, show_eta=True) as bar:
                engine.run(study, out, executor, lambda index, n: bar.update(n, index))
        except KeyboardInterrupt:
            line = engine.status_line(engine.status(out))
            click.echo(f"interrupted: {line}; run the same command to resume", err=True)
            sys.exit(130)
        finally:
            executor.close()
    st = engine.status(out)
    click.echo(f"{st['cases_done']} cases in {out} ({st['cases_not_ok']} not ok), "
               f"{todo / max(time.perf_counter() - start, 1e-9):.0f} cases/s this run")
