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
    assert abs(fig["event_ratio"] - fig["events_per_s"] / fig["raw_simpy_timeouts_per_s"]) < 1e-12
    assert "target ≤ 20" in printed
