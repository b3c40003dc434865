"""The ``cohesive`` command line.

Each subcommand lives in its own module of this package and exposes
``add_parser(subparsers)`` (builds its parser, sets ``func``) and ``run(args) -> int``;
:data:`SUBCOMMANDS` lists them.  Exit codes (:data:`EXIT_CODES`): 0 ok, 2 bad input
(argparse's own code for a bad flag), 3 at least one integration failed.
"""
from __future__ import annotations

import argparse
import importlib
import sys

from cohesive import __version__
from cohesive.physics.validation import InputError

EXIT_OK, EXIT_BAD_INPUT, EXIT_FAILED = 0, 2, 3
EXIT_CODES = {EXIT_OK: "ok", EXIT_BAD_INPUT: "bad input (the message names the flag, row or column)",
              EXIT_FAILED: "an integration failed (status < 0; the result still written, with its status)"}
#: subcommand modules of this package, in the order of ``cohesive --help``
SUBCOMMANDS = ("collide", "scene")


def exit_codes_text() -> str:
    """The exit codes as help text."""
    return "exit codes: " + "; ".join(f"{k} {v}" for k, v in EXIT_CODES.items())


def parser() -> argparse.ArgumentParser:
    """The full ``cohesive`` parser with every subcommand."""
    p = argparse.ArgumentParser(prog="cohesive", description="Cohesive impulse of adhesive particle collisions.",
                                epilog=exit_codes_text())
    p.add_argument("--version", action="version", version=f"cohesive {__version__}")
    sub = p.add_subparsers(dest="command", required=True, metavar="COMMAND")
    for name in SUBCOMMANDS:
        importlib.import_module(f"cohesive.cli.{name}").add_parser(sub)
    return p


def main(argv: list[str] | None = None) -> int:
    """Entry point of the ``cohesive`` command; returns the exit code."""
    args = parser().parse_args(argv)
    try:
        return args.func(args)
    except InputError as err:
        print(f"cohesive: error: {err}", file=sys.stderr)
        return EXIT_BAD_INPUT
