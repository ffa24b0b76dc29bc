"""Options and helpers shared by the commands."""

from __future__ import annotations

import json

import click

from smoothride.outputs import output_file_problem, output_folder_problem
from smoothride.report.text import strict


def echo_json(doc: dict) -> None:
    """Print ``doc`` as strict JSON: non-finite numbers become null."""
    click.echo(json.dumps(strict(doc), indent=2, allow_nan=False))


def flags(command: click.Command | None) -> dict[str, str]:
    """The flags of ``command`` under the names the library gives what they set, for its errors
    (:meth:`smoothride.errors.SmoothrideError.named`): each option's Python name (``fit_names`` for
    ``--fit``, ``shocks`` for ``--shock``) and its flag's own name (``out`` for ``--out``,
    ``memory_limit`` for ``--memory-limit``).

    Parameters
    ----------
    command : click.Command or None
        The command run; ``None``: none (no names).

    Returns
    -------
    dict of str to str
        Name -> flag.
    """
    out = {}
    for param in getattr(command, "params", ()):
        if isinstance(param, click.Option):
            flag = param.opts[0]
            out[flag.lstrip("-").replace("-", "_")] = flag
            if param.name:
                out[param.name] = flag
    return out


def json_option(what: str):
    return click.option("--json", "as_json", is_flag=True, help=f"Print {what} as a JSON object (see README).")


def out_option(what: str, default=None):
    return click.option("--out", "out_dir", type=OutputFolder(), default=default,
                        show_default=default is not None, help=f"Write {what} here.")


MEMORY = click.option("--memory-limit", default=None,
                       help="Refuse runs needing more memory than this, e.g. '2 GiB' [default: half of what is free].")
UNITS = click.option("--units", type=click.Choice(["si", "ips"]), default="si", show_default=True,
                      help="Units of what is printed (ips: inch-pound-second, as the thesis).")


class OutputFile(click.ParamType):
    """A file the command will write, checked when the options are parsed (before any work)."""

    name = "file"

    def __init__(self, suffixes: tuple[str, ...] | None = None) -> None:
        self.suffixes = suffixes

    def convert(self, value, param, ctx):
        problem = output_file_problem(value, self.suffixes)
        if problem:
            self.fail(problem, param, ctx)
        return str(value)


class OutputFolder(click.ParamType):
    """A folder the command will write into, created and checked when the options are parsed."""

    name = "folder"

    def convert(self, value, param, ctx):
        problem = output_folder_problem(value)
        if problem:
            self.fail(problem, param, ctx)
        return str(value)


#: a seed: a whole number >= 0
SEED = click.IntRange(min=0)
