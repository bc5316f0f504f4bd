// The console's views on its bus: what each service shows the operator of itself (the window's
// panels subscribe to them, as a network bridge could). They are kState messages (a topic's latest
// value, bus.h) with the console's own snapshot types; a recording leaves them out, because every
// stream they are made of is recorded on its own topic.
// The names are registered in bus/topics.h.
#pragma once

#include "bus/topics.h"

namespace waymark::console {

constexpr const char* kViewPrefix = bus::kViewPrefix;
constexpr const char* kCameraViewTopic =
    bus::kCameraView.name;  // CameraSnapshot: the displayed camera
constexpr const char* kRobotViewTopic = bus::kRobotView.name;      // RobotSnapshot
constexpr const char* kLaserViewTopic = bus::kLaserView.name;      // LaserSnapshot
constexpr const char* kMissionViewTopic = bus::kMissionView.name;  // MissionSnapshot
constexpr const char* kMapViewTopic = bus::kMapView.name;          // map::MapScene, 5 Hz

}  // namespace waymark::console
