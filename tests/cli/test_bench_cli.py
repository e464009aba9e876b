"""`fleetsim bench` prints its figures under the stable names of SPEC §13.1 (no timing is asserted)."""

from __future__ import annotations

import json

from fleetsim.cli import main


def test_bench_base_case_writes_stable_names(tmp_path, capsys):
    out = tmp_path / "bench.json"
    assert main(["bench", "--only", "base", "--seasons", "1", "--quiet", "--json", str(out)]) == 0
    printed = capsys.readouterr().out
    fig = json.loads(out.read_text())
    assert set(fig["scenario_year_ms_median"]) == {"CC", "BES", "Diesel-24", "Diesel-10"}
    for name in ("events_per_s", "raw_simpy_timeouts_per_s", "event_ratio", "peak_rss_mb"):
        assert fig[name] > 0 and name in printed
    assert abs(fig["event_ratio"] - fig["events_per_s"] / fig["event_ratio_raw_per_s"]) < 1e-12
    # the base case under its own profile and under physical, also normalised by the raw SimPy rate (*_norm)
    assert fig["model_profile"] == "lagnelov2020"
    for key in ("scenario_year_ms_median_physical", "scenario_year_norm", "scenario_year_norm_physical"):
        assert set(fig[key]) == {"CC", "BES", "Diesel-24", "Diesel-10"}
    low, high = fig["raw_simpy_timeouts_per_s_min"], fig["raw_simpy_timeouts_per_s_max"]
    assert low <= fig["raw_simpy_timeouts_per_s"] <= high and low <= fig["event_ratio_raw_per_s"] <= high
    for system in ("CC", "Diesel-24"):  # a median of time × the neighbouring raw rates: within the rates' range
        rate = fig["scenario_year_norm"][system] / (fig["scenario_year_ms_median"][system] / 1e3)
        assert low * (1 - 1e-9) <= rate <= high * (1 + 1e-9)
    assert "target ≤ 10000" in printed and "target ≤ 3000" in printed and "stretch ≤ 5000" in printed
