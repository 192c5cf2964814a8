# yaml-language-server: $schema=../../../bench/schema/sweep.schema.json
# Held-out prediction: Table 1, traditional cascade PID, on the
# vehicle before calibration (f550.yaml), over 8 turbulence and sensor seeds. Nothing here is
# fitted. scenarios/paper/predictions.py runs it.
sweep: table1_pid_seeds_before_normalised
description: Table 1 PID MSE over seeds, vehicle before calibration (f550.yaml), gains read normalised
scenario: table1_pid_normalised.yaml
parameters: []
monte_carlo:
  runs: 8
  first_seed: 1350
  seeds: [scenario:disturbances.0.seed, scenario:disturbances.1.seed, scenario:disturbances.2.seed, scenario:sensors.seed]
