// libFuzzer: the text a code or an operator hands us: WM: landmark payloads, WMA: action
// payloads, mounts, camera controls, image headers.
#include <cstdint>
#include <string>

#include "camera/capture.h"
#include "camera/image_file.h"
#include "loc/camera_model.h"
#include "loc/landmark.h"
#include "servo/action_payload.h"

using namespace waymark;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  loc::LandmarkPayload lp;
  if (loc::parseLandmarkPayload(text, lp)) {
    // A payload we accept must read back as itself.
    loc::LandmarkPayload again;
    if (!loc::parseLandmarkPayload(loc::formatLandmarkPayload(lp), again) || again.id != lp.id)
      __builtin_trap();
  }
  static loc::LandmarkMap map;
  (void)loc::resolveLandmark(text, &map);
  (void)loc::resolveLandmark(text, nullptr);
  servo::ActionPayload ap;
  (void)servo::parseActionPayload(text, {-5, -5, 10, 10}, ap);
  loc::Mount m;
  (void)loc::parseMount(text, m);
  dev::CameraControls cc;
  (void)dev::parseCameraControls(text, cc);
  int w, h;
  (void)dev::peekImageSize(text, w, h);
  return 0;
}
