// Lanes: the value type of the batched kernels. A `Lanes<V, P>` is P native
// SIMD vectors V of doubles (GCC vector extensions) taken together as one
// value of P·width(V) lanes; arithmetic acts lane-wise, each operation on all
// P vectors before the next one, so that P independent dependency chains
// interleave and hide the latency of a step. Plain `double` is the one-lane
// case: every function below has a `double` overload, so a kernel written
// once, templated on its lane type T, runs as the scalar path (T = double)
// and as the batched path (T = Lanes<…>) with the very same operations in
// the same order. IEEE +, −, ×, ÷ and √ are correctly rounded, so lane k of
// the batch is bitwise the scalar result for the same input — on every
// instruction-set level — as long as nothing contracts a·b + c into an FMA
// (the project builds with -ffp-contract=off); core/lane_math.h gives the
// project's own sine, cosine and logarithm, written on these primitives.
//
//   using T = atlas::lanes::Lanes<atlas::lanes::Vector4, 2>;   // 8 lanes
//   const double values[8] = {-3, -2, -1, 0, 1, 2, 3, 4};
//   double out[8];
//   T x = T::Load(values);              // values[0..7]
//   T y = atlas::lanes::Select(x < 0.0, -x, x) * 0.5 + 1.0;
//   y.Store(out);
//
// Masks are the comparisons' results; `AnyOf` and `AllOf` reduce them, and
// `Select(mask, a, b)` is the lane-wise `mask ? a : b`.
#ifndef ATLAS_CORE_LANES_H_
#define ATLAS_CORE_LANES_H_

#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>

#if defined(__SSE2__)
#include <immintrin.h>
#endif

// Everything here is compiled once per instruction-set level (one
// translation unit per level, see core/CMakeLists.txt); the inline namespace
// gives each level's copies their own symbols, so the linker never merges an
// AVX-512 instance of an inline function into the baseline code.
#if defined(__AVX512F__)
#define ATLAS_LANES_ISA isa_avx512
#elif defined(__AVX2__)
#define ATLAS_LANES_ISA isa_avx2
#else
#define ATLAS_LANES_ISA isa_baseline
#endif

namespace atlas::lanes {
inline namespace ATLAS_LANES_ISA {

// Native vectors of 2, 4 and 8 doubles and the matching integer vectors.
typedef double Vector2 __attribute__((vector_size(16)));
typedef double Vector4 __attribute__((vector_size(32)));
typedef double Vector8 __attribute__((vector_size(64)));
typedef std::int64_t Mask2 __attribute__((vector_size(16)));
typedef std::int64_t Mask4 __attribute__((vector_size(32)));
typedef std::int64_t Mask8 __attribute__((vector_size(64)));
typedef std::uint64_t Bits2 __attribute__((vector_size(16)));
typedef std::uint64_t Bits4 __attribute__((vector_size(32)));
typedef std::uint64_t Bits8 __attribute__((vector_size(64)));

template <typename V>
struct VectorTraits;
template <>
struct VectorTraits<Vector2> {
  static constexpr int kWidth = 2;
  using Mask = Mask2;
  using Bits = Bits2;
};
template <>
struct VectorTraits<Vector4> {
  static constexpr int kWidth = 4;
  using Mask = Mask4;
  using Bits = Bits4;
};
template <>
struct VectorTraits<Vector8> {
  static constexpr int kWidth = 8;
  using Mask = Mask8;
  using Bits = Bits8;
};

// √ of a native vector: the instruction of the level this file is compiled
// for (all correctly rounded), or one lane at a time. (Templates, so that a
// translation unit compiled for a lower level never sees the wider types.)
template <typename V>
V VectorSqrt(V x) {
#if defined(__AVX512F__)
  if constexpr (sizeof(V) == 64) return _mm512_maskz_sqrt_pd(0xFF, x);  // no undefined source
#endif
#if defined(__AVX__)
  if constexpr (sizeof(V) == 32) return _mm256_sqrt_pd(x);
#endif
#if defined(__SSE2__)
  if constexpr (sizeof(V) == 16) return _mm_sqrt_pd(x);
#endif
  V r;
  for (int i = 0; i < VectorTraits<V>::kWidth; ++i) r[i] = __builtin_sqrt(x[i]);
  return r;
}

// Whether any lane of a mask is set.
template <typename M>
bool VectorAny(M m) {
#if defined(__AVX512F__)
  if constexpr (sizeof(M) == 64) {
    return _mm512_test_epi64_mask(reinterpret_cast<__m512i>(m), reinterpret_cast<__m512i>(m)) != 0;
  }
#endif
#if defined(__AVX__)
  if constexpr (sizeof(M) == 32) return _mm256_movemask_pd(reinterpret_cast<__m256d>(m)) != 0;
#endif
#if defined(__SSE2__)
  if constexpr (sizeof(M) == 16) return _mm_movemask_pd(reinterpret_cast<__m128d>(m)) != 0;
#endif
  std::int64_t any = 0;
  for (std::size_t i = 0; i < sizeof(M) / 8; ++i) any |= m[i];
  return any != 0;
}

template <typename V, int P>
struct LaneMask {
  using M = typename VectorTraits<V>::Mask;
  M m[P];

  LaneMask() = default;
  explicit LaneMask(bool all) {
    for (int p = 0; p < P; ++p) m[p] = M{} + (all ? -1 : 0);
  }

  friend LaneMask operator&(const LaneMask& a, const LaneMask& b) {
    LaneMask r;
    for (int p = 0; p < P; ++p) r.m[p] = a.m[p] & b.m[p];
    return r;
  }
  friend LaneMask operator|(const LaneMask& a, const LaneMask& b) {
    LaneMask r;
    for (int p = 0; p < P; ++p) r.m[p] = a.m[p] | b.m[p];
    return r;
  }
  friend LaneMask operator!(const LaneMask& a) {
    LaneMask r;
    for (int p = 0; p < P; ++p) r.m[p] = ~a.m[p];
    return r;
  }
  bool lane(int k) const {
    constexpr int w = VectorTraits<V>::kWidth;
    return m[k / w][k % w] != 0;
  }
  void set_lane(int k, bool on) {
    constexpr int w = VectorTraits<V>::kWidth;
    m[k / w][k % w] = on ? -1 : 0;
  }
};

// Raw bit patterns of the lanes (for the exponent of the logarithm).
template <typename V, int P>
struct LaneBits {
  using B = typename VectorTraits<V>::Bits;
  B b[P];

  friend LaneBits operator&(const LaneBits& x, std::uint64_t y) {
    LaneBits r;
    for (int p = 0; p < P; ++p) r.b[p] = x.b[p] & y;
    return r;
  }
  friend LaneBits operator|(const LaneBits& x, std::uint64_t y) {
    LaneBits r;
    for (int p = 0; p < P; ++p) r.b[p] = x.b[p] | y;
    return r;
  }
  friend LaneBits operator^(const LaneBits& x, std::uint64_t y) {
    LaneBits r;
    for (int p = 0; p < P; ++p) r.b[p] = x.b[p] ^ y;
    return r;
  }
  friend LaneBits operator+(const LaneBits& x, std::uint64_t y) {
    LaneBits r;
    for (int p = 0; p < P; ++p) r.b[p] = x.b[p] + y;
    return r;
  }
  friend LaneBits operator+(const LaneBits& x, const LaneBits& y) {
    LaneBits r;
    for (int p = 0; p < P; ++p) r.b[p] = x.b[p] + y.b[p];
    return r;
  }
  friend LaneBits operator|(const LaneBits& x, const LaneBits& y) {
    LaneBits r;
    for (int p = 0; p < P; ++p) r.b[p] = x.b[p] | y.b[p];
    return r;
  }
  friend LaneBits operator>>(const LaneBits& x, int s) {
    LaneBits r;
    for (int p = 0; p < P; ++p) r.b[p] = x.b[p] >> s;
    return r;
  }
  friend LaneBits operator<<(const LaneBits& x, int s) {
    LaneBits r;
    for (int p = 0; p < P; ++p) r.b[p] = x.b[p] << s;
    return r;
  }
  friend LaneBits operator^(const LaneBits& x, const LaneBits& y) {
    LaneBits r;
    for (int p = 0; p < P; ++p) r.b[p] = x.b[p] ^ y.b[p];
    return r;
  }
};

template <typename V, int P>
struct Lanes {
  static constexpr int kWidth = VectorTraits<V>::kWidth * P;
  using Mask = LaneMask<V, P>;
  using Bits = LaneBits<V, P>;

  V v[P];

  Lanes() = default;
  // Broadcast.
  Lanes(double x) {  // NOLINT(google-explicit-constructor): lanes mix with constants
    for (int p = 0; p < P; ++p) v[p] = V{} + x;
  }

  static Lanes Load(const double* from) {
    Lanes r;
    std::memcpy(r.v, from, sizeof r.v);
    return r;
  }
  void Store(double* to) const { std::memcpy(to, v, sizeof v); }
  double lane(int k) const {
    constexpr int w = VectorTraits<V>::kWidth;
    return v[k / w][k % w];
  }
  void set_lane(int k, double x) {
    constexpr int w = VectorTraits<V>::kWidth;
    v[k / w][k % w] = x;
  }

#define ATLAS_LANES_BINARY(op)                               \
  friend Lanes operator op(const Lanes& a, const Lanes& b) { \
    Lanes r;                                                 \
    for (int p = 0; p < P; ++p) r.v[p] = a.v[p] op b.v[p];   \
    return r;                                                \
  }                                                          \
  friend Lanes operator op(const Lanes& a, double b) {       \
    Lanes r;                                                 \
    for (int p = 0; p < P; ++p) r.v[p] = a.v[p] op b;        \
    return r;                                                \
  }                                                          \
  friend Lanes operator op(double a, const Lanes& b) {       \
    Lanes r;                                                 \
    for (int p = 0; p < P; ++p) r.v[p] = a op b.v[p];        \
    return r;                                                \
  }                                                          \
  Lanes& operator op##=(const Lanes& b) { return *this = *this op b; }
  ATLAS_LANES_BINARY(+)
  ATLAS_LANES_BINARY(-)
  ATLAS_LANES_BINARY(*)
  ATLAS_LANES_BINARY(/)
#undef ATLAS_LANES_BINARY

  friend Lanes operator-(const Lanes& a) {
    Lanes r;
    for (int p = 0; p < P; ++p) r.v[p] = -a.v[p];
    return r;
  }

#define ATLAS_LANES_COMPARE(op)                              \
  friend Mask operator op(const Lanes& a, const Lanes& b) {  \
    Mask r;                                                  \
    for (int p = 0; p < P; ++p) r.m[p] = a.v[p] op b.v[p];   \
    return r;                                                \
  }                                                          \
  friend Mask operator op(const Lanes& a, double b) {        \
    Mask r;                                                  \
    for (int p = 0; p < P; ++p) r.m[p] = a.v[p] op(V{} + b); \
    return r;                                                \
  }
  ATLAS_LANES_COMPARE(<)
  ATLAS_LANES_COMPARE(<=)
  ATLAS_LANES_COMPARE(>)
  ATLAS_LANES_COMPARE(>=)
  ATLAS_LANES_COMPARE(==)
  ATLAS_LANES_COMPARE(!=)
#undef ATLAS_LANES_COMPARE
};

// ---- The primitives, for plain doubles and for lanes. ----

inline double Sqrt(double x) { return std::sqrt(x); }
inline double Abs(double x) { return std::fabs(x); }
inline double Select(bool m, double a, double b) { return m ? a : b; }
inline bool AnyOf(bool m) { return m; }
inline bool AllOf(bool m) { return m; }
inline std::uint64_t BitsOf(double x) { return std::bit_cast<std::uint64_t>(x); }
inline double FromBits(std::uint64_t b) { return std::bit_cast<double>(b); }
// x ≠ x is the NaN test; |x| < ∞ excludes ±∞ and NaN.
inline bool IsFinite(double x) { return std::fabs(x) < HUGE_VAL; }
inline bool NonZero(std::uint64_t b) { return b != 0; }

template <typename V, int P>
Lanes<V, P> Sqrt(const Lanes<V, P>& x) {
  Lanes<V, P> r;
  for (int p = 0; p < P; ++p) r.v[p] = VectorSqrt(x.v[p]);
  return r;
}
template <typename V, int P>
typename Lanes<V, P>::Bits BitsOf(const Lanes<V, P>& x) {
  typename Lanes<V, P>::Bits r;
  for (int p = 0; p < P; ++p) r.b[p] = (typename VectorTraits<V>::Bits)x.v[p];  // a bit cast
  return r;
}
template <typename V, int P>
Lanes<V, P> FromBits(const LaneBits<V, P>& b) {
  Lanes<V, P> r;
  for (int p = 0; p < P; ++p) r.v[p] = (V)b.b[p];  // a bit cast
  return r;
}
// Clears the sign bit, as std::fabs does.
template <typename V, int P>
Lanes<V, P> Abs(const Lanes<V, P>& x) {
  return FromBits<V, P>(BitsOf(x) & 0x7fffffffffffffffULL);
}
template <typename V, int P>
Lanes<V, P> Select(const LaneMask<V, P>& m, const Lanes<V, P>& a, const Lanes<V, P>& b) {
  Lanes<V, P> r;
  for (int p = 0; p < P; ++p) r.v[p] = m.m[p] ? a.v[p] : b.v[p];
  return r;
}
template <typename V, int P>
bool AnyOf(const LaneMask<V, P>& m) {
  typename VectorTraits<V>::Mask any = m.m[0];
  for (int p = 1; p < P; ++p) any |= m.m[p];
  return VectorAny(any);
}
template <typename V, int P>
bool AllOf(const LaneMask<V, P>& m) {
  return !AnyOf(!m);
}
template <typename V, int P>
LaneMask<V, P> IsFinite(const Lanes<V, P>& x) {
  return Abs(x) < HUGE_VAL;
}
// Lanes whose bits are not all zero.
template <typename V, int P>
LaneMask<V, P> NonZero(const LaneBits<V, P>& b) {
  LaneMask<V, P> r;
  for (int p = 0; p < P; ++p) r.m[p] = b.b[p] != 0;
  return r;
}

// The mask type of a lane type: bool for double.
template <typename T>
struct MaskOf {
  using type = typename T::Mask;
};
template <>
struct MaskOf<double> {
  using type = bool;
};
template <typename T>
using Mask = typename MaskOf<T>::type;

// Lanes in one value of type T.
template <typename T>
inline constexpr int kWidthOf = T::kWidth;
template <>
inline constexpr int kWidthOf<double> = 1;

// Lane k of a value, for either kind.
inline double LaneOf(double x, int) { return x; }
template <typename V, int P>
double LaneOf(const Lanes<V, P>& x, int k) {
  return x.lane(k);
}
inline bool LaneOf(bool m, int) { return m; }
template <typename V, int P>
bool LaneOf(const LaneMask<V, P>& m, int k) {
  return m.lane(k);
}

}  // namespace ATLAS_LANES_ISA
}  // namespace atlas::lanes

#endif  // ATLAS_CORE_LANES_H_
