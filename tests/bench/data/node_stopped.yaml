# Used by acceptance.sh node-stop: the external controller is SIGSTOPped for
# 0.5 s mid-run, then SIGCONT. Lockstep waits (the default): the plant does
# not advance while the controller is stopped, so the run is the same run as
# an undisturbed one; acceptance.sh compares signals.csv byte for byte.
name: node_stopped
vehicle: ../../../plant_model/vehicles/f550.yaml
controller: {kind: smc_dob_pid, gains: ../../../controller_under_test/gains/paper_smc_dob_pid.yaml}
duration_s: 8
references:
  roll_deg: [[0, 0], [1, 5], [6, 0]]
checks:
  - {kind: consecutive_lost, name: no step goes unanswered, max: 0}
  - {kind: max_abs_error, name: roll within 2 deg of its reference at the end, axis: roll, max: 2, window_s: [7, 8]}
