# Three of six values make runs that are not valid scenarios (durations
# below the loader's 0.01 s minimum): the sweep must name the first of them
# in order, and leave nothing written.
# expect: run 1 (length = 0.001)
sweep: bad_runs
scenario: ../../../scenarios/paper/attitude_steps.yaml
parameters:
  - {name: length, set: [scenario:duration_s], values: [10, 0.001, 5, 0.002, 2, 0.003]}
