# yaml-language-server: $schema=../../bench/schema/scenario.schema.json
# The paper's relay test (section 3.2, Fig. 6) on the iris: the model
# G(s) = Kp e^(-ds)/s it identifies gives this airframe's outer PID by eq.
# (23) (controller_under_test/gains/iris_smc_dob_pid.yaml; docs/controller.md).
name: relay_autotune_iris
description: outer-loop relay test on the iris
vehicle: ../../plant_model/vehicles/iris.yaml
controller: {kind: smc_dob_pid, gains: ../../controller_under_test/gains/iris_smc_dob_pid.yaml}
control: relay_autotune
autotune: {beta: 4}
duration_s: 15
checks:
  - {kind: autotune_completed, name: the relay identification finishes within 14 s, max: 14}
  - {kind: motor_limit, name: motor commands within ESC range, max: 1.0}
  - {kind: deadline_misses, name: every step answered, max: 0}
