"""The ``nav-chat`` command line: a thin typer front over :mod:`navchat.api`.

One module per command group, each with a ``register(app)`` function; the
options they share are :mod:`navchat.cli.options`'. This package is the only
place that imports typer. Every command's errors end as one line on stderr and
an exit code (0 ok, 1 no plan exists, 2 bad input, 3 internal error);
tracebacks are shown only when ``NAVCHAT_DEBUG=1``.
"""

from __future__ import annotations

import os
import sys
from typing import Any

import typer

from navchat.cli import bench, evaluate, export, faces, ground, map, nl, plan, render
from navchat.errors import NavChatError

__all__ = ["app", "main"]

app = typer.Typer(
    name="nav-chat",
    help="Task an outdoor robot in plain English; get a verified path plan over OpenStreetMap.",
    no_args_is_help=False,
    add_completion=False,
    pretty_exceptions_enable=False,
)
for module in (plan, faces, render, export, ground, nl, evaluate, map, bench):
    module.register(app)


def _click_families() -> tuple[tuple[type[BaseException], ...], ...]:
    """(usage errors, interruptions, exits) of the click that typer runs on.

    typer 0.15+ vendors click (``typer._click``) with exceptions that are not
    click's, and raises only those; an older typer raises click's own. Only
    the one in use is imported (click itself costs a fresh process 30 ms), so
    that a usage error is always exit 2, never "a bug".
    """
    modules: list[Any] = [typer]
    try:
        import typer._click.exceptions as vendored  # type: ignore[import-not-found,unused-ignore]

        modules.append(vendored)
    except ImportError:
        import click.exceptions

        modules.append(click.exceptions)

    def family(name: str) -> list[type[BaseException]]:
        return [getattr(m, name) for m in modules if isinstance(getattr(m, name, None), type)]

    usage = tuple(family("ClickException"))
    interrupts: tuple[type[BaseException], ...] = (KeyboardInterrupt, *family("Abort"))
    exits = tuple(family("Exit"))
    return usage, interrupts, exits


_USAGE, _ABORT, _EXIT = _click_families()


def _commands() -> set[str]:
    names = {c.name for c in app.registered_commands} | {g.name for g in app.registered_groups}
    return {n for n in names if n}


def _with_command(args: list[str]) -> list[str]:
    """No arguments, or options only (``nav-chat --map porto``), opens the chat."""
    if not args:
        return ["chat"]
    if args[0].startswith("-") and args[0] not in ("--help", "-h"):
        return ["chat", *args]
    return args


def main(argv: list[str] | None = None) -> int:
    """Run the CLI and return (and exit with) its exit code."""
    args = _with_command(list(sys.argv[1:] if argv is None else argv))
    try:
        result = app(args=args, prog_name="nav-chat", standalone_mode=False)
        code = result if isinstance(result, int) else 0
    except NavChatError as err:
        typer.echo(f"nav-chat: error: {err.message}", err=True)
        code = err.exit_code
    except _ABORT:
        typer.echo("nav-chat: interrupted", err=True)
        code = 130
    except _EXIT as ex:
        code = int(getattr(ex, "exit_code", 0) or 0)
    except _USAGE as err:
        if type(err).__name__ == "NoArgsIsHelpError":  # a command group named alone
            typer.echo(str(err.format_message()))  # type: ignore[attr-defined]
            return _finish(2, argv)
        where = f"nav-chat {args[0]} --help" if args[0] in _commands() else "nav-chat --help"
        message = " ".join(str(err.format_message()).split())  # type: ignore[attr-defined]
        typer.echo(f"nav-chat: error: {message} (see '{where}')", err=True)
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
    return _finish(code, argv)


def _finish(code: int, argv: list[str] | None) -> int:
    if argv is None:
        sys.exit(code)
    return code
