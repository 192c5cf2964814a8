# yaml-language-server: $schema=../../bench/schema/scenario.schema.json
# The roll angle becomes NaN for 0.2 s at t = 2 s. The bench cannot encode a
# NaN (the codec refuses it, kNonFinite), so that period's ATTITUDE frame is
# not sent and counted in metrics.unencodable_frames. The node sees an
# incomplete sensor set, flags input_stale, holds for 3 periods and then
# idles the motors until valid sets return; it must report this at once.
name: fault_sensor_nan
expect: pass
vehicle: ../../plant_model/vehicles/f550.yaml
controller: {kind: smc_dob_pid, gains: ../../controller_under_test/gains/paper_smc_dob_pid.yaml}
duration_s: 4
references:
  roll_deg: [[0, 0], [1, 5], [3, 0]]
faults:
  - {kind: sensor_nan, at_s: 2, duration_s: 0.2, signal: roll}
checks:
  - {kind: fault_detected, name: the NaN sensor is reported within 1 period, max: 1}
  - {kind: motor_limit, name: motor commands within ESC range, max: 1.0}
  - {kind: max_abs_error, name: recovers after the fault (roll within 10 deg), axis: roll, max: 10, window_s: [2.5, 4]}
