# yaml-language-server: $schema=../../bench/schema/sweep.schema.json
# Paper Table 3 as a curve with its spread: the inner SMC gain K1 over the
# five values of table3_k1_sweep.yaml, each flown under 5 turbulence seeds
# (roll, pitch and yaw Dryden streams), so that sweep_report.html shows the
# attitude MSE against K1 as mean +- sigma over the seeds. 25 runs of 30 s.
#   ./hil sweep scenarios/paper/table3_k1_seeds.yaml --workers 2
sweep: table3_k1_seeds
description: Table 3, SMC gain K1 on roll and pitch, 5 turbulence seeds per value
scenario: table1_proposed.yaml
parameters:
  - {name: K1, set: [gains:smc.roll.K1, gains:smc.pitch.K1], values: [0.2, 0.4, 0.5, 0.6, 0.8]}
monte_carlo:
  runs: 5
  first_seed: 1350
  seeds: [scenario:disturbances.0.seed, scenario:disturbances.1.seed, scenario:disturbances.2.seed]
