// The line count of core/indicators/rqa.cc, compiled once per instruction set (the
// x86-64 baseline has no popcount instruction: libgcc's loop instead), as
// core/rqa_row_kernel.inc is. No header guard: included more than once.
//
// The histograms of the symmetric matrix from its upper triangle alone,
// j ≥ i + window, read row by row (rows i with i + window < n, words from
// (i + window)/64 on, the bits before i + window masked; nothing else of the
// matrix is read, so the lower triangle may hold anything). By symmetry
//   - every diagonal line lies in the upper triangle once (the lower one
//     only mirrors it);
//   - column j of the full matrix is, above the Theiler band, column j of
//     the upper triangle (rows i ≤ j − window) and, below the band, row j of
//     the upper triangle mirrored: its vertical lines and white lines are the
//     runs and gaps of the two, and a gap across the band is not counted
//     because the two are counted apart.
// A run starts where a bit is set and its predecessor (the row before for a
// column, the column before for a row, both for a diagonal) is not, and
// ends where its successor is not: word operations on the rows i − 1, i,
// i + 1 (shifted by one bit for the diagonals); only starts and ends are
// visited, and they touch the per-diagonal and per-column start rows.
// diagonal_start, column_start and column_end hold n ints each (scratch).
void CountUpperLines(const std::uint64_t* bits, std::size_t words_per_row, int n, int window,
                     std::int64_t* diagonal, std::int64_t* vertical, std::int64_t* white,
                     int* diagonal_start, int* column_start, int* column_end,
                     std::int64_t* recurrences) {
  const int words = (n + kWordBits - 1) / kWordBits;
  for (int j = 0; j < n; ++j) column_end[j] = -1;  // no run of column j finished yet
  std::int64_t count = 0;
  // Word `word` of a row whose admissible columns begin at `begin` (zero
  // outside the row or before begin; a null row is empty).
  auto masked = [words](const std::uint64_t* row, int begin, int word) -> std::uint64_t {
    if (row == nullptr || word < 0 || word >= words) return 0;
    const int skip = begin - word * kWordBits;
    if (skip <= 0) return row[word];
    return skip >= kWordBits ? 0 : row[word] & (~0ull << skip);
  };
  for (int i = 0; i + window < n; ++i) {
    const int begin = i + window;
    const std::uint64_t* current = bits + static_cast<std::size_t>(i) * words_per_row;
    const std::uint64_t* previous = i > 0 ? current - words_per_row : nullptr;
    const std::uint64_t* next = begin + 1 < n ? current + words_per_row : nullptr;
    int run_start = 0, run_end = -1;  // the row's run in progress; one past its last finished run
    for (int wd = begin / kWordBits; wd < words; ++wd) {
      const std::uint64_t here = masked(current, begin, wd);
      if (here == 0) continue;
      const int base = wd * kWordBits;
      count += __builtin_popcountll(here);

      // Diagonals: bit j of `before` is R_{i−1, j−1}, of `after` R_{i+1, j+1}.
      const std::uint64_t up = masked(previous, begin - 1, wd);
      const std::uint64_t down = masked(next, begin + 1, wd);
      const std::uint64_t before = (up << 1) | (masked(previous, begin - 1, wd - 1) >> 63);
      const std::uint64_t after = (down >> 1) | (masked(next, begin + 1, wd + 1) << 63);
      const std::uint64_t diagonal_starts = here & ~before;
      const std::uint64_t diagonal_ends = here & ~after;
      diagonal[1] += __builtin_popcountll(diagonal_starts & diagonal_ends);  // isolated points
      for (std::uint64_t s = diagonal_starts & ~diagonal_ends; s != 0; s &= s - 1) {
        diagonal_start[base + __builtin_ctzll(s) - i] = i;
      }
      for (std::uint64_t e = diagonal_ends & ~diagonal_starts; e != 0; e &= e - 1) {
        ++diagonal[i - diagonal_start[base + __builtin_ctzll(e) - i] + 1];
      }

      // Columns of the upper triangle: R_{i−1, j} and R_{i+1, j} (row i + 1
      // begins one column later: column i + window ends here).
      for (std::uint64_t s = here & ~up; s != 0; s &= s - 1) {
        const int j = base + __builtin_ctzll(s);
        if (column_end[j] >= 0) ++white[i - column_end[j]];
        column_start[j] = i;
      }
      for (std::uint64_t e = here & ~down; e != 0; e &= e - 1) {
        const int j = base + __builtin_ctzll(e);
        ++vertical[i - column_start[j] + 1];
        column_end[j] = i + 1;
      }

      // Row i of the upper triangle (column i below the band): its runs
      // across words, in column order (a run of one bit starts, then ends).
      const std::uint64_t carry_in = masked(current, begin, wd - 1) >> 63;
      const std::uint64_t carry_out = masked(current, begin, wd + 1) << 63;
      std::uint64_t starts = here & ~((here << 1) | carry_in);
      std::uint64_t ends = here & ~((here >> 1) | carry_out);
      // The runs alternate start, end, start, end … in column order, so no
      // comparison orders them: a word that begins inside a run (bit 0 and
      // the carry set) first ends it, then each start is followed by its
      // end unless that lies in a later word.
      if ((here & carry_in) != 0 && ends != 0) {
        run_end = base + __builtin_ctzll(ends) + 1;
        ++vertical[run_end - run_start];
        ends &= ends - 1;
      }
      for (; starts != 0; starts &= starts - 1) {
        run_start = base + __builtin_ctzll(starts);
        if (run_end >= 0) ++white[run_start - run_end];
        if (ends != 0) {
          run_end = base + __builtin_ctzll(ends) + 1;
          ++vertical[run_end - run_start];
          ends &= ends - 1;
        }
      }
    }
  }
  *recurrences = count;
}
