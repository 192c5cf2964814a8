# yaml-language-server: $schema=../../../bench/schema/sweep.schema.json
# The fitted relay test (relay_autotune_calibrated.yaml) over 16 seeds of
# the rotors' vibration phases that the calibration never used (it fitted on
# seeds 1-64): whether the identified Kp and d hold on unseen seeds.
# scenarios/paper/predictions.py reads them from each run's summary.json.
sweep: relay_seeds_calibrated
description: the calibrated relay test over unseen vibration seeds
scenario: ../relay_autotune_calibrated.yaml
parameters: []
monte_carlo:
  runs: 16
  first_seed: 1350
  seeds: [scenario:sensors.seed]
