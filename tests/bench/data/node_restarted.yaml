# Used by acceptance.sh node-restart: the external controller is SIGKILLed
# mid-run and a new one started on the same interface. Short answer timeout
# and a generous silence limit, so the run rides through the restart.
name: node_restarted
vehicle: ../../../plant_model/vehicles/f550.yaml
controller: {kind: smc_dob_pid, gains: ../../../controller_under_test/gains/paper_smc_dob_pid.yaml}
duration_s: 12
answer_timeout_s: 0.02
silence_limit_periods: 1500
references:
  roll_deg: [[0, 0], [1, 5], [10, 0]]
checks:
  - {kind: consecutive_lost, name: the restart is seen as lost steps, max: 0, expect: fail}
  - {kind: max_abs_error, name: roll stays within 15 deg, axis: roll, max: 15}
