# Used by acceptance.sh node-restart: the external controller is SIGKILLed
# mid-run and a new one started on the same interface. Lockstep waits (the
# default): the new node announces its boot, the bench replays the run's
# history (bus.log) to it, so it rebuilds its predecessor's state, and the run
# is the same run as an undisturbed one; acceptance.sh compares signals.csv
# byte for byte and reads the restart and the replay from summary.json.
name: node_restarted
vehicle: ../../../plant_model/vehicles/f550.yaml
controller: {kind: smc_dob_pid, gains: ../../../controller_under_test/gains/paper_smc_dob_pid.yaml}
duration_s: 8
references:
  roll_deg: [[0, 0], [1, 5], [6, 0]]
checks:
  - {kind: consecutive_lost, name: no step goes unanswered, max: 0}
  - {kind: max_abs_error, name: roll within 2 deg of its reference at the end, axis: roll, max: 2, window_s: [7, 8]}
