# Run 150 is the first that is not a valid scenario; the 150 before it are
# 600 s flights. The plan checks every grid point with the scenario loader
# before any run flies, so the sweep is refused as one whose first run is
# bad (tests/bench/acceptance.sh sweep-bad: exit 2, nothing written, the
# message names this run), and no run was handed to a worker.
# expect: run 150 (length = 0.001, seed 100)
sweep: bad_late_run
scenario: ../../../scenarios/gusts/dryden_strong.yaml
parameters:
  - {name: length, set: [scenario:duration_s], values: [600, 0.001]}
monte_carlo:
  runs: 150
  first_seed: 100
  seeds: [scenario:disturbances.0.seed]
