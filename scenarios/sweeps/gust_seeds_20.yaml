# yaml-language-server: $schema=../../bench/schema/sweep.schema.json
# Monte Carlo: the strong-turbulence scenario under 20 different wind and
# sensor-noise seeds. Gives the pass rate and the worst case; it is also the
# 20-run sweep that docs/performance.md times with 1 and 2 workers.
#   ./hil sweep scenarios/sweeps/gust_seeds_20.yaml --workers 2
sweep: gust_seeds_20
description: dryden_strong under 20 seeds
scenario: ../gusts/dryden_strong.yaml
monte_carlo:
  runs: 20
  first_seed: 7000
  seeds: [scenario:disturbances.0.seed, scenario:disturbances.1.seed]
