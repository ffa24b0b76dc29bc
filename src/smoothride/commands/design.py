"""``smoothride design``: an inertial-valve damper by the thesis's procedure."""

from __future__ import annotations

from pathlib import Path

import click

from smoothride.commands._options import SEED, UNITS, echo_json, json_option, out_option
from smoothride.design.equations import MAX_DAMPING_RATIO
from smoothride.design.laws import LAWS
from smoothride.units import quantity


@click.command()
@click.argument("vehicle", required=False, type=click.Path(dir_okay=False))
@click.option("--reference", type=click.Path(dir_okay=False), default=None,
              help="TOML with the conventional damper to match (default: the thesis's shock #3, R = 0.5).")
@click.option("--step", "step", default="1 in", show_default=True, help="Design step s_t that fully opens the valve.")
@click.option("--amplitude", default="1 in", show_default=True, help="Input amplitude d of eq. 2.13.")
@click.option("--travel", default=None,
              help="Physically possible valve travel r_max (default: the A2/omega_n^2 needed).")
@click.option("--valve-mass", default=None, help="Valve mass M (default: the thesis's 0.000237 lbf*s^2/in).")
@click.option("--valve-spring", default=None, help="Valve spring rate K instead of the mass.")
@click.option("--area-ratio", default=2.5, show_default=True, type=click.FloatRange(min=0.0, min_open=True),
              help="Av_max / Ac (Figure 9).")
@click.option("--damping-ratio", default=0.25, show_default=True, type=click.FloatRange(0.0, MAX_DAMPING_RATIO),
              help="Valve damping ratio zeta.")
@click.option("--law", type=click.Choice(LAWS), default="eq2.14", show_default=True,
              help="Valve frequency from eq. 2.14 or from its refit to the full-simulation thesis study.")
@click.option("--law-file", type=click.Path(exists=True, dir_okay=False), default=None,
              help="Coefficients of a fitted law (JSON from the thesis study) for --law fitted.")
@click.option("--optimize", is_flag=True,
              help="Also optimise omega_n, Av_max/Ac, Ac (and r_max with --travel) by full simulation.")
@click.option("--seed", default=0, show_default=True, type=SEED, help="Seed of the optimiser (a whole number >= 0).")
@UNITS
@json_option("the design")
@out_option("report.html (self-contained), design.toml, design.json and PNG figures")
def design(vehicle, reference, step, amplitude, travel, valve_mass, valve_spring, area_ratio, damping_ratio,
           law, law_file, optimize, seed, units, as_json, out_dir) -> None:
    """Design an inertial-valve damper by the thesis's procedure (eqs. 2.13-2.18).

    With no arguments: the thesis's medium car against its conventional shock #3; prints the
    design sheet (every parameter, its unit and the equation it came from) and a comparison
    with shocks #2 and #3 on the design step, the lab ramp and two sines.
    """
    from smoothride.designer.job import design_study
    from smoothride.report.design import design_json, design_text, write_report

    study = design_study(
        vehicle, reference, law=law, law_file=law_file, optimize=optimize, seed=seed,
        design_step=quantity(step, "m", "--step"),
        amplitude=quantity(amplitude, "m", "--amplitude"),
        area_ratio=area_ratio,
        travel=None if travel is None else quantity(travel, "m", "--travel"),
        valve_mass=None if valve_mass is None else quantity(valve_mass, "kg", "--valve-mass"),
        valve_spring_rate=None if valve_spring is None else quantity(valve_spring, "N/m", "--valve-spring"),
        damping_ratio=damping_ratio,
    )
    if out_dir:
        write_report(Path(out_dir), study, units)
    if as_json:
        echo_json(design_json(study, units))
        return
    click.echo(design_text(study, units))
    click.echo(f"\nreport: {Path(out_dir) / 'report.html'}" if out_dir else "")
