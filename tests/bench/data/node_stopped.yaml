# Used by acceptance.sh node-stop: the external controller is SIGSTOPped for
# 0.5 s mid-run. Short answer timeout and a generous silence limit, so the
# run rides through the stop and counts it.
name: node_stopped
vehicle: ../../../plant_model/vehicles/f550.yaml
controller: {kind: smc_dob_pid, gains: ../../../controller_under_test/gains/paper_smc_dob_pid.yaml}
duration_s: 8
answer_timeout_s: 0.02
silence_limit_periods: 400
references:
  roll_deg: [[0, 0], [1, 5], [6, 0]]
checks:
  - {kind: consecutive_lost, name: the stop is seen as lost steps, max: 0, expect: fail}
  - {kind: max_abs_error, name: roll stays within 15 deg, axis: roll, max: 15}
