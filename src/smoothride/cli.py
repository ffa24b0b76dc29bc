"""Command-line interface: a thin layer over the library.

Each command parses its options, calls one library function and prints or writes what it returns.
Library errors print one line, ``ErrorType: message``, the parameters they name shown as the command's
flags, and exit with status 2; no traceback.
"""

from __future__ import annotations

import sys
import warnings

import click

from smoothride.commands._options import flags
from smoothride.commands.analyze import analyze
from smoothride.commands.benchmark import benchmark
from smoothride.commands.compare import compare
from smoothride.commands.design import design
from smoothride.commands.explore import explore
from smoothride.commands.identify import identify
from smoothride.commands.reproduce import reproduce
from smoothride.commands.simulate import simulate
from smoothride.commands.sweep import sweep
from smoothride.commands.thesis_study import thesis_study
from smoothride.commands.transmissibility import transmissibility
from smoothride.errors import SmoothrideError


@click.group(context_settings={"help_option_names": ["-h", "--help"]})
@click.version_option(package_name="smoothride")
def cli() -> None:
    """smoothride: design and simulate jerk-reducing shock absorbers."""


for _command in (simulate, design, reproduce, sweep, analyze, compare, thesis_study, explore, transmissibility,
                 identify, benchmark):
    cli.add_command(_command)


def _one_line_warning(message, category, filename, lineno, file=None, line=None) -> None:
    click.echo(f"{category.__name__}: {message}", err=True)


def main(argv: list[str] | None = None) -> None:
    """Console entry point: errors as one line (``ErrorType: message`` or ``Error: ...``, status 2), the
    parameters a library error names shown as the command's flags
    (:func:`smoothride.commands._options.flags`), warnings as one line each on stderr, no traceback.

    Parameters
    ----------
    argv : list of str or None
        The arguments (default: the command line's).
    """
    warnings.showwarning = _one_line_warning
    try:
        cli(args=argv, prog_name="smoothride", standalone_mode=False)
    except click.ClickException as exc:
        click.echo(f"Error: {exc.format_message()}", err=True)
        sys.exit(exc.exit_code)
    except SmoothrideError as exc:  # the group takes no option but --help and --version: args[0] is the command
        args = sys.argv[1:] if argv is None else argv
        names = flags(cli.commands.get(args[0]) if args else None)
        click.echo(f"{type(exc).__name__}: {exc.named(names)}", err=True)
        sys.exit(2)
    except (click.exceptions.Abort, KeyboardInterrupt):
        click.echo("Interrupted.", err=True)
        sys.exit(130)


if __name__ == "__main__":
    main()
