"""The ``hhpso`` click group: command registration and one-line error handling."""

from __future__ import annotations

import importlib
import json
import os
import sys

import click

from .signals import Interrupted, handle_signals

#: One module per command: <name>.py in this package defines ``command`` (a click command or group).
#: Register a new command by adding its module name here, one line each.
COMMANDS = [
    "scenario",
    "evaluate",
    "plan",
    "export",
    "bench",
    "simulate",
    "fly",
    "sim",
    "mission",
    "view",
]


def _one_line(text: str) -> str:
    return " ".join(str(text).split())


def _describe(exc: BaseException) -> str:
    if isinstance(exc, OSError) and exc.strerror:
        name = exc.filename if exc.filename is not None else ""
        return f"{exc.strerror}: {name}" if name else exc.strerror
    if isinstance(exc, json.JSONDecodeError):
        return f"malformed JSON: {exc}"
    return str(exc) or type(exc).__name__


class HhpsoGroup(click.Group):
    """A click group whose errors are one line on stderr: exit 2 for usage errors and bad
    input (ValueError, OSError, JSON errors), 130 for SIGINT and 143 for SIGTERM (temporary
    files removed), exit 1 for an internal error (set HHPSO_DEBUG=1 to see its traceback)."""

    def main(self, args=None, prog_name=None, complete_var=None, standalone_mode=True,
             **extra):
        if not standalone_mode:
            return super().main(args, prog_name, complete_var, standalone_mode, **extra)
        try:
            # SIGINT and SIGTERM: temporary files removed, one line, exit 130 / 143.
            with handle_signals():
                rv = super().main(args, prog_name, complete_var, standalone_mode=False, **extra)
        except Interrupted as exc:
            click.echo(f"Error: {exc}", err=True)
            sys.exit(exc.exit_code)
        except KeyboardInterrupt:  # outside the handler's reach (another thread's code)
            click.echo("Error: interrupted by SIGINT", err=True)
            sys.exit(130)
        except click.exceptions.Abort as exc:
            if isinstance(exc.__cause__, KeyboardInterrupt):
                click.echo("Error: interrupted by SIGINT", err=True)
                sys.exit(130)
            click.echo("Aborted!", err=True)
            sys.exit(1)
        except click.UsageError as exc:
            hint = ""
            if exc.ctx is not None:
                hint = f" (try '{exc.ctx.command_path} --help')"
            click.echo(f"Error: {_one_line(exc.format_message())}{hint}", err=True)
            sys.exit(exc.exit_code)
        except click.ClickException as exc:
            click.echo(f"Error: {_one_line(exc.format_message())}", err=True)
            sys.exit(exc.exit_code)
        except BrokenPipeError:
            sys.stderr.close()
            sys.exit(1)
        except (ValueError, OSError) as exc:
            click.echo(f"Error: {_one_line(_describe(exc))}", err=True)
            sys.exit(2)
        except Exception as exc:  # noqa: BLE001 - the CLI never shows a traceback
            if os.environ.get("HHPSO_DEBUG"):
                raise
            click.echo(f"Error: internal error: {type(exc).__name__}: {_one_line(str(exc))} "
                       "(set HHPSO_DEBUG=1 for a traceback)", err=True)
            sys.exit(1)
        sys.exit(rv if isinstance(rv, int) else 0)


@click.group(cls=HhpsoGroup, context_settings={"help_option_names": ["-h", "--help"]})
@click.version_option(package_name="hhpso", prog_name="hhpso")
def cli() -> None:
    """hhpso: quadcopter path planning with HHPSO (Drones 2024, 8(6), 221).

    Scenarios are the built-in names 1..4 (scenario1..scenario4) or a scenario JSON file.

    \b
    Examples:
      hhpso scenario list
      hhpso scenario show 4
      hhpso evaluate 4 path.json
    """


for _name in COMMANDS:
    cli.add_command(importlib.import_module(f".{_name}", __package__).command)
