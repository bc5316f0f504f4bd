# The paper's corridor test (its Fig. 14): a 12 m corridor, 2.4 m wide, landmarks on the ceiling
# every 1.40 m. Run: waymark-cli navigate --world corridor.yaml --goal 11.0,1.2 --drop-box
# (the box appears on the planned path after planning; the robot goes around it).
format: waymark-world
version: 1
name: corridor
bounds: [-0.5, -0.5, 12.5, 2.9]
walls:
  - {points: [0, 0, 12, 0, 12, 2.4, 0, 2.4], closed: 1}
obstacles:
  - {box: [4.0, 0.35, 0.6, 0.5]}
  - {box: [8.5, 2.05, 0.5, 0.5]}
ceiling:
  height_m: 2.45
  grid: {rows: 2, cols: 9, spacing_m: 1.40, size_m: 0.12, origin: [0.4, 0.5], yaw_deg: 0}
robot: {x: 0.8, y: 1.2, yaw_deg: 0, radius_m: 0.26, max_vel_mps: 1.0, accel_mps2: 0.5,
        rot_accel_dps2: 200, watchdog_ms: 2000, odo_scale_error: 0.005, odo_noise: 0.002, seed: 3}
sensors:
  laser: {mount: [0.15, 0, 0.3, 0, 0, 0], range_max_m: 5.6, noise_m: 0.01}
  ceiling_camera: {mount: [0, 0, 0.60, 0.6, -0.8, 90], calibration: ../calibration/ceiling_sim.yaml}
  front_camera: {mount: [0.20, 0, 0.35, -90, 0, -90], calibration: ../calibration/front_sim.yaml}
