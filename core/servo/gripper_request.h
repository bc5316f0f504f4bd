// What a mission asks of the gripper (servo/mission.h), on its own so the robot's client
// (devices/arcos/robot_client.h) can map it to a GRIPPER command without the mission's headers.
#pragma once

namespace waymark::servo {

enum class GripperRequest { kNone, kOpen, kClose, kLiftUp, kLiftDown };

}  // namespace waymark::servo
