"""``fleetsim weather``: import observed weather, make synthetic seasons, print a dataset's statistics (SPEC §4)."""

from __future__ import annotations

import argparse
import os
import shutil
import sys
import tempfile
from collections.abc import Callable
from pathlib import Path
from typing import TYPE_CHECKING

from fleetsim.cli.progress import Say, progress_lines
from fleetsim.exceptions import ConfigError

if TYPE_CHECKING:  # the commands import the weather layer (numpy, pandas) only when they run
    from fleetsim.weather import WeatherDataset


def register(subparsers: argparse._SubParsersAction) -> None:  # type: ignore[type-arg]
    parser = subparsers.add_parser(
        "weather",
        help="import, generate and summarise weather datasets",
        description="Import observed weather (SMHI open-data CSV, wide tables), generate synthetic seasons, and "
        "print a dataset's precipitation and workability statistics.",
    )
    sub = parser.add_subparsers(dest="weather_command", metavar="WEATHER_COMMAND")
    sub.required = True

    smhi = sub.add_parser(
        "import-smhi",
        help="build a dataset from SMHI open-data CSV files",
        description="Build a weather dataset from SMHI open-data CSV files (corrected-archive downloads): hourly "
        "precipitation (parameter 7), monthly (22) or daily (2) mean temperature, hourly sunshine duration (10). "
        "Hours are converted from UTC to Europe/Stockholm and sliced into seasons labelled by their year.",
    )
    smhi.add_argument("--precipitation", nargs="+", required=True, type=Path, metavar="FILE", help="hourly precipitation files (parameter 7)")
    smhi.add_argument("--temperature", nargs="+", default=[], type=Path, metavar="FILE", help="monthly (22) or daily (2) mean temperature files")
    smhi.add_argument("--sunshine", nargs="+", default=[], type=Path, metavar="FILE", help="hourly sunshine duration files (parameter 10)")
    smhi.add_argument("--sunshine-table", type=Path, metavar="FILE", help="sunshine factors K_l per season (season,mar,…,oct) for months the sunshine files do not give")
    smhi.add_argument("--temperature-table", type=Path, metavar="FILE", help="monthly temperatures per season (season,mar_c,…,heat_index) instead of temperature files")
    smhi.add_argument("--season-start", default="03-16", metavar="MM-DD", help="season start, 00:00 local time (default 03-16)")
    smhi.add_argument("--hours", type=int, default=6380, metavar="N", help="hours per season (default 6380)")
    smhi.add_argument("--fill", choices=["zero"], help="fill missing precipitation hours with 0 mm (counted in metadata.yaml); default: a gap is an error")
    smhi.add_argument(
        "--spread-daily",
        action="store_true",
        help="accept daily precipitation files (parameter 5) as a fallback, each day's amount spread evenly over its 24 hours",
    )
    smhi.add_argument("--drop-quality", nargs="+", choices=["Y", "R"], default=[], metavar="CODE", help="drop rows with these SMHI quality codes (Y, R)")
    smhi.add_argument("--name", help="dataset name (default: the output folder's name)")
    _add_plausibility(smhi)
    _add_out(smhi)
    smhi.set_defaults(func=_import_smhi)

    table = sub.add_parser(
        "import-table",
        help="build a dataset from wide tables (one column per season)",
        description="Build a weather dataset from a wide hourly precipitation table (hour,<season>,…) with monthly "
        "temperature (season,mar_c,…,oct_c,heat_index) and sunshine-factor (season,mar,…,oct) tables.",
    )
    table.add_argument("--precipitation", required=True, type=Path, metavar="FILE")
    table.add_argument("--temperature", required=True, type=Path, metavar="FILE")
    table.add_argument("--sunshine", required=True, type=Path, metavar="FILE")
    table.add_argument("--season-start", default="03-16", metavar="MM-DD", help="date of hour 0 (default 03-16)")
    table.add_argument("--station", action="append", default=[], metavar="TEXT", help="station(s) the tables come from (repeatable)")
    table.add_argument("--source", default="wide weather tables", help="where the tables come from")
    table.add_argument("--licence", default="not stated", help="the data's licence, e.g. 'SMHI open data, CC BY 4.0'")
    table.add_argument("--name", help="dataset name (default: the output folder's name)")
    _add_plausibility(table)
    _add_out(table)
    table.set_defaults(func=_import_table)

    synth = sub.add_parser(
        "synth",
        help="generate synthetic seasons with the weather generator",
        description="Generate N synthetic seasons from the weather generator's fitted parameters, deterministically for a seed.",
    )
    synth.add_argument("--seasons", type=int, required=True, metavar="N")
    synth.add_argument("--seed", type=int, required=True, metavar="S")
    synth.add_argument("--params", type=Path, metavar="FILE", help="generator parameters (default weather/uppsala/generator.yaml)")
    synth.add_argument("--name", help="dataset name (default: the output folder's name)")
    _add_out(synth)
    synth.set_defaults(func=_synth)

    stats = sub.add_parser(
        "stats",
        help="print per-season precipitation and workability statistics",
        description="Print, per season and over all seasons, the precipitation total, wet-hour fraction, longest dry "
        "spell and the fractions of hours workable for tillage and ploughing (season and spring).",
    )
    stats.add_argument("dataset", type=Path, metavar="DIR", help="a weather dataset folder")
    stats.add_argument("--soil", default="clay loam", help="soil of the water balance (default: clay loam)")
    stats.add_argument("--csv", type=Path, metavar="FILE", help="also write the table to this CSV file")
    stats.set_defaults(func=_stats)


def _add_plausibility(parser: argparse.ArgumentParser) -> None:
    parser.add_argument(
        "--accept-implausible", action="store_true",
        help="import a record whose precipitation looks implausible (a season above 3000 mm a year scaled, or wet "
        "hours averaging above 5 mm: often data in 0.1 mm); without it such a record is refused",
    )


def _add_out(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--out", required=True, type=Path, metavar="DIR", help="dataset folder to write (must not exist, or be empty)")
    parser.add_argument("--overwrite", action="store_true", help="replace an existing dataset folder")
    parser.add_argument("--quiet", action="store_true", help="no progress lines on stderr")


def _check_out(out: Path, overwrite: bool) -> None:
    if out.exists() and not out.is_dir():
        raise ConfigError("command line", "--out", str(out), "must be a folder, not a file")
    if out.is_dir() and any(out.iterdir()) and not overwrite:
        raise ConfigError("command line", "--out", str(out), "the folder exists and is not empty (use --overwrite to replace it)")


def write_dataset_atomically(make: Callable[[], WeatherDataset], out: Path, overwrite: bool = False,
                             check: Callable[[WeatherDataset], None] | None = None,
                             say: Say | None = None) -> WeatherDataset:
    """Make a dataset and write it to ``out`` all-or-nothing.

    Everything is read, computed and checked (``check`` may raise) before the disk is touched; the folder is
    written under a temporary sibling name and renamed into place, so an error leaves no ``out`` (and an existing
    ``out`` unchanged).
    """
    say = say or progress_lines(quiet=True)
    _check_out(out, overwrite)
    dataset = make()
    if check is not None:
        say(f"checking {len(dataset.seasons)} season(s) …")
        check(dataset)
    say(f"writing {out} …")
    parent = out.parent if str(out.parent) else Path(".")
    try:
        parent.mkdir(parents=True, exist_ok=True)
        tmp = Path(tempfile.mkdtemp(prefix=f".{out.name}.", suffix=".tmp", dir=parent))
    except OSError as exc:
        raise ConfigError("command line", "--out", str(out), f"cannot write in {parent}: {exc.strerror or exc}") from None
    old = None
    try:
        # mkdtemp makes the folder private (0700); give it the permissions a plain mkdir would
        umask = os.umask(0)
        os.umask(umask)
        os.chmod(tmp, 0o777 & ~umask)
        dataset.save(tmp)
        if out.exists():
            old = Path(tempfile.mkdtemp(prefix=f".{out.name}.", suffix=".old", dir=parent))
            os.rmdir(old)
            out.rename(old)
        tmp.rename(out)
    except BaseException:
        shutil.rmtree(tmp, ignore_errors=True)
        if old is not None and old.exists() and not out.exists():
            old.rename(out)
        raise
    if old is not None:
        shutil.rmtree(old, ignore_errors=True)
    return dataset


def _imported_check(args: argparse.Namespace) -> Callable[[WeatherDataset], None]:
    """An import's plausibility check (an error unless ``--accept-implausible``) and its warnings."""

    def check(dataset: WeatherDataset) -> None:
        from fleetsim.weather import implausible_seasons, short_seasons

        bad = implausible_seasons(dataset.seasons)
        if bad and not args.accept_implausible:
            raise ConfigError(
                args.precipitation if not isinstance(args.precipitation, list) else args.precipitation[0],
                "precipitation", bad[0],
                f"implausible precipitation in {len(bad)} season(s) (are the values in 0.1 mm? divide them by 10); "
                "if the record is right, import it with --accept-implausible",
            )
        for line in bad:
            print(f"fleetsim: warning: implausible precipitation accepted: {line}", file=sys.stderr)
        for line in short_seasons(dataset.seasons):
            print(f"fleetsim: warning: {line}", file=sys.stderr)

    return check


def _summary(dataset: WeatherDataset, out: Path) -> None:
    labels = dataset.labels
    shown = ", ".join(labels) if len(labels) <= 8 else f"{', '.join(labels[:3])}, …, {', '.join(labels[-2:])}"
    hours = sorted({s.n_hours for s in dataset.seasons})
    print(f"wrote {out}: {len(labels)} season(s) ({shown}), {'/'.join(map(str, hours))} h each")


def _import_smhi(args: argparse.Namespace) -> int:
    say = progress_lines(args.quiet)
    files = [*args.precipitation, *args.temperature, *args.sunshine]
    say(f"reading {len(files)} SMHI file(s) ({', '.join(p.name for p in files[:3])}{', …' if len(files) > 3 else ''}) …")
    from fleetsim.weather import import_smhi

    name = args.name or args.out.name

    def make() -> WeatherDataset:
        return import_smhi(
            args.precipitation,
            args.temperature,
            args.sunshine,
            season_start=args.season_start,
            n_hours=args.hours,
            fill=args.fill,
            spread_daily=args.spread_daily,
            drop_quality=args.drop_quality,
            sunshine_table=args.sunshine_table,
            temperature_table=args.temperature_table,
            name=name,
        )

    dataset = write_dataset_atomically(make, args.out, args.overwrite, check=_imported_check(args), say=say)
    _summary(dataset, args.out)
    filled = (dataset.metadata.get("filled_hours") or {}).get("per_season") or {}
    if filled:
        print(f"filled with 0 mm: {sum(filled.values())} hour(s) in {len(filled)} season(s)")
    return 0


def _import_table(args: argparse.Namespace) -> int:
    say = progress_lines(args.quiet)
    say(f"reading {args.precipitation.name}, {args.temperature.name}, {args.sunshine.name} …")
    from fleetsim.weather import import_table

    name = args.name or args.out.name

    def make() -> WeatherDataset:
        return import_table(
            args.precipitation,
            args.temperature,
            args.sunshine,
            season_start=args.season_start,
            name=name,
            stations=args.station,
            source=args.source,
            licence=args.licence,
        )

    dataset = write_dataset_atomically(make, args.out, args.overwrite, check=_imported_check(args), say=say)
    _summary(dataset, args.out)
    return 0


def _synth(args: argparse.Namespace) -> int:
    from fleetsim.weather import BUNDLED_PARAMETER_FILE, generate, load_parameters

    if args.seasons < 1:
        raise ConfigError("command line", "--seasons", args.seasons, "must be at least 1")
    params_path = args.params or BUNDLED_PARAMETER_FILE
    if not Path(params_path).is_file():
        raise ConfigError("command line", "--params", str(params_path), "generator parameter file not found")
    name = args.name or args.out.name
    say = progress_lines(args.quiet)
    say(f"generating {args.seasons} season(s) with seed {args.seed} …")

    def make() -> WeatherDataset:
        from fleetsim.weather import WeatherDataset

        dataset = generate(load_parameters(params_path), args.seasons, args.seed)
        if dataset.name != name:
            dataset = WeatherDataset(name=name, seasons=dataset.seasons, metadata=dataset.metadata)
        return dataset

    dataset = write_dataset_atomically(make, args.out, args.overwrite, say=say)
    _summary(dataset, args.out)
    return 0


def _stats(args: argparse.Namespace) -> int:
    import pandas as pd

    from fleetsim.weather import WeatherDataset, dataset_statistics

    dataset = WeatherDataset.load(args.dataset)
    table = dataset_statistics(dataset, soil=args.soil)
    with pd.option_context("display.width", 200, "display.max_columns", None, "display.max_rows", None):
        print(f"{dataset.name}: {len(dataset.seasons)} season(s), soil {args.soil}")
        print(table.to_string(index=False, float_format=lambda x: f"{x:.3f}"))
    if args.csv is not None:
        args.csv.parent.mkdir(parents=True, exist_ok=True)
        tmp = args.csv.with_name(f".{args.csv.name}.tmp")
        table.to_csv(tmp, index=False)
        tmp.replace(args.csv)
        print(f"wrote {args.csv}")
    return 0
