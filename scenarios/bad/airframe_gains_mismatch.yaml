# The iris (4 rotors) with the paper's hexacopter gains (6): the controller
# would allocate for another airframe. Refused at the gains key.
name: bad_airframe_gains_mismatch
vehicle: ../../plant_model/vehicles/iris.yaml
controller: {kind: smc_dob_pid, gains: ../../controller_under_test/gains/paper_smc_dob_pid.yaml}
duration_s: 1
checks:
  - {kind: motor_limit, max: 1.0}
