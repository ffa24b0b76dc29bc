"""``smoothride reproduce``: the thesis's results in one report."""

from __future__ import annotations

import sys
from pathlib import Path

import click

from smoothride.commands._options import out_option


@click.command()
@out_option("index.html, the PNGs, the CSVs and summary.json", default="reproduction")
@click.option("--only", default=None, help="Comma list of sections (fig5_6, fig7_8, fig9, fig10, fig28, fig30_31, "
              "table1_2, table4, fig13_14, eq2_14, chapter1, appendixA, appendixB).")
@click.option("--quick", is_flag=True, help="Coarser sweeps (for tests and a first look).")
@click.option("--study", "study_dir", type=click.Path(file_okay=False), default="thesis_study", show_default=True,
              help="Results of `smoothride thesis-study --out DIR`; linked when present.")
def reproduce(out_dir, only, quick, study_dir) -> None:
    """Reproduce the thesis's results in one self-contained HTML report.

    Writes OUT/index.html (figures embedded, opens offline), a PNG per figure, a CSV per
    table and summary.json (per section: the claim, the verdict, findings and numbers).
    """
    from smoothride.reproduce.report import reproduce as run
    from smoothride.reproduce.report import select

    keys = select(only)
    with click.progressbar(length=len(keys), label="reproducing", file=sys.stderr,
                           item_show_func=lambda k: k or "") as bar:
        summary = run(Path(out_dir), keys, quick=quick, progress=lambda key: bar.update(1, key), study=Path(study_dir))
    for key, entry in summary["sections"].items():
        click.echo(f"{key:10s} {entry['verdict']}")
    click.echo(f"report: {Path(out_dir) / 'index.html'}")
