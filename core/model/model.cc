#include "core/model.h"

#include <cmath>
#include <sstream>

namespace atlas {

bool CheckFinite(double value, const std::string& name, std::string* error) {
  if (std::isfinite(value)) return true;
  if (error != nullptr) {
    *error = name + (std::isnan(value)
                         ? std::string(": must be a number, got nan")
                         : std::string(": must be finite, got ") + (value > 0 ? "inf" : "-inf"));
  }
  return false;
}

bool Body::IsValid(std::string* error) const {
  for (int i = 0; i < 3; ++i) {
    std::ostringstream message;
    if (!std::isfinite(inertia[i]) || !(inertia[i] > 0)) {
      message << "inertia: I" << i + 1 << " = " << inertia[i] << " must be positive and finite";
    } else if (!(inertia[i] >= kBodyScaleMin && inertia[i] <= kBodyScaleMax)) {
      message << "inertia: I" << i + 1 << " = " << inertia[i] << " is outside [" << kBodyScaleMin
              << ", " << kBodyScaleMax << "] (the energy and momenta would overflow)";
    } else {
      continue;
    }
    if (error) *error = message.str();
    return false;
  }
  if (!mu.allFinite()) {
    if (error) *error = "mu: every component must be finite";
    return false;
  }
  if (!(mu.cwiseAbs().maxCoeff() <= kBodyScaleMax)) {
    std::ostringstream message;
    message << "mu: every component must be at most " << kBodyScaleMax
            << " in magnitude (the potential and its torque would overflow)";
    if (error) *error = message.str();
    return false;
  }
  return true;
}

}  // namespace atlas
