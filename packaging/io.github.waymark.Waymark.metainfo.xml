<?xml version="1.0" encoding="UTF-8"?>
<component type="desktop-application">
  <id>io.github.waymark.Waymark</id>
  <metadata_license>CC0-1.0</metadata_license>
  <project_license>LicenseRef-proprietary</project_license>
  <name>Waymark</name>
  <summary>Operator and tuning console for QR-guided mobile robots</summary>
  <description>
    <p>Waymark reads QR targets framed by a pink border and ceiling landmark codes, with the
    published identification method (mean threshold, 1:1:3:1:1 finder scan, posture,
    least-squares edges, bilinear correction, linear revision, centre-ninth sampling) and modern
    alternatives. It localizes the robot from the ceiling codes and odometry, maps with a laser,
    plans with Dijkstra and avoids obstacles with DWA.</p>
    <p>The console shows every stage live: threshold histograms, finder overlays, the warped grid,
    decoded data, a map with landmarks and path; it drives the robot with teleop, e-stop and
    gripper commands over serial (Pioneer ARCOS, Hokuyo SCIP 2.0). Without hardware it runs on
    its built-in simulator, which speaks the same protocols over pseudo-terminals.</p>
  </description>
  <launchable type="desktop-id">io.github.waymark.Waymark.desktop</launchable>
  <provides>
    <binary>waymark</binary>
    <binary>waymark-cli</binary>
    <binary>waymark-sim</binary>
  </provides>
  <categories>
    <category>Science</category>
    <category>Robotics</category>
  </categories>
  <releases>
    <release version="0.1.0" date="2026-12-12"/>
  </releases>
  <content_rating type="oars-1.1"/>
</component>
