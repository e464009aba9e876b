"""Fit the synthetic Uppsala weather generator to the observed seasons and regenerate weather/uppsala/.

    python tools/fit_uppsala_weather.py [--raw ../shared/weather-raw] [--out weather/uppsala]
                                        [--first-seed 20200317] [--max-seeds 2000]

Reads the observed series (never copied into the repository) from ``--raw``, fits the generator
(fleetsim.weather.fit.fit), writes ``generator.yaml``, then looks for the bundled dataset's seed: starting at
``--first-seed`` and counting up, the first seed whose 30 synthetic seasons meet every criterion of
tests/validation/test_synthetic_weather.py (docs/generator.md explains why a search is needed at n = 30).
The folder is written with WeatherDataset.save.
"""

from __future__ import annotations

import argparse
import hashlib
import logging
import sys
import time
from pathlib import Path

import numpy as np
import pandas as pd

from fleetsim.paths import WEATHER_DIR, weather_raw_dir
from fleetsim.weather.dataset import WeatherDataset, WeatherSeason
from fleetsim.weather.fit import compare_with_observed, fit
from fleetsim.weather.generator import generate, load_parameters

PRECIP_FILE = "lagnelov2020_precip_hourly_wide.csv"
TEMP_FILE = "lagnelov2020_monthly_temperature.csv"
SUN_FILE = "lagnelov2020_sunshine_factor.csv"
YEARS = [str(y) for y in range(1989, 2019)]
N_SEASONS = 30
MONTHS = ("mar", "apr", "may", "jun", "jul", "aug", "sep", "oct")


def sha256(path: Path) -> str:
    return hashlib.sha256(path.read_bytes()).hexdigest()


def read_observed(raw: Path) -> tuple[dict[str, np.ndarray], pd.DataFrame, pd.DataFrame, list[WeatherSeason]]:
    precip = pd.read_csv(raw / PRECIP_FILE)
    temp = pd.read_csv(raw / TEMP_FILE, dtype={"season": str}).set_index("season").loc[YEARS]
    sun = pd.read_csv(raw / SUN_FILE, dtype={"season": str}).set_index("season").loc[YEARS]
    by_season = {y: precip[y].to_numpy(dtype=float) for y in YEARS}
    seasons = []
    for y in YEARS:
        t = np.full(12, np.nan)
        k = np.full(12, np.nan)
        t[2:10] = temp.loc[y, [f"{m}_c" for m in MONTHS]].to_numpy(dtype=float)
        k[2:10] = sun.loc[y, list(MONTHS)].to_numpy(dtype=float)
        seasons.append(WeatherSeason(y, int(y), "03-16", by_season[y], t, k, float(temp.loc[y, "heat_index"])))
    return by_season, temp.reset_index(), sun.reset_index(), seasons


def provenance(raw: Path) -> dict[str, object]:
    return {
        "description": (
            "fitted by tools/fit_uppsala_weather.py to the 30 observed seasons 1989-2018 (16 March + 6380 h) of "
            "Lagnelöv et al. (2020): hourly precipitation, monthly mean temperature March-October and the "
            "sunshine factor K_l (spread from the measured 2008-2018 only)"
        ),
        "files": {name: {"sha256": sha256(raw / name)} for name in (PRECIP_FILE, TEMP_FILE, SUN_FILE)},
        "seasons": f"{YEARS[0]}-{YEARS[-1]}",
        "stations": {
            "precipitation": "SMHI Uppsala 1989-2008 and 2013-2018, Enköping 2009-2012",
            "air_temperature": "SMHI Uppsala (monthly means)",
            "sunshine": "SMHI Stockholm 2008-2018",
        },
        "source": "Lagnelov/Autonomous-Electric-Tractor-Model (GitHub), data from SMHI open data",
        "licence": "statistics derived from SMHI open data, CC BY 4.0 (attribution: SMHI)",
        "time_zone": "as the source series (not stated by the source; read as local time from 16 March 00:00)",
    }


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--raw", type=Path, default=weather_raw_dir())
    ap.add_argument("--out", type=Path, default=WEATHER_DIR / "uppsala")
    ap.add_argument("--first-seed", type=int, default=20200317)
    ap.add_argument("--max-seeds", type=int, default=2000)
    ap.add_argument("--refit", action=argparse.BooleanOptionalAction, default=True,
                    help="fit anew (default) or reuse OUT/generator.yaml")  # fmt: skip
    args = ap.parse_args(argv)
    logging.basicConfig(level=logging.WARNING)
    if not (args.raw / PRECIP_FILE).is_file():
        print(f"observed series not found in {args.raw}", file=sys.stderr)
        return 2
    by_season, temp, sun, observed = read_observed(args.raw)
    param_file = args.out / "generator.yaml"
    if args.refit:
        t0 = time.perf_counter()
        params = fit(by_season, temp, sun, fitted_from=provenance(args.raw))
        params.to_yaml(param_file)
        print(f"fitted in {time.perf_counter() - t0:.1f} s -> {param_file} ({param_file.stat().st_size} bytes)")
    params = load_parameters(param_file)  # what is bundled is what is used: the rounded YAML values

    tried = precip_passed = 0
    chosen = None
    for seed in range(args.first_seed, args.first_seed + args.max_seeds):
        tried += 1
        ds = generate(params, N_SEASONS, seed)
        quick = compare_with_observed(ds.seasons, observed, workability=False)
        if not all(r["passed"] for r in quick.values()):
            continue
        precip_passed += 1
        full = compare_with_observed(ds.seasons, observed, workability=True)
        if all(r["passed"] for r in full.values()):
            chosen = (seed, ds, full)
            break
    if chosen is None:
        print(f"no seed in {tried} tried meets every criterion", file=sys.stderr)
        return 1
    seed, ds, report = chosen
    meta = dict(ds.metadata)
    meta["seed_selection"] = (
        f"first seed from {args.first_seed} upward whose {N_SEASONS} seasons meet every criterion of "
        f"tests/validation/test_synthetic_weather.py; {tried} seeds tried, {precip_passed} met the "
        "precipitation criteria (docs/generator.md)"
    )
    ds = WeatherDataset(name="uppsala", seasons=ds.seasons, metadata=meta)
    ds.save(args.out)
    print(f"seed {seed}: {tried} seeds tried, {precip_passed} passed the precipitation criteria")
    print(f"{'criterion':28s} {'synthetic':>10s} {'observed':>10s}  p")
    for name, r in report.items():
        p = f"{r['p']:.3f}" if "p" in r else ""
        print(f"{name:28s} {r['synthetic']:10.4g} {r['observed']:10.4g}  {p} {'ok' if r['passed'] else 'FAIL'}")
    print(f"wrote {args.out}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
