#include "common/params.h"

#include <algorithm>
#include <cmath>

namespace waymark {

double clampToSpec(const ParamInfo& info, double v) {
  if (!std::isfinite(v)) v = info.min;
  v = std::clamp(v, info.min, info.max);
  if (info.step >= 1.0) v = info.min + std::round((v - info.min) / info.step) * info.step;
  return std::clamp(v, info.min, info.max);
}

}  // namespace waymark
