# yaml-language-server: $schema=../../bench/schema/gains.schema.json
# baseline_cascade_pid.yaml with the same numbers read as normalised gains.
# The "traditional cascade PID" baseline of the reference paper, Table 2.
# Yaw has no outer loop; its rate PID uses the inner-loop gains (the paper
# gives no separate yaw values).
controller: cascade_pid
description: normalised reading, paper baseline gains, Table 2
gain_units: normalised          # Table 2's inner-loop gains as fractions of each axis's reachable
                                # torque (2 sqrt(3) l u, 4 l u, 6 d u), converted to SI at load.
                                # The other reading: baseline_cascade_pid.yaml (docs/controller.md)
dt_s: 0.008
attitude_ref_limit_rad: 0.2618
rate_ref_limit_radps: 3.0
model:
  Ixx_kgm2: 0.0227
  Iyy_kgm2: 0.0227
  Izz_kgm2: 0.0443
  arm_length_m: 0.275
  yaw_moment_arm_m: 0.0166
  thrust_per_esc_N: 10.34
  u_max_N: 3.0
  esc_min: 0.0
  esc_max: 1.0
inner_pid: {Kc: 0.11, tauI_s: 0.65, tauD_s: 0.009, deriv_filter_N: 10, out_limit: 10}
yaw_pid:   {Kc: 0.11, tauI_s: 0.65, tauD_s: 0.009, deriv_filter_N: 10, out_limit: 10}
outer_pid: {Kc: 1.9, tauI_s: 0.7037, tauD_s: 0.0526, deriv_filter_N: 10}
failsafe: {hold_periods: 3, stale_periods: 3}
