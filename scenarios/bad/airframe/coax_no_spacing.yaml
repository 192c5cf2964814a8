# yaml-language-server: $schema=../../../bench/schema/vehicle.schema.json
# A coaxial frame without the spacing of its pairs.
name: coaxial without spacing
mass_kg: 1.545
Ixx_kgm2: 0.029125
Iyy_kgm2: 0.029125
Izz_kgm2: 0.055225
thrust_coeff_N_per_radps2: 5.84e-6
torque_coeff_Nm_per_radps2: 3.504e-7
motor_time_constant_s: 0.0125
rotor_speed_per_cmd_radps: 1100.0
rotor_speed_limit_radps: 1100.0
frame: octo_coax_x8
arm_length_m: 0.275
