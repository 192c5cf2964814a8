# Run 150 is the first that is not a valid scenario; the 150 before it are
# 600 s flights. The pooled workers start on the first runs while the later
# ones are written and checked, so when run 150 is found bad, runs are in
# flight: they must be stopped and everything removed, as for a sweep whose
# first run is bad (tests/bench/acceptance.sh sweep-bad: exit 2, nothing
# written, the message names this run).
# expect: run 150 (length = 0.001, seed 100)
# expect-match: [1-9][0-9]* runs? had been handed to the workers before that; stopped
sweep: bad_late_run
scenario: ../../../scenarios/gusts/dryden_strong.yaml
parameters:
  - {name: length, set: [scenario:duration_s], values: [600, 0.001]}
monte_carlo:
  runs: 150
  first_seed: 100
  seeds: [scenario:disturbances.0.seed]
