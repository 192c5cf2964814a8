# Bad: a check that reads what only the DroneCAN vehicle counts, on the
# bench protocol. Expected: exit 2, file:line:column, "needs protocol:
# dronecan".
name: dronecan_check_classic
vehicle: ../../plant_model/vehicles/f550.yaml
controller: {kind: smc_dob_pid, gains: ../../controller_under_test/gains/paper_smc_dob_pid.yaml}
duration_s: 1
checks:
  - {kind: esc_command_rate, min: 100}
