# The independent ARCOS probe's sonar room (tests/interop/arcos_probe.py computes its expected
# ranges from these same numbers on its own): a 5 m x 4 m room, one 0.4 m box, the robot still
# at a known pose, sonar without noise or specular misses.
format: waymark-world
version: 1
name: sonar probe room
bounds: [-0.5, -0.5, 5.5, 4.5]
walls:
  - {points: [0, 0, 5, 0, 5, 4, 0, 4], closed: 1}
obstacles:
  - {box: [3.0, 1.6, 0.4, 0.4]}
robot: {x: 1.6, y: 2.0, yaw_deg: 20, odo_noise: 0, odo_scale_error: 0}
sensors:
  sonar: {noise_mm: 0, specular_miss_prob: 0}
