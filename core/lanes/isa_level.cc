#include "core/isa_level.h"

namespace atlas {

std::string_view IsaLevelName(IsaLevel level) {
  switch (level) {
    case IsaLevel::kBaseline:
      return "baseline";
    case IsaLevel::kAvx2:
      return "avx2";
    case IsaLevel::kAvx512:
      return "avx512";
  }
  return "";
}

std::optional<IsaLevel> IsaLevelNamed(std::string_view name) {
  for (IsaLevel level : kIsaLevels) {
    if (name == IsaLevelName(level)) return level;
  }
  return std::nullopt;
}

bool CpuRunsIsaLevel(IsaLevel level) {
  switch (level) {
    case IsaLevel::kBaseline:
      return true;
#if defined(__x86_64__)
    case IsaLevel::kAvx2:
      return __builtin_cpu_supports("avx2") && __builtin_cpu_supports("popcnt");
    case IsaLevel::kAvx512:
      return __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512dq") &&
             __builtin_cpu_supports("avx512vl") && __builtin_cpu_supports("popcnt");
#endif
    default:
      return false;
  }
}

}  // namespace atlas
