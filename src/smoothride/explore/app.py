"""Serve the explorer: one Bokeh server (through Panel) on localhost, every resource from that server.

``serve(bench)`` blocks until interrupted; ``start(bench, port)`` runs the server in a thread (the tests
and the benchmark use it).  The page's JavaScript and CSS come from the local server (Bokeh resources
``"server"``), never from a CDN; the server writes no file.
"""

from __future__ import annotations

import ipaddress
import logging
import socket
import sys

from smoothride.explore.common import one_line
from smoothride.explore.design_state import Workbench

#: hosts that only this machine can reach
LOOPBACK = ("127.0.0.1", "localhost", "::1")


def is_loopback(host: str) -> bool:
    """Whether ``host`` is reachable from this machine only.

    Parameters
    ----------
    host : str
        An address or ``localhost``.

    Returns
    -------
    bool
        ``True`` for 127.0.0.0/8, ``::1`` and ``localhost``.
    """
    if host in LOOPBACK:
        return True
    try:
        return ipaddress.ip_address(host).is_loopback
    except ValueError:
        return False


def _local_resources() -> None:
    """Make Bokeh and Panel serve their JS and CSS from this server (no CDN), and log callback errors as
    one line instead of showing a traceback."""
    import panel as pn
    from bokeh.settings import settings

    settings.resources.set_value("server")
    pn.config.inline = False  # type: ignore[misc]  # a property to mypy; Panel's config __setattr__ sets it
    pn.config.notifications = False
    log = logging.getLogger("smoothride.explore")

    def one_line_handler(exc: BaseException) -> None:
        log.error(one_line(exc))

    pn.config.exception_handler = one_line_handler


def warm_up(bench: Workbench) -> None:
    """Compile (or load from the cache) the kernel and import what the callbacks need before the first page,
    so the first change is fast.

    Parameters
    ----------
    bench : Workbench
        The vehicle whose cars are run once, briefly.
    """
    import matplotlib.figure  # noqa: F401 - imported here, not in a callback: see below
    import scipy.optimize  # noqa: F401

    import smoothride.benchmark.run
    import smoothride.comfort.ride
    import smoothride.designer.optimize
    import smoothride.report.text  # noqa: F401
    from smoothride.explore.design_state import DesignChoice
    from smoothride.explore.response_state import ride
    from smoothride.roads import Step

    # What the callbacks import lazily is imported now, in one thread: CPython 3.11 can fail with
    # "AST constructor recursion depth mismatch" when two threads compile modules at once.
    design, _ = bench.design(DesignChoice())
    ride(bench.cars(design), Step(0.01), 0.05)


def _page(bench: Workbench):
    from smoothride.explore.views import Explorer

    return Explorer(bench).view()


def _origins(host: str, port: int) -> list[str]:
    if is_loopback(host):
        return [f"127.0.0.1:{port}", f"localhost:{port}"]
    return ["*"]


def start(bench: Workbench, port: int = 8050, host: str = "127.0.0.1", show: bool = False, threaded: bool = True):
    """Start the explorer's server.

    Parameters
    ----------
    bench : Workbench
        The vehicle and the reference cars.
    port : int
        TCP port.
    host : str
        Address to listen on (``127.0.0.1``: this machine only).
    show : bool
        Open the page in the default browser.
    threaded : bool
        Run the server in a thread and return it (``stop()`` ends it); ``False`` blocks until interrupted.

    Returns
    -------
    object
        Panel's server thread (``threaded=True``) or server.
    """
    import panel as pn

    _local_resources()
    return pn.serve({"/": lambda: _page(bench)}, port=port, address=host, websocket_origin=_origins(host, port),
                    show=show, start=True, threaded=threaded, title="smoothride explore", verbose=False,
                    autoreload=False)


def port_is_free(host: str, port: int) -> bool:
    """Whether ``port`` can be bound on ``host``.

    Parameters
    ----------
    host : str
        The address.
    port : int
        The TCP port.

    Returns
    -------
    bool
        ``True`` when nothing listens there.
    """
    family = socket.AF_INET6 if ":" in host else socket.AF_INET
    with socket.socket(family, socket.SOCK_STREAM) as s:
        try:
            s.bind((host, port))
        except OSError:
            return False
    return True


def serve(bench: Workbench, port: int = 8050, host: str = "127.0.0.1", open_browser: bool = True) -> None:
    """Serve the explorer until interrupted (``smoothride explore``).

    Parameters
    ----------
    bench : Workbench
        The vehicle and the reference cars.
    port : int
        TCP port.
    host : str
        Address to listen on; anything but loopback is announced on stderr as reachable from the network.
    open_browser : bool
        Open the page in the default browser.
    """
    from smoothride.errors import ParameterError

    if not port_is_free(host, port):
        raise ParameterError(f"--port = {port}: the port is in use on {host}; choose another (--port 8051)")
    if not is_loopback(host):
        print(f"Warning: smoothride explore listens on {host}:{port}: it is reachable from the network, "
              "without authentication", file=sys.stderr)
    print("smoothride explore: compiling the kernel (cached after the first run) ...", file=sys.stderr)
    warm_up(bench)
    shown = f"[{host}]" if ":" in host else host
    print(f"smoothride explore: http://{shown}:{port}/  (Ctrl+C to stop)", file=sys.stderr)
    start(bench, port, host, show=open_browser, threaded=False)
