# Beligoj et al. (2022), "Feasibility evaluation of hybrid electric agricultural tractors based on life cycle cost
# analysis", IEEE Access 10: the parallel-hybrid study of issue 14 (part 5) as an experiment.
# The three tractors and their operations are B2022 §III (data/parallel_hybrid/tractors.yaml); the variants are
# those of §V-C — the row crop tractors downsized to R = 0.80 / 0.86 / 0.92 and 0.88 / 0.92 with boost-only use of
# the machine, the orchard tractor's 55-kW engine as hybrid 1 (boost), hybrid 2 (maximum electric use) and mix, the
# last two on hybrid 1's battery — and the prices are §VI's standard combination (data/prices/beligoj2022_standard),
# with the orchard's electric machine at 40 EUR/kW (§VI-A-3). `fleetsim run` prints a table like Table 4;
# docs/parallel_hybrid_study.md has the files and columns.
kind: parallel_hybrid_study
name: beligoj2022_parallel_hybrid
description: B2022's parallel-hybrid tractors (§III, §V-C) priced as in §VI; Table 4
prices: beligoj2022_standard
variants:
  - {tractor: orchard, variant: hyb1, engine_kw: 55, mode: boost, motor_per_kw: 40}
  - {tractor: orchard, variant: hyb2, engine_kw: 55, mode: max_electric, battery_from: hyb1, motor_per_kw: 40}
  - {tractor: orchard, variant: mix, engine_kw: 55, mode: mix, battery_from: hyb1, motor_per_kw: 40}
  - {tractor: row_crop_medium, variant: R=0.80, downsizing: 0.80}
  - {tractor: row_crop_medium, variant: R=0.86, downsizing: 0.86}
  - {tractor: row_crop_medium, variant: R=0.92, downsizing: 0.92}
  - {tractor: row_crop_heavy, variant: R=0.88, downsizing: 0.88}
  - {tractor: row_crop_heavy, variant: R=0.92, downsizing: 0.92}
