# A check window that opens after the run: it used to pass on no samples.
name: bad_window_after_end
vehicle: ../../plant_model/vehicles/f550.yaml
controller: {kind: smc_dob_pid, gains: ../../controller_under_test/gains/paper_smc_dob_pid.yaml}
duration_s: 2
checks:
  - {kind: max_abs_error, axis: roll, max: 5, window_s: [3, 4]}
