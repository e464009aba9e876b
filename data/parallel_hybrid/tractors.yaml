# The three tractors of Beligoj et al. (2022) §III and their operations (yearly time share, average power), with
# the settings of fleetsim's generator of their load traces (issue 14, docs/parallel_hybrid.md). The measured
# traces behind B2022 are not published: fleetsim draws seeded 1-s traces with each operation's mean power.
#
# Printed by B2022 (the source of each number):   rated_kw, hours_per_year, operations[*].share and .mean_kw (§III);
#   variants (§V-C: the orchard's 55-kW engine and its Hyb. 1 / 2 / mix, the row crop R values; §VII Table 1),
#   tau_s (§V-B: 200 s orchard to 500 s for the most downsized row crop), conventional_opex_eur_per_year
#   (Table 4, non-hybrid), the diesel price 0.9 EUR/L (§VI-A-3).
# fleetsim's choices (not in B2022):                rated_speed_rpm, each operation's speed_ratio and cv, the
#   trace length per operation, the seed. The heavy tractor's shares sum to 82.5 % in print and are renormalised
#   to 100 % (docs/parallel_hybrid.md).
seed: 20220301
trace_s: 1200                 # seconds of 1-s samples per operation (a representative cycle, repeated by Eq. 5)
correlation_time_s: 20        # AR(1) correlation time of the power and speed fluctuations
diesel_eur_per_l: 0.9         # B2022 §VI-A-3: the price behind the conventional Opex

tractors:
  orchard:
    rated_kw: 76.0
    rated_speed_rpm: 2300
    hours_per_year: 1000
    conventional_opex_eur_per_year: 4980
    tau_s: 200
    operations:
      - {name: weeder,            share: 0.143, mean_kw: 35.6, speed_ratio: 0.85, cv: 0.25}
      - {name: atomizer,          share: 0.143, mean_kw: 42.1, speed_ratio: 0.85, cv: 0.15}
      - {name: grape harvester,   share: 0.143, mean_kw: 20.7, speed_ratio: 0.80, cv: 0.30}
      - {name: plant lifting plow, share: 0.286, mean_kw: 11.0, speed_ratio: 0.65, cv: 0.35}
      - {name: tying machine,     share: 0.286, mean_kw: 5.3,  speed_ratio: 0.55, cv: 0.40}
  row_crop_medium:
    rated_kw: 175.0
    rated_speed_rpm: 2100
    hours_per_year: 850
    conventional_opex_eur_per_year: 16258
    tau_s: 500
    operations:
      - {name: heavy plowing,         share: 0.334, mean_kw: 96.6,  speed_ratio: 0.85, cv: 0.30}
      - {name: medium plowing,        share: 0.356, mean_kw: 82.8,  speed_ratio: 0.85, cv: 0.25}
      - {name: rotary harrow,         share: 0.178, mean_kw: 114.7, speed_ratio: 0.90, cv: 0.20}
      - {name: field transport + idle, share: 0.132, mean_kw: 30.1,  speed_ratio: 0.60, cv: 0.50}
  row_crop_heavy:
    rated_kw: 210.0
    rated_speed_rpm: 2100
    hours_per_year: 850
    conventional_opex_eur_per_year: 16771
    tau_s: 400
    operations:
      - {name: subsoiler,      share: 0.103, mean_kw: 150.8, speed_ratio: 0.85, cv: 0.20}
      - {name: cultivator,     share: 0.123, mean_kw: 97.4,  speed_ratio: 0.85, cv: 0.25}
      - {name: heavy plowing,  share: 0.187, mean_kw: 85.7,  speed_ratio: 0.85, cv: 0.30}
      - {name: tiller,         share: 0.103, mean_kw: 145.5, speed_ratio: 0.90, cv: 0.20}
      - {name: rotary harrow,  share: 0.103, mean_kw: 122.7, speed_ratio: 0.90, cv: 0.20}
      - {name: road transport, share: 0.103, mean_kw: 63.6,  speed_ratio: 0.80, cv: 0.45}
      - {name: idle,           share: 0.103, mean_kw: 12.7,  speed_ratio: 0.35, cv: 0.10}
