"""``fleetsim report DIR``: draw the figures of a results folder from its stored tables (SPEC §13, §13.1)."""

from __future__ import annotations

import argparse
from pathlib import Path


def register(subparsers: argparse._SubParsersAction) -> None:  # type: ignore[type-arg]
    parser = subparsers.add_parser(
        "report",
        help="draw the figures of a results folder",
        description="Draw the figures of a fleet results folder (the output of `fleetsim run`) into DIR/figures/, "
        "reading only the stored results (runs.parquet, manifest.json): the distribution of T_D and T_spring per "
        "system over the seasons, the time split per vehicle, the energy use, T_D against each swept parameter, "
        "and for factorial sweeps the panels that show where extra chargers, batteries or vehicles stop paying "
        "off. Prints the written files.",
    )
    parser.add_argument("dir", type=Path, metavar="DIR", help="results folder holding runs.parquet")
    parser.add_argument(
        "--format",
        dest="formats",
        nargs="+",
        default=["png"],
        metavar="FMT",
        help="figure file formats matplotlib writes, e.g. png pdf svg (default: png)",
    )
    parser.add_argument("--quiet", action="store_true", help="no progress lines on stderr")
    parser.set_defaults(func=_report)


def _report(args: argparse.Namespace) -> int:
    # Imported here so that `fleetsim --help` and the other commands do not load matplotlib.
    from fleetsim.cli.progress import progress_lines

    say = progress_lines(args.quiet)
    say(f"reading the results in {args.dir} …")
    from fleetsim.report import make_report

    out_dir: Path = args.dir
    written = make_report(out_dir, formats=tuple(args.formats), progress=say)  # a fleet or a sizing folder
    if not written and (out_dir / "configurations.parquet").exists() and not (out_dir / "runs.parquet").exists():
        print(f"{out_dir}: series-hybrid sizing tables without summary.json (not a whole sizing results folder); "
              "nothing drawn")
        return 0
    for path in written:
        print(path)
    return 0
