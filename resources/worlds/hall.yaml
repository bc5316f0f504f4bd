# A 30 x 20 m hall with 60 ceiling codes 3 m apart, for surveys at scale (waymark-cli survey
# --world hall.yaml --route lawnmower --lane-m 3 --duration 600 --anchor 1=1.0,0.3,0): the
# lawnmower's lanes run under the rows of codes. Two pillars stand between the lanes.
format: waymark-world
version: 1
name: hall
bounds: [-0.5, -0.5, 29.5, 19.5]
walls:
  - {points: [-0.3, -0.3, 29.3, -0.3, 29.3, 19.3, -0.3, 19.3], closed: 1}
obstacles:
  - {box: [7.5, 4.8, 0.6, 0.6]}
  - {box: [19.5, 10.8, 0.6, 0.6]}
ceiling:
  height_m: 2.45
  grid: {rows: 6, cols: 10, spacing_m: 3.0, size_m: 0.12, origin: [1.0, 0.3], yaw_deg: 0}
robot:
  x: 1.0
  y: 1.0
  yaw_deg: 0
  model: p3dx-sh
  watchdog_ms: 2000
  odo_scale_error: 0.005
  odo_noise: 0.002
  seed: 1
sensors:
  laser: {mount: [0.15, 0, 0.3, 0, 0, 0], range_max_m: 5.6, noise_m: 0.01}
  ceiling_camera: {mount: [0, 0, 0.60, 0.6, -0.8, 90], calibration: ../calibration/ceiling_sim.yaml,
                   exposure_ms: 1.0, noise_sigma: 2.0, vignetting: 0.15}
  front_camera: {mount: [0.20, 0, 0.35, -90, 0, -90], calibration: ../calibration/front_sim.yaml,
                 exposure_ms: 1.0, noise_sigma: 2.0, vignetting: 0.15}
