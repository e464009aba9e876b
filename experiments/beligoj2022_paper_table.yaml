# The paper-table mode of the B2022 study (issue 14, docs/parallel_hybrid_study.md): the best variant of each
# tractor with B2022's own numbers — the specs of Table 4, each operation's Opex change (Table 1) and grid share
# (Table 3) — instead of fleetsim's simulation, so that the cost layer (Capex of the compared elements, Opex, LCC of
# Eq. 7, payback) can be checked on its own against Table 4.
kind: parallel_hybrid_study
name: beligoj2022_paper_table
description: B2022's best variants priced from its own Tables 1, 3 and 4 (the cost layer's check).
prices: beligoj2022_standard
paper_table: true
variants:
  - {tractor: orchard, variant: mix, engine_kw: 55, mode: mix, motor_per_kw: 40}
  - {tractor: row_crop_medium, variant: R=0.86, downsizing: 0.86}
  - {tractor: row_crop_heavy, variant: R=0.92, downsizing: 0.92}
