"""Benchmarks (SPEC §15, issue 11): ``fleetsim bench`` measures speed and memory and prints each figure beside its
target; ``fleetsim bench --scaling`` measures how the cost grows with the work (:mod:`fleetsim.bench.scaling`).
The figures and their normalisation are described in :mod:`fleetsim.bench.core`."""

from fleetsim.bench.core import (
    STRETCH,
    TARGETS,
    RawRates,
    at_1m,
    bench_base_case,
    bench_bytecodes,
    bench_dp,
    bench_sizing,
    bench_table3,
    count_bytecodes,
    format_figures,
    peak_rss_mb,
    raw_simpy_timeouts_per_s,
    run_all,
    tmo,
)
from fleetsim.bench.scaling import bench_scaling, draw_scaling, format_scaling

__all__ = ["STRETCH", "TARGETS", "RawRates", "at_1m", "bench_base_case", "bench_bytecodes", "bench_dp", "bench_scaling",
           "bench_sizing", "bench_table3", "count_bytecodes", "draw_scaling", "format_figures", "format_scaling", "peak_rss_mb", "raw_simpy_timeouts_per_s",
           "run_all", "tmo"]
