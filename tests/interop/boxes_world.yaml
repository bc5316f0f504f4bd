# The default lab with boxes in it, for the sonar-only wander (tests/interop/arcos_probe.py
# --checks wander): nothing but the walls and these boxes, no laser needed.
format: waymark-world
version: 1
name: boxes
bounds: [-0.5, -0.5, 6.5, 4.7]
walls:
  - {points: [-0.3, -0.3, 6.3, -0.3, 6.3, 4.5, -0.3, 4.5], closed: 1}
obstacles:
  - {box: [2.25, 3.05, 0.5, 0.5]}
  - {box: [3.5, 1.0, 0.4, 0.6, 20]}
  - {box: [4.8, 3.2, 0.6, 0.4]}
  - {box: [1.2, 2.6, 0.3, 0.3, 45]}
  - {box: [5.2, 0.8, 0.5, 0.5]}
robot: {x: 1.0, y: 1.0, yaw_deg: 0}
