# yaml-language-server: $schema=../../bench/schema/vehicle.schema.json
# PX4's Gazebo-classic iris, a quad X: the independent vehicle the bench's
# airframe handling is tested against (docs/plant_model.md, "Airframes").
name: iris (PX4 Gazebo-classic)
source:
  taken: >-
    models/iris/iris.sdf.jinja in PX4-SITL_gazebo-classic: body mass 1.5 kg
    plus four 0.005 kg rotors, a 0.015 kg IMU link and a 0.01 kg GPS link
    (1.545 kg); body inertia diag(0.029125, 0.029125, 0.055225) kg m^2;
    rotors (Gazebo x forward, y left, z up) 0 at (0.13, -0.22) ccw, 1 at
    (-0.13, 0.20) ccw, 2 at (0.13, 0.22) cw, 3 at (-0.13, -0.20) cw, all
    0.023 m above the body origin, written here in FRD (y and z negated);
    motorConstant 5.84e-06 N/(rad/s)^2, momentConstant 0.06 m,
    timeConstantUp 0.0125 s, timeConstantDown 0.025 s, maxRotVelocity
    1100 rad/s.
  assumed: >-
    the inertia of the rotor, IMU and GPS links is left out (their masses
    are in mass_kg, their inertia is under 1 % of the body's); the rotor
    speed is linear in the command with 1100 rad/s at full scale (the
    Gazebo motor model takes a speed reference); no sensor path (the
    controller sees the state at the control instant), no ESC delay, a
    stiff battery.
mass_kg: 1.545
Ixx_kgm2: 0.029125
Iyy_kgm2: 0.029125
Izz_kgm2: 0.055225
thrust_coeff_N_per_radps2: 5.84e-6       # motorConstant
torque_coeff_Nm_per_radps2: 3.504e-7     # momentConstant 0.06 m times motorConstant
rotors:                                  # FRD; PX4's quad X order
  - {position_B_m: [0.13, 0.22, -0.023], spin: ccw}     # 1 front right
  - {position_B_m: [-0.13, -0.20, -0.023], spin: ccw}   # 2 rear left
  - {position_B_m: [0.13, -0.22, -0.023], spin: cw}     # 3 front left
  - {position_B_m: [-0.13, 0.20, -0.023], spin: cw}     # 4 rear right
motor_time_constant_s: 0.0125            # timeConstantUp
motor_time_constant_down_s: 0.025        # timeConstantDown
rotor_speed_per_cmd_radps: 1100.0        # maxRotVelocity at full scale (assumed linear)
rotor_speed_limit_radps: 1100.0
