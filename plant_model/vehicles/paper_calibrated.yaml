# Written by hilbench calibrate: the base vehicle's text, then under each "# Fitted by" block the keys
# that fit set. Do not edit by hand; re-run the commands the blocks name.
# yaml-language-server: $schema=../../bench/schema/vehicle.schema.json
# F550-class hexacopter with a flight controller's sensor path and a
# motor/ESC stage: the base that `hilbench calibrate` fits to the paper's
# relay test (scenarios/paper/calibrate.sh writes paper_calibrated.yaml from
# it). The airframe part is f550.yaml unchanged. Every key the relay test
# cannot pin is fixed here from a source or a stated assumption
# (docs/plant_model.md, "Sensor path" and "Motor and ESC"); the one key it
# pins, attitude_path_lag_s, is fitted.
name: F550-class hexacopter with sensor path, calibrated to the paper's relay test and Table 1 PID MSE
source: >-
  f550.yaml, plus an MPU-6000/9250-class IMU at 1 kHz, PX4's default gyro
  low-pass (30 Hz, 2nd-order Butterworth, IMU_GYRO_CUTOFF since PX4 v1.9),
  a 400 Hz PWM ESC, motor lags from published simulator models of this
  class, and a non-braking spin-down. attitude_path_lag_s is a placeholder
  that calibration fits.
mass_kg: 1.8
arm_length_m: 0.275
Ixx_kgm2: 0.0227
Iyy_kgm2: 0.0227
Izz_kgm2: 0.0443
Ixy_kgm2: 0.0
Ixz_kgm2: 0.0
Iyz_kgm2: 0.0
thrust_coeff_N_per_radps2: 1.42e-5
torque_coeff_Nm_per_radps2: 2.36e-7
motor_time_constant_s: 0.03          # spin-up: within 12.5-50 ms of published models (PX4 Gazebo 12.5 ms, PX4 SIH 50 ms; docs/plant_model.md)
motor_time_constant_down_s: 0.045    # spin-down by prop drag alone (no active braking): 1.5x spin-up, assumed (Gazebo: 2x)
esc_delay_s: 0.00125                 # 400 Hz PWM: half the 2.5 ms update period on average
thrust_curve_quadratic_fraction: 1.0 # thrust ~ u^2, the model the controller's mixer assumes
battery_sag_at_full_cmd: 0.0         # off: the paper's runs are 30 s on a charged pack
esc_cmd_min: 0.0
esc_cmd_max: 1.0
esc_slew_per_s: 0.0
rotor_speed_per_cmd_radps: 800.0
rotor_speed_limit_radps: 820.0
gravity_mps2: 9.80665
imu_rate_hz: 1000.0                  # MPU-6000/9250 sample rate with the DLPF on (FS = 1 kHz)
gyro_lpf_cutoff_hz: 30.0             # PX4 IMU_GYRO_CUTOFF default (PX4 PR #11950: medium/large frames)
gyro_lpf_order: 2                    # PX4's LowPassFilter2p
attitude_lpf_cutoff_hz: 0.0          # none: the estimator below is the attitude's only filter
attitude_lpf_order: 1
sensor_delay_samples: 2              # 2 ms: SPI read, estimator cycle, CAN transport
vibration_gyro_radps: 0.027          # per rotor at hover: ~3 deg/s RMS raw gyro vibration in all, assumed
vibration_ripple_radps_per_cmd: 0.5  # a command switching across the band (0.58) every period: ~10x hover vibration, assumed

# Fitted by stage 1 of scenarios/paper/calibrate.sh: scenarios/paper/relay_autotune.yaml, attitude_path_lag_s over [0, 0.15] s, 32 seeds
# (29 candidates, each 32 lockstep runs in process, seeds 1-32; chi2 in units of the seed noise of a candidate's mean, +- its own seed noise)
# target: G(jw1) = -0.1029 - 0.3324i at period 2.26 s
# written point (the vertex of a quadratic through the valley's candidates), seeds 1-32: G(jw1) = -0.111532 - 0.339062i at period 2.30263 +- 0.0391208 s (Kp 0.974387, d 0.116496 s; |G - G_target| / |G_target| = 0.0313358, period 1.88606 %), chi2 144.951 +- 32.6349
# the same point on seeds 33-64, which the search never saw: G(jw1) = -0.113148 - 0.339095i at period 2.31 +- 0.0250316 s (Kp 0.972634, d 0.118418 s; |G - G_target| / |G_target| = 0.0351794, period 2.21239 %), chi2 177.754 +- 24.9073
# pinned (every candidate whose chi2 is above the latter's by less than 2 sigma of their seed noise, or 3.84):
#   attitude_path_lag_s: identified, within the seed noise over [0.065625, 0.09] (searched [0, 0.15]; outside it from 0.06 and 0.09375)
attitude_path_lag_s: 0.0738547

# Fitted by stage 2 of scenarios/paper/calibrate.sh: scenarios/paper/calibrated/table1_pid.yaml against Table 1's PID MSE, turbulence_sigma_Nm over [0.002, 0.08] N*m, 16 seeds
# (26 candidates, each 16 lockstep runs in process, seeds 1-16; chi2 in units of the seed noise of a candidate's mean, +- its own seed noise)
# target: attitude MSE 21.42 deg^2 over the scenario's metrics window
# written point (the vertex of a quadratic through the valley's candidates), seeds 1-16: attitude MSE 20.5909 +- 3.20911 deg^2, chi2 0.052647 +- 0.112058
# the same point on seeds 17-32, which the search never saw: attitude MSE 20.3013 +- 3.9738 deg^2, chi2 0.0958527 +- 0.184711
# pinned (every candidate whose chi2 is above the latter's by less than 2 sigma of their seed noise, or 3.84):
#   turbulence_sigma_Nm: identified, within the seed noise over [0.01175, 0.0215] (searched [0.002, 0.08]; outside it from 0.0098 and 0.0254)
turbulence_sigma_Nm: 0.0172973
