"""``smoothride explore``: the explorer in the browser (the optional extra ``smoothride[explore]``)."""

from __future__ import annotations

import importlib.util

import click


@click.command()
@click.argument("vehicle", required=False, type=click.Path(dir_okay=False))
@click.option("--port", default=8050, show_default=True, type=click.IntRange(1, 65535), help="TCP port of the server.")
@click.option("--host", default="127.0.0.1", show_default=True,
              help="Address to listen on; anything but 127.0.0.1 makes the explorer reachable from the network.")
@click.option("--no-browser", is_flag=True, help="Do not open the page in the browser.")
@click.option("--benchmark", "benchmark", default=None, type=click.Path(dir_okay=False), metavar="PATH",
              help="A benchmark.json of `smoothride benchmark --out DIR` (or its --json output) whose Pareto "
                   "fronts the Concepts view shows; without it, open one in the page or compute a quick one there.")
def explore(vehicle, port, host, no_browser, benchmark) -> None:
    """Design a valve by hand in the browser and see the body's jerk change as you move a control.

    VEHICLE.toml gives the vehicle and the conventional damper to match (as for ``smoothride design``);
    without it, the thesis's medium car against shock #3. Needs ``pip install "smoothride[explore]"``.
    The Concepts view shows the damper-concepts benchmark's fronts (--benchmark PATH, or one opened or
    computed in the page); picking a point re-simulates that tuned damper.
    """
    if importlib.util.find_spec("panel") is None:
        raise click.ClickException('smoothride explore needs its optional extra: pip install "smoothride[explore]"')
    from smoothride.explore.app import serve
    from smoothride.explore.design_state import Workbench

    serve(Workbench.load(vehicle, benchmark), port=port, host=host, open_browser=not no_browser)
