# Six long lockstep runs (5 minutes of flight each, about half a second of wall
# time in process), for the interrupted-sweep test: a SIGTERM finds runs in
# flight and runs not yet started.
sweep: sweep_long_runs
description: table1_proposed, 300 s of flight, 6 seeds
scenario: ../../../scenarios/paper/table1_proposed.yaml
parameters:
  - {name: duration, set: [scenario:duration_s], values: [300]}
monte_carlo:
  runs: 6
  first_seed: 100
  seeds: [scenario:disturbances.0.seed]
