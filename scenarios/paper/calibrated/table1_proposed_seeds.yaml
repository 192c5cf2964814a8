# yaml-language-server: $schema=../../../bench/schema/sweep.schema.json
# Held-out prediction: Table 1, proposed controller, on the
# calibrated vehicle, over 8 turbulence and sensor seeds. Nothing here is
# fitted. scenarios/paper/predictions.py runs it.
sweep: table1_proposed_seeds
description: Table 1 proposed MSE over seeds, calibrated vehicle
scenario: table1_proposed.yaml
parameters: []
monte_carlo:
  runs: 8
  first_seed: 1350
  seeds: [scenario:disturbances.0.seed, scenario:disturbances.1.seed, scenario:disturbances.2.seed, scenario:sensors.seed]
