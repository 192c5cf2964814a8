# Every target exists, but one value makes a run that is not a valid
# scenario (a duration below the loader's 0.01 s minimum): refused before
# anything is written, at this file's line.
sweep: bad_run
scenario: ../../../scenarios/paper/attitude_steps.yaml
parameters:
  - {name: length, set: [scenario:duration_s], values: [10, 0.001]}
