# What a campaign of the `paper` profile must give to count as the paper's
# arm (issue 17): the paper's hardware campaign, 100 trials and 2400 routes
# (../shared/paper: Table 8, the Weibull fit of Fig. 17, Table 9), with the
# tolerance a held-out campaign of 100 trials must land within. `figure` is
# a path in summary.json. Read by `mearm targets` (src/trial/targets.h) and
# by `mearm calibrate-errors`, whose loss weighs each target by `weight`
# (default 1; 0: checked, not fitted).
targets:
  - {name: xyz error mean (cm), figure: error_cm.xyz.mean, value: 0.624, within_pct: 10}
  - {name: xyz error std (cm), figure: error_cm.xyz.std, value: 0.323, within_pct: 15}
  - {name: Weibull shape, figure: weibull.shape, value: 2.045, within_pct: 10}
  - {name: Weibull scale (cm), figure: weibull.scale, value: 0.706, within_pct: 10}
  - {name: x error std (cm), figure: error_cm.x.std, value: 0.413, within_pct: 20}
  - {name: y error std (cm), figure: error_cm.y.std, value: 0.222, within_pct: 20}
  - {name: z error std (cm), figure: error_cm.z.std, value: 0.523, within_pct: 20}
  - {name: x error mean (cm), figure: error_cm.x.mean, value: 0, within: 0.1}
  - {name: y error mean (cm), figure: error_cm.y.mean, value: 0, within: 0.1}
  - {name: z error mean (cm), figure: error_cm.z.mean, value: 0, within: 0.1}
  - {name: first-attempt picks, figure: pick_success.total, value: 0.9425, within: 0.03}
  # Table 9 by colour: 400 first picks each, so a wider band than the total's.
  - {name: first-attempt picks (red), figure: pick_success.red, value: 0.96, within: 0.04}
  - {name: first-attempt picks (green), figure: pick_success.green, value: 0.94, within: 0.04}
  - {name: first-attempt picks (blue), figure: pick_success.blue, value: 0.9275, within: 0.04}
  - {name: places, figure: place_success.total, at_least: 0.99}
  - {name: first picks under 1.2 cm lifted, figure: first_picks_by_error.below_1_2cm.rate, at_least: 0.98}
  # Ours, not the paper's (it reports every place succeeding). The gripper's
# figure (issue 17 point 5), not the error model's: checked, not fitted.
  - {name: trials sorted 12/12, figure: trials_sorted_all, at_least: 0.95, weight: 0}
