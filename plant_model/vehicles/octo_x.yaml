# yaml-language-server: $schema=../../bench/schema/vehicle.schema.json
# An octocopter X built from the F550-class hexacopter's propulsion
# (f550.yaml): the same 10 in propellers, motors and ESCs on eight arms.
name: octocopter X (F550-class propulsion)
source:
  taken: >-
    rotor coefficients, motor lag and ESC range of f550.yaml (its sources:
    docs/plant_model.md).
  assumed: >-
    arm length 0.35 m, the shortest at which eight 0.254 m propellers clear
    each other (neighbouring hubs 2 * 0.35 * sin(22.5 deg) = 0.268 m apart);
    take-off mass 2.5 kg (the F550's 1.8 kg, two more motor, ESC and
    propeller sets of 0.09 kg and 0.52 kg more frame, arms and battery);
    inertia scaled from the F550's by the rotor count and the arm length
    squared (Izz = 0.0443 * 8/6 * (0.35/0.275)^2), with Ixx = Iyy = Izz/2 (rounded up, so that Ixx + Iyy >= Izz) as
    for a planar, rotor-dominated mass distribution.
mass_kg: 2.5
frame: octo_x
arm_length_m: 0.35
Ixx_kgm2: 0.0479
Iyy_kgm2: 0.0479
Izz_kgm2: 0.0957
thrust_coeff_N_per_radps2: 1.42e-5
torque_coeff_Nm_per_radps2: 2.36e-7
motor_time_constant_s: 0.04
rotor_speed_per_cmd_radps: 800.0
rotor_speed_limit_radps: 820.0
