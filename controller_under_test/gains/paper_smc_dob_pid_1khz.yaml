# yaml-language-server: $schema=../../bench/schema/gains.schema.json
# The proposed controller with the paper's gains (paper_smc_dob_pid.yaml),
# sampled at 1 kHz instead of 8 ms: used by hilbench perf to measure the loop
# at 1 kHz (docs/performance.md). Not a paper configuration.
controller: smc_dob_pid
description: paper gains at 1 kHz (performance runs only)
dt_s: 0.001                     # 1 kHz variant for the performance runs (paper: 8 ms)
attitude_ref_limit_rad: 0.2618  # +-15 deg, paper section 4.3
rate_ref_limit_radps: 3.0
model:
  Ixx_kgm2: 0.0227
  Iyy_kgm2: 0.0227
  Izz_kgm2: 0.0443
  arm_length_m: 0.275
  yaw_moment_arm_m: 0.0166      # d = k_m / k_f
  thrust_per_esc_N: 10.34       # dT/d(cmd) at hover: 2 k_f w0 * 800 rad/s per unit
  u_max_N: 3.0                  # per-rotor thrust deviation limit
  esc_min: 0.0
  esc_max: 1.0
smc:
  dob_variant: consistent       # or paper_eq17 (docs/controller.md)
  roll:  {K1: 0.5, K2: 0.2}
  pitch: {K1: 0.5, K2: 0.2}
  yaw:   {K1: 2.44, K2: 0.92}
outer_pid: {Kc: 3.61, tauI_s: 0.2, tauD_s: 0.0019, deriv_filter_N: 10}
failsafe: {hold_periods: 3, stale_periods: 3}
