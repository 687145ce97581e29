// The pairwise-distance kernel of core/rqa.cc, compiled once per instruction
// set: rqa.cc includes this file inside a namespace that first defines
//   Vector                 a register of kLanes doubles,
//   Load(p), Broadcast(x)  a vector from p[0 … kLanes), x in every lane,
//   Store(p, v)            v into p[0 … kLanes),
//   Sub, Mul, Add          lane-wise IEEE operations,
//   LessMask(a, b),        the kLanes bits [a_k < b] and [a_k ≤ b] (false
//   LessEqualMask(a, b)    where a_k is NaN),
// under a `#pragma GCC target` of that instruction set. No header guard: it
// is meant to be included more than once.
//
// Rows i0 … i0 + rows − 1 (rows ≤ kRowBlock) of the upper triangle, words
// [first_word, words), compared with two bounds: bit j of below[r][w] is
// d_ij² < low, of not_above[r][w] d_ij² ≤ high, i = i0 + r, for the
// admissible columns j ≥ i + window (the bits before are written zero), with
// d_ij² = Σ_c (x_cj − x_ci)² summed in the order c = 0, 1, …, dim − 1 — the
// same operations in the same order as the scalar RecomputeSquaredDistance
// and on every instruction set (no fused multiply-add: the build compiles
// with -ffp-contract=off and no operation here is a fused one), so the
// comparisons are the same bits everywhere. The rows of a block share each
// load of the columns' coordinates (the loads, not the arithmetic, bound a
// single row). counts[r] gets the number of bits of below[r]. below and
// not_above may be null (not stored). With `inside` non-null, every
// admissible pair with low ≤ d² ≤ high is appended to it, its d² and
// (i << 32) | j (AppendInside), so that only the ~1 % of pairs inside a
// bracket are touched one by one; `inside` must have room for
// rows · 64 · (words − first_word) more pairs (InsidePairs: rqa.cc).

// The pairs of word `w` of rows i0 + r with bit j of in[r] set, appended to
// `inside` with their d², recomputed a group of kLanes columns at a time by
// the very operations of ClassifyRows (so to the bit the value it compared).
// Out of line and after the word's masks are stored: it runs for a few per
// cent of the words, and the hot loop keeps its registers (every vector
// register is caller-saved, so a call inside it would spill them).
[[gnu::noinline]] void AppendInside(const double* coordinates, std::size_t stride, int dim,
                                    int i0, int rows, int w, const std::uint64_t* in,
                                    InsidePairs* inside) {
  constexpr std::uint64_t kGroupMask = (std::uint64_t{1} << kLanes) - 1;
  double* distances = inside->distances;
  std::uint64_t* pairs = inside->pairs;
  std::size_t count = inside->count;
  for (int r = 0; r < rows; ++r) {
    for (std::uint64_t left = in[r]; left != 0;) {
      const int first = __builtin_ctzll(left) / kLanes * kLanes;  // the group's first lane
      unsigned group = static_cast<unsigned>((left >> first) & kGroupMask);
      left &= ~(kGroupMask << first);
      const double* x = coordinates + static_cast<std::size_t>(w) * kWordBits + first;
      Vector t = Sub(Load(x), Broadcast(coordinates[i0 + r]));
      Vector d = Mul(t, t);
      for (int c = 1; c < dim; ++c) {
        const std::size_t offset = c * stride;
        t = Sub(Load(x + offset), Broadcast(coordinates[offset + i0 + r]));
        d = Add(d, Mul(t, t));
      }
      alignas(64) double lanes[kLanes];
      Store(lanes, d);
      const std::uint64_t pair = (static_cast<std::uint64_t>(i0 + r) << 32) |
                                 static_cast<std::uint64_t>(w * kWordBits + first);
      for (; group != 0; group &= group - 1) {
        const int lane = __builtin_ctz(group);
        distances[count] = lanes[lane];
        pairs[count] = pair + static_cast<std::uint64_t>(lane);
        ++count;
      }
    }
  }
  inside->count = count;
}

void ClassifyRows(const double* coordinates, std::size_t stride, int dim, int i0, int rows,
                  int window, int first_word, int words, double low, double high,
                  std::uint64_t* const* below, std::uint64_t* const* not_above,
                  std::int64_t* counts, InsidePairs* inside) {
  constexpr int kGroups = kWordBits / kLanes;
  const Vector low_v = Broadcast(low), high_v = Broadcast(high);
  for (int r = 0; r < rows; ++r) counts[r] = 0;
  for (int w = first_word; w < words; ++w) {
    // admissible[r]: the columns j ≥ i + window of this word.
    std::uint64_t admissible[kRowBlock];
    for (int r = 0; r < kRowBlock; ++r) {
      const int skip = i0 + r + window - w * kWordBits;  // columns of this word before i + window
      admissible[r] = skip <= 0 ? ~0ull : skip >= kWordBits ? 0 : ~0ull << skip;
    }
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
    std::uint64_t in[kRowBlock];
    std::uint64_t any_inside = 0;
    for (int r = 0; r < rows; ++r) {
      const std::uint64_t below_word = below_bits[r] & admissible[r];
      const std::uint64_t not_above_word = not_above_bits[r] & admissible[r];
      if (below != nullptr) below[r][w] = below_word;
      if (not_above != nullptr) not_above[r][w] = not_above_word;
      counts[r] += __builtin_popcountll(below_word);
      in[r] = not_above_word & ~below_word;
      any_inside |= in[r];
    }
    if (inside != nullptr && any_inside != 0) {
      AppendInside(coordinates, stride, dim, i0, rows, w, in, inside);
    }
  }
}
