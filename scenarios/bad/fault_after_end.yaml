# A CAN fault that starts after the run ends: it used to be accepted silently.
name: bad_fault_after_end
vehicle: ../../plant_model/vehicles/f550.yaml
controller: {kind: smc_dob_pid, gains: ../../controller_under_test/gains/paper_smc_dob_pid.yaml}
duration_s: 2
can_faults:
  - {kind: drop, start_s: 5, end_s: 6}
checks:
  - {kind: motor_limit, max: 1.0}
