"""``smoothride thesis-study``: the thesis's design study of eq. 2.14, redone by full simulation."""

from __future__ import annotations

import sys
from pathlib import Path

import click

from smoothride.commands._options import out_option


@click.command("thesis-study")
@click.option("--n", "n_combinations", default=None, type=click.IntRange(min=2),
              help="Combinations to run [default: the study file's 669].")
@click.option("--xtol", default=1.0, show_default=True, type=click.FloatRange(min=0.0, min_open=True),
              help="Bracket width of the golden-section search for the best frequency [rad/s].")
@click.option("--sobol", "sobol_base", default=0, show_default=True, type=click.IntRange(min=0),
              help="Base sample of the Sobol indices, a power of 2 (0: skip them).")
@out_option("results.parquet, report.json and fitted_law.json", default="thesis_study")
def thesis_study(n_combinations, xtol, sobol_base, out_dir) -> None:
    """Redo the thesis's design study: the best valve frequency of each sampled car by full simulation,
    eq. 2.14's jerk penalty, refits of the law (and Sobol indices).

    Prints a short summary; the full report goes to OUT (report.json, results.parquet,
    fitted_law.json), which `smoothride reproduce --study OUT` and `smoothride design --law
    fitted --law-file OUT/fitted_law.json` read.
    """
    from smoothride.thesis.analysis import STAGES, check_sobol_base, run_and_write, summary_lines

    check_sobol_base(sobol_base)
    with click.progressbar(length=len(STAGES), label="thesis design study", file=sys.stderr,
                           item_show_func=lambda stage: stage or "") as bar:
        report, _ = run_and_write(n_combinations, xtol, sobol_base, Path(out_dir), progress=lambda s: bar.update(1, s))
    for line in summary_lines(report):
        click.echo(line)
    click.echo(f"report: {Path(out_dir) / 'report.json'}")
