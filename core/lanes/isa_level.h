// The instruction-set levels the binary's vectorised kernels are compiled
// for and pick from at run time: the x86-64 baseline (SSE2), AVX2 and
// AVX-512. Each kernel that dispatches (the batched splitting kernel,
// core/batch.h; RQA's row classifier, core/rqa.h) holds one copy per level
// and computes the same bits on each (the same operations in the same
// order, no fused multiply-add), so the level decides speed, never a result.
//
//   for (atlas::IsaLevel level : atlas::kIsaLevels) {
//     if (atlas::CpuRunsIsaLevel(level)) std::puts(atlas::IsaLevelName(level).data());
//   }
//   // baseline, avx2, avx512 on a CPU with AVX-512
#ifndef ATLAS_CORE_ISA_LEVEL_H_
#define ATLAS_CORE_ISA_LEVEL_H_

#include <optional>
#include <string_view>

namespace atlas {

enum class IsaLevel { kBaseline = 0, kAvx2 = 1, kAvx512 = 2 };

// Lowest first.
inline constexpr IsaLevel kIsaLevels[] = {IsaLevel::kBaseline, IsaLevel::kAvx2, IsaLevel::kAvx512};

// "baseline", "avx2", "avx512".
std::string_view IsaLevelName(IsaLevel level);

// The level of that name, or none.
std::optional<IsaLevel> IsaLevelNamed(std::string_view name);

// Whether this CPU has every instruction the level's kernels use (AVX2 with
// POPCNT; AVX-512 F, DQ and VL with POPCNT). The baseline always; off
// x86-64 only the baseline. Whether a kernel was compiled for the level is
// the kernel's own question (IsaLevelAvailable, RqaLevelAvailable).
bool CpuRunsIsaLevel(IsaLevel level);

}  // namespace atlas

#endif  // ATLAS_CORE_ISA_LEVEL_H_
