# The independent SCIP probe's world (tests/interop/scip_probe.py computes its expected ranges
# from these same numbers on its own): a 5 m x 4 m room, one 0.4 m box, the robot still at a known
# pose, a laser with no noise.
format: waymark-world
version: 1
name: scip probe room
bounds: [-0.5, -0.5, 5.5, 4.5]
walls:
  - {points: [0, 0, 5, 0, 5, 4, 0, 4], closed: 1}
obstacles:
  - {box: [3.0, 1.0, 0.4, 0.4]}
robot: {x: 1.0, y: 2.0, yaw_deg: 30, odo_noise: 0, odo_scale_error: 0}
sensors:
  laser: {mount: [0.15, 0, 0.3, 0, 0, 0], range_max_m: 5.6, noise_m: 0}
