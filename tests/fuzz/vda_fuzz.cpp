// libFuzzer: what a master control (or anyone on the broker) sends a VDA 5050 vehicle: the bytes
// as an order and as instant actions, to a vehicle that may already hold an order. Whatever
// comes, the vehicle's state stays one JSON object with the standard's fields.
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>

#include "fleet/vda5050.h"

using namespace waymark;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  fleet::VdaVehicle v({});
  fleet::VehicleSense s;
  s.pose_valid = true;
  s.link_ok = true;
  s.x = 1;
  s.y = 1;
  fleet::VehicleCommands c;
  // A vehicle with an order under way, then the input as an update, a new order, instant actions.
  v.onOrder(
      R"({"orderId":"o","orderUpdateId":0,"nodes":[{"nodeId":"a","sequenceId":0,"released":true,)"
      R"("nodePosition":{"x":1,"y":1,"mapId":"default"},"actions":[]},{"nodeId":"b","sequenceId":2,)"
      R"("released":true,"nodePosition":{"x":2,"y":1,"mapId":"default"},"actions":[{"actionType":)"
      R"("pick","actionId":"p","blockingType":"HARD"}]}],"edges":[{"edgeId":"e","sequenceId":1,)"
      R"("released":true,"startNodeId":"a","endNodeId":"b","actions":[]}]})",
      s, c);
  v.onOrder(text, s, c);
  v.onInstantActions(text, s, c);
  for (int i = 0; i < 3; ++i) {
    s.t += 0.1;
    v.tick(s, c);
  }
  const nlohmann::json st = nlohmann::json::parse(v.state(s, 0), nullptr, false);
  if (st.is_discarded() || !st.is_object() || !st.contains("nodeStates") ||
      !st.contains("actionStates") || !st.contains("errors"))
    __builtin_trap();
  return 0;
}
