# yaml-language-server: $schema=../../bench/schema/vehicle.schema.json
# F550-class hexacopter with a flight controller's sensor path and a
# motor/ESC stage: the base that `hilbench calibrate` fits to the paper's
# relay test (scenarios/paper/calibrate.sh writes paper_calibrated.yaml from
# it). The airframe part is f550.yaml unchanged. Every key the relay test
# cannot pin is fixed here from a source or a stated assumption
# (docs/plant_model.md, "Sensor path" and "Motor and ESC"); the one key it
# pins, attitude_path_lag_s, is fitted.
name: F550-class hexacopter with sensor path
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
attitude_path_lag_s: 0.03            # placeholder: the lumped outer-path lag, fitted by calibration
sensor_delay_samples: 2              # 2 ms: SPI read, estimator cycle, CAN transport
vibration_gyro_radps: 0.027          # per rotor at hover: ~3 deg/s RMS raw gyro vibration in all, assumed
vibration_ripple_radps_per_cmd: 0.5  # a command switching across the band (0.58) every period: ~10x hover vibration, assumed
turbulence_sigma_Nm: 0.04           # stand-in before stage 2 fits it: Dryden torque sigma on roll and pitch (scenarios with sigma_Nm: vehicle)
