"""The ``fleetsim`` command: a thin shell over the public functions of fleetsim.batch, fleetsim.report,
fleetsim.weather and fleetsim.bench. Each sub-command lives in its own module with a ``register(subparsers)``."""

from __future__ import annotations

import argparse
import logging
import sys
from collections.abc import Sequence

from fleetsim._version import __version__
from fleetsim.cli import bench, report, run, weather
from fleetsim.exceptions import FleetsimError

#: Sub-command modules, each exposing ``register(subparsers)``, in the order ``fleetsim --help`` lists them.
_COMMAND_MODULES = (run, weather, report, bench)


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="fleetsim",
        description=(
            "Discrete-event simulation of autonomous electric and hybrid tractor fleets: "
            "field work, charging logistics (conductive charging, battery exchange), "
            "diesel references and soil workability from hourly weather."
        ),
    )
    parser.add_argument("--version", action="version", version=f"fleetsim {__version__}")
    parser.add_argument("-v", "--verbose", action="store_true", help="log diagnostics to stderr")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    sub.required = True
    for module in _COMMAND_MODULES:
        module.register(sub)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    logging.basicConfig(level=logging.INFO if args.verbose else logging.WARNING, format="%(levelname)s %(name)s: %(message)s")
    try:
        return int(args.func(args) or 0)
    except FleetsimError as exc:
        print(f"fleetsim: error: {exc}", file=sys.stderr)
        return 2
    except OSError as exc:  # a file or folder the command could not read or write
        where = exc.filename or ""
        print(f"fleetsim: error: {where}{': ' if where else ''}{exc.strerror or exc}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:  # outside a batch run (which stops gracefully on its own)
        print("fleetsim: interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
