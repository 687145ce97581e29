// The pairwise-distance kernel of core/rqa.cc, compiled once per instruction
// set: rqa.cc includes this file inside a namespace that first defines
//   Vector                 a register of kLanes doubles,
//   Load(p), Broadcast(x)  a vector from p[0 … kLanes), x in every lane,
//   Sub, Mul, Add          lane-wise IEEE operations,
//   LessMask(a, b),        the kLanes bits [a_k < b] and [a_k ≤ b] (false
//   LessEqualMask(a, b)    where a_k is NaN),
// under a `#pragma GCC target` of that instruction set. No header guard: it
// is meant to be included more than once.
//
// Rows i0 … i0 + rows − 1 (rows ≤ kRowBlock) of the upper triangle, words
// [first_word, words), compared with two bounds: bit j of below[r][w] is
// d_ij² < low, of not_above[r][w] d_ij² ≤ high, i = i0 + r, with
// d_ij² = Σ_c (x_cj − x_ci)² summed in the order c = 0, 1, …, dim − 1 — the
// same operations in the same order as the scalar RecomputeSquaredDistance
// and on every instruction set (no fused multiply-add: the build compiles
// with -ffp-contract=off and no operation here is a fused one), so the
// comparisons are the same bits everywhere. The rows of a block share each
// load of the columns' coordinates (the loads, not the arithmetic, bound a
// single row). counts[r] gets the number of bits set in below[r]. The
// caller masks the columns before each row's i + w.
void ClassifyRows(const double* coordinates, std::size_t stride, int dim, int i0, int rows,
                  int first_word, int words, double low, double high, std::uint64_t* const* below,
                  std::uint64_t* const* not_above, std::int64_t* counts) {
  constexpr int kGroups = kWordBits / kLanes;
  const Vector low_v = Broadcast(low), high_v = Broadcast(high);
  for (int r = 0; r < rows; ++r) counts[r] = 0;
  for (int w = first_word; w < words; ++w) {
    std::uint64_t below_bits[kRowBlock] = {}, not_above_bits[kRowBlock] = {};
    for (int g = 0; g < kGroups; ++g) {
      const double* x = coordinates + static_cast<std::size_t>(w) * kWordBits + g * kLanes;
      Vector d[kRowBlock];
      const Vector x0 = Load(x);
      for (int r = 0; r < kRowBlock; ++r) {
        const Vector t = Sub(x0, Broadcast(coordinates[i0 + (r < rows ? r : 0)]));
        d[r] = Mul(t, t);
      }
      for (int c = 1; c < dim; ++c) {
        const std::size_t offset = c * stride;
        const Vector xc = Load(x + offset);
        for (int r = 0; r < kRowBlock; ++r) {
          const Vector t = Sub(xc, Broadcast(coordinates[offset + i0 + (r < rows ? r : 0)]));
          d[r] = Add(d[r], Mul(t, t));
        }
      }
      for (int r = 0; r < kRowBlock; ++r) {
        below_bits[r] |= static_cast<std::uint64_t>(LessMask(d[r], low_v)) << (g * kLanes);
        not_above_bits[r] |= static_cast<std::uint64_t>(LessEqualMask(d[r], high_v))
                             << (g * kLanes);
      }
    }
    for (int r = 0; r < rows; ++r) {
      below[r][w] = below_bits[r];
      not_above[r][w] = not_above_bits[r];
      counts[r] += __builtin_popcountll(below_bits[r]);
    }
  }
}
