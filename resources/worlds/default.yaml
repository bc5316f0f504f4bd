# Waymark world file (format waymark-world, version 1). Units: metres and degrees, world frame
# REP-103 (x forward, y left, z up, angles counter-clockwise). Described in README.md beside it.
format: waymark-world
version: 1
name: default lab
bounds: [-0.5, -0.5, 6.5, 4.7]
walls:
  - {points: [-0.3, -0.3, 6.3, -0.3, 6.3, 4.5, -0.3, 4.5], closed: 1}
obstacles:
  - {box: [2.25, 3.05, 0.5, 0.5]}
ceiling:
  height_m: 2.45
  # The ceiling paper's grid: codes 1.40 m apart, 0.12 m in size. Payloads WM:<id>:<x_cm>:<y_cm>.
  grid: {rows: 4, cols: 5, spacing_m: 1.40, size_m: 0.12, origin: [0.2, 0.1], yaw_deg: 0}
wall_targets:
  - {x: 6.3, y: 1.5, z: 0.35, yaw_deg: 180, size_m: 0.10, border_m: 0.03,
     payload: "WMA:cup:goto:1.0,1.5", object: cup, object_width_m: 0.06, object_offset_m: 0.12}
robot:
  x: 1.0
  y: 1.0
  yaw_deg: 0
  # The robot is its model, radius, limits and accelerations included; radius_m and
  # max_vel_mps, max_rotvel_dps, accel_mps2, decel_mps2, rot_accel_dps2, rot_decel_dps2 here
  # would narrow them (see README.md).
  model: p3dx-sh
  watchdog_ms: 2000
  odo_scale_error: 0.005
  odo_noise: 0.002
  seed: 1
sensors:
  laser: {mount: [0.15, 0, 0.3, 0, 0, 0], range_max_m: 5.6, noise_m: 0.01}
  # Upward camera 0.60 m above the floor, image top towards the robot's front, mounted 0.6° and
  # 0.8° off square (as measured, so the full localization method can use it).
  ceiling_camera: {mount: [0, 0, 0.60, 0.6, -0.8, 90], calibration: ../calibration/ceiling_sim.yaml,
                   exposure_ms: 1.0, noise_sigma: 2.0, vignetting: 0.15}
  # Forward camera 0.35 m up, looking ahead (ROS optical frame: roll -90, yaw -90).
  front_camera: {mount: [0.20, 0, 0.35, -90, 0, -90], calibration: ../calibration/front_sim.yaml,
                 exposure_ms: 1.0, noise_sigma: 2.0, vignetting: 0.15}
