# yaml-language-server: $schema=../../bench/schema/sweep.schema.json
# Paper Table 3 / section 4.4: the inner SMC gain K1 varied over five values
# on roll and pitch together, on the Table 1 run (same steps, same seeded
# turbulence). The paper's smallest MSE is at K1 = 0.5.
#   ./hil sweep scenarios/paper/table3_k1_sweep.yaml --workers 2
sweep: table3_k1_sweep
description: Table 3, SMC gain K1 on roll and pitch
scenario: table1_proposed.yaml
parameters:
  - {name: K1, set: [gains:smc.roll.K1, gains:smc.pitch.K1], values: [0.2, 0.4, 0.5, 0.6, 0.8]}
