# yaml-language-server: $schema=../../../bench/schema/sweep.schema.json
# Held-out prediction: Table 3, the SMC gain K1 on roll and
# pitch, on the calibrated vehicle, 8 turbulence and sensor seeds per value.
# Nothing here is fitted. scenarios/paper/predictions.py runs it.
sweep: table3_k1_sweep_calibrated
description: Table 3, K1 on roll and pitch, calibrated vehicle, 8 seeds
scenario: table1_proposed.yaml
parameters:
  - {name: K1, set: [gains:smc.roll.K1, gains:smc.pitch.K1], values: [0.2, 0.4, 0.5, 0.6, 0.8]}
monte_carlo:
  runs: 8
  first_seed: 1350
  seeds: [scenario:disturbances.0.seed, scenario:disturbances.1.seed, scenario:disturbances.2.seed, scenario:sensors.seed]
