"""The ``nav-chat`` command line: a thin typer front over :mod:`navchat.api`.

Every command's errors end as one line on stderr and an exit code (0 ok,
1 no plan exists, 2 bad input, 3 internal error); tracebacks are shown only
when ``NAVCHAT_DEBUG=1``.
"""

from __future__ import annotations

import os
import sys

import click
import typer

from navchat import cli_export, cli_faces, cli_ground, cli_map, cli_nl, cli_plan
from navchat.errors import NavChatError

__all__ = ["app", "main"]

app = typer.Typer(
    name="nav-chat",
    help="Task an outdoor robot in plain English; get a verified path plan over OpenStreetMap.",
    no_args_is_help=False,
    add_completion=False,
    pretty_exceptions_enable=False,
)
for module in (cli_faces, cli_export, cli_plan, cli_ground, cli_nl, cli_map):
    module.register(app)


def main(argv: list[str] | None = None) -> int:
    """Run the CLI and return (and exit with) its exit code."""
    args = sys.argv[1:] if argv is None else argv
    if not args:  # DESIGN.md: no arguments opens the chat on the default map
        args = ["chat"]
    try:
        result = app(args=args, prog_name="nav-chat", standalone_mode=False)
        code = result if isinstance(result, int) else 0
    except NavChatError as err:
        typer.echo(f"nav-chat: error: {err.message}", err=True)
        code = err.exit_code
    except click.exceptions.Abort:
        typer.echo("nav-chat: aborted", err=True)
        code = 130
    except click.exceptions.Exit as ex:
        code = ex.exit_code
    except click.ClickException as err:
        typer.echo(f"nav-chat: error: {err.format_message()}", err=True)
        code = 2
    except Exception as err:
        if os.environ.get("NAVCHAT_DEBUG") == "1":
            raise
        typer.echo(
            f"nav-chat: internal error: {type(err).__name__}: {err} "
            "(a bug; rerun with NAVCHAT_DEBUG=1 for details and report it)",
            err=True,
        )
        code = 3
    if argv is None:
        sys.exit(code)
    return code
