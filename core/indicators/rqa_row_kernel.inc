// The pairwise-distance kernel of core/indicators/rqa.cc, compiled once per instruction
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
// Bit u of the result: column group u0 + u (kGroupPoints columns) lies
// farther than bounds.reach from row group a, with the margins of
// SkipBounds (rqa.cc), for the kLanes groups from u0 (NaN compares false:
// no skip).
inline unsigned FarGroups(const SkipBounds& bounds, int dim, int a, int u0) {
  const double* c = bounds.centers;
  const Vector t0 = Sub(Load(c + u0), Broadcast(c[a]));
  Vector d2 = Mul(t0, t0);
  for (int k = 1; k < dim; ++k) {
    const double* ck = c + static_cast<std::size_t>(k) * bounds.stride;
    const Vector t = Sub(Load(ck + u0), Broadcast(ck[a]));
    d2 = Add(d2, Mul(t, t));
  }
  const Vector s = Add(Load(bounds.radii + u0), Broadcast(bounds.radii[a] + bounds.reach));
  return LessMask(Mul(Mul(s, s), Broadcast(1 + kSkipMargin)), Mul(d2, Broadcast(1 - kSkipMargin)));
}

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
// (i << 32) | j (AppendInside), so that only the < 1 % of pairs inside a
// bracket are touched; `inside` must have room for rows · 64 ·
// (words − first_word) + kAppendLanes more pairs (InsidePairs: rqa.cc). With
// `bounds` non-null, the lanes whose every pair with the block's rows is
// provably above `high` (SkipBounds) are not computed: their bits are zero,
// as the computation would have made them.

// The pairs of word `w` of rows i0 + r with bit j of in[r] set, appended to
// `inside` with their d² as ClassifyRows computed them (distances[r][j]),
// kAppendLanes columns at a time by the level's AppendLanes. Out of line
// and after the word's masks are stored: it runs for a few per cent of the
// words, and the hot loop keeps its registers (every vector register is
// caller-saved, so a call inside it would spill them).
[[gnu::noinline]] void AppendInside(const double (*distances)[kWordBits], int i0, int rows, int w,
                                    const std::uint64_t* in, InsidePairs* inside) {
  constexpr std::uint64_t kChunk = (std::uint64_t{1} << kAppendLanes) - 1;
  double* out_distances = inside->distances;
  std::uint64_t* out_pairs = inside->pairs;
  std::size_t count = inside->count;
  for (int r = 0; r < rows; ++r) {
    const std::uint64_t row =
        (static_cast<std::uint64_t>(i0 + r) << 32) | static_cast<std::uint64_t>(w * kWordBits);
    // Only the chunks with a pair inside.
    for (std::uint64_t left = in[r]; left != 0;) {
      const int first = __builtin_ctzll(left) / kAppendLanes * kAppendLanes;
      count += AppendLanes(&distances[r][first], row + static_cast<std::uint64_t>(first),
                           static_cast<unsigned>((left >> first) & kChunk), out_distances + count,
                           out_pairs + count);
      left &= ~(kChunk << first);
    }
  }
  inside->count = count;
}

void ClassifyRows(const double* coordinates, std::size_t stride, int dim, int i0, int rows,
                  int window, int first_word, int words, double low, double high,
                  std::uint64_t* const* below, std::uint64_t* const* not_above,
                  std::int64_t* counts, InsidePairs* inside, SkipBounds* bounds) {
  constexpr int kGroups = kWordBits / kLanes;
  constexpr int kUnitsPerWord = kWordBits / kGroupPoints;
  // The kernel groups of lanes of a word cover these column groups.
  constexpr int kUnitsPerLaneGroup = kLanes >= kGroupPoints ? kLanes / kGroupPoints : 1;
  static_assert(kRowBlock == 2 * kGroupPoints, "a block of rows is two groups");
  std::int64_t skipped = 0;
  const Vector low_v = Broadcast(low), high_v = Broadcast(high);
  for (int r = 0; r < rows; ++r) counts[r] = 0;
  for (int w = first_word; w < words; ++w) {
    // admissible[r]: the columns j ≥ i + window of this word.
    std::uint64_t admissible[kRowBlock];
    for (int r = 0; r < kRowBlock; ++r) {
      const int skip = i0 + r + window - w * kWordBits;  // columns of this word before i + window
      admissible[r] = skip <= 0 ? ~0ull : skip >= kWordBits ? 0 : ~0ull << skip;
    }
    // far: bit u set where column group u of this word is beyond reach of both row groups.
    unsigned far = 0;
    if (bounds != nullptr) {
      const int a = i0 / kGroupPoints;
      for (int u = 0; u < kUnitsPerWord; u += kLanes) {
        const int u0 = w * kUnitsPerWord + u;
        far |= (FarGroups(*bounds, dim, a, u0) & FarGroups(*bounds, dim, a + 1, u0)) << u;
      }
    }
    std::uint64_t below_bits[kRowBlock] = {}, not_above_bits[kRowBlock] = {};
    alignas(64) double distances[kRowBlock][kWordBits];  // this word's d², for AppendInside
    for (int g = 0; g < kGroups; ++g) {
      const unsigned units = ((1u << kUnitsPerLaneGroup) - 1) << (g * kLanes / kGroupPoints);
      if ((far & units) == units) {
        ++skipped;
        continue;
      }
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
      if (inside != nullptr) {
        for (int r = 0; r < kRowBlock; ++r) Store(&distances[r][g * kLanes], d[r]);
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
      AppendInside(distances, i0, rows, w, in, inside);
    }
  }
  if (bounds != nullptr) bounds->skipped += skipped;
}
