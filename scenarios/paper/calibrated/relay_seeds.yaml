# The fitted relay test (relay_autotune_calibrated.yaml) over 8 seeds of the
# rotors' vibration phases: the calibration used seed 1 alone, and this shows
# how much of the fit is that one run. scenarios/paper/predictions.sh reads
# the identified Kp and d from each run's summary.json.
sweep: relay_seeds_calibrated
description: the calibrated relay test over vibration seeds
scenario: ../relay_autotune_calibrated.yaml
parameters: []
monte_carlo:
  runs: 8
  first_seed: 1
  seeds: [scenario:sensors.seed]
