# yaml-language-server: $schema=../../bench/schema/scenario.schema.json
# The ESCs' command timeout: from t = 3 s to 4 s every frame from the
# controller is lost on its way to the vehicle. The ESCs hold the last
# RawCommand for command_timeout_s (ArduPilot AP_Periph's ESC_CMD_TIMO
# default, 0.2 s), then stop their motors, which spin down; when commands
# come again the motors spin up and the controller takes the vehicle back.
# In lockstep the bench knows at once that each lost answer will not come,
# so the run is the same on any machine.
name: dronecan_command_timeout
description: RawCommand lost for 1 s; the ESCs time out and the rotors spin down
vehicle: ../../plant_model/vehicles/f550.yaml
controller:
  kind: smc_dob_pid
  gains: ../../controller_under_test/gains/paper_smc_dob_pid.yaml
mode: lockstep
protocol: dronecan
dronecan: {command_timeout_s: 0.2}
# The bus is silent for 125 periods: the run must not end as "controller silent".
silence_limit_periods: 250
duration_s: 8
control_period_s: 0.008
references:
  throttle: hover
  roll_deg: [[0, 0], [1, 5], [2, 0]]
can_faults:
  - {kind: drop, direction: to_bench, start_s: 3, end_s: 4, probability: 1}
checks:
  - {kind: command_timeouts, name: the ESCs timed out, min: 6}
  # Hover is about 455 rad/s; with the motors stopped for 0.8 s the rotors
  # spin down to a small fraction of it.
  - {kind: rotor_speed_min, name: the rotors spun down, max: 50, window_s: [3.2, 4.0]}
  - {kind: rotor_speed_min, name: the rotors turned before the loss, min: 300, window_s: [0.1, 3.0]}
  - {kind: rotor_speed_min, name: the rotors spun up again, min: 250, window_s: [5.5, 8]}
  - {kind: max_abs_error, name: attitude held before the loss, axis: attitude, max: 8, window_s: [0, 3]}
  - {kind: max_abs_error, name: attitude recovered, axis: attitude, max: 5, window_s: [6.5, 8]}
  # With its rotors stopped the vehicle tumbles; the controller's failsafe
  # sees attitudes out of range and its NodeStatus says WARNING, no worse.
  - {kind: node_health, name: controller NodeStatus at worst WARNING, max: 1}
