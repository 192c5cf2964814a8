# yaml-language-server: $schema=../../../bench/schema/sweep.schema.json
# Held-out prediction: the rate steps of Figs. 3-5 on the
# calibrated vehicle over 8 sensor seeds (noise and the rotors' vibration
# phases). scenarios/paper/predictions.py reads the limit-cycle amplitude
# from each run's signals.csv.
sweep: rate_steps_seeds_calibrated
description: rate steps over seeds, calibrated vehicle
scenario: rate_steps.yaml
parameters: []
monte_carlo:
  runs: 8
  first_seed: 11
  seeds: [scenario:sensors.seed]
