// The console's views on its bus: what each service shows the operator of itself (the window's
// panels subscribe to them, as a network bridge could). They are kState messages (a topic's latest
// value, bus.h) with the console's own snapshot types; a recording leaves them out, because every
// stream they are made of is recorded on its own topic.
#pragma once

namespace waymark::console {

constexpr const char* kViewPrefix = "/console/";
constexpr const char* kCameraViewTopic = "/console/camera";    // CameraSnapshot: the displayed camera
constexpr const char* kRobotViewTopic = "/console/robot";      // RobotSnapshot
constexpr const char* kLaserViewTopic = "/console/laser";      // LaserSnapshot
constexpr const char* kMissionViewTopic = "/console/mission";  // MissionSnapshot
constexpr const char* kMapViewTopic = "/console/map";          // map::MapScene, 5 Hz

}  // namespace waymark::console
