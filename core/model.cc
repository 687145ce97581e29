#include "core/model.h"

#include <cmath>
#include <sstream>

namespace atlas {

bool Body::IsValid(std::string* error) const {
  for (int i = 0; i < 3; ++i) {
    if (!std::isfinite(inertia[i]) || !(inertia[i] > 0)) {
      std::ostringstream message;
      message << "inertia: I" << i + 1 << " = " << inertia[i] << " must be positive and finite";
      if (error) *error = message.str();
      return false;
    }
  }
  if (!mu.allFinite()) {
    if (error) *error = "mu: every component must be finite";
    return false;
  }
  return true;
}

}  // namespace atlas
