#pragma once
// Lanes of floats for the batched evaluator: GCC/Clang vector extensions of kLanes floats
// (one AVX-512 register with -march=native on this machine, AVX or SSE elsewhere) and the few
// functions the SRBD step needs, branch-free, without transcendental library calls:
//
//   vtanh     Eigen's rational approximation for float (within 1e-6 absolute of std::tanh
//             on [-10, 10]: SimdLanes.MathIsAccurate in tests/unit/evolver/batched_evaluator_test)
//   vatan2    Cephes atanf range reduction + polynomial (within 1e-6 rad, the same test)
//   vasin     atan2(x, sqrt((1 - x)(1 + x)))
//   vsqrt     the hardware square root (exact rounding)
//   vrcp      1/x by division (exact rounding)
//
// Arithmetic operators, comparisons (giving VI masks of -1 / 0) and select(mask, a, b) come from
// the vector extensions. Every operation is lane-wise: a lane's result never depends on the
// other lanes, so an episode gives the same numbers whatever lane or thread runs it.
#include <cstdint>
#include <cstring>

#if defined(__x86_64__) || defined(__i386__)
#include <immintrin.h>
#endif

namespace evoloco::simd {

#if defined(__AVX512F__)
inline constexpr int kLanes = 16;
#elif defined(__AVX__)
inline constexpr int kLanes = 8;
#else
inline constexpr int kLanes = 4;
#endif

using VF = float __attribute__((vector_size(4 * kLanes)));
using VI = int32_t __attribute__((vector_size(4 * kLanes)));
using VU = uint32_t __attribute__((vector_size(4 * kLanes)));

inline VF splat(float x) {
  return VF{} + x;
}
inline VI splat_i(int32_t x) {
  return VI{} + x;
}
inline VF select(VI m, VF a, VF b) {
  return m ? a : b;
}
inline VI select(VI m, VI a, VI b) {
  return m ? a : b;
}
inline VF vmin(VF a, VF b) {
  return a < b ? a : b;
}
inline VF vmax(VF a, VF b) {
  return a > b ? a : b;
}
inline VF vabs(VF a) {
  VI bits;
  std::memcpy(&bits, &a, sizeof a);
  bits &= splat_i(0x7fffffff);
  VF r;
  std::memcpy(&r, &bits, sizeof r);
  return r;
}
inline VF to_float(VI a) {
  return __builtin_convertvector(a, VF);
}

inline VF vsqrt(VF x) {
#if defined(__AVX512F__)
  // maskz: _mm512_sqrt_ps trips a false GCC 12 -Wuninitialized
  return reinterpret_cast<VF>(_mm512_maskz_sqrt_ps(0xffff, reinterpret_cast<__m512>(x)));
#elif defined(__AVX__)
  return reinterpret_cast<VF>(_mm256_sqrt_ps(reinterpret_cast<__m256>(x)));
#elif defined(__SSE__)
  return reinterpret_cast<VF>(_mm_sqrt_ps(reinterpret_cast<__m128>(x)));
#else
  VF r;
  for (int l = 0; l < kLanes; ++l) r[l] = __builtin_sqrtf(x[l]);
  return r;
#endif
}

/// Bit l set when lane l of the mask is set.
inline uint32_t lane_bits(VI m) {
#if defined(__AVX512F__)
  const __m512i v = reinterpret_cast<__m512i>(m);
  return _mm512_test_epi32_mask(v, v);
#elif defined(__AVX__)
  return static_cast<uint32_t>(_mm256_movemask_ps(reinterpret_cast<__m256>(m)));
#elif defined(__SSE__)
  return static_cast<uint32_t>(_mm_movemask_ps(reinterpret_cast<__m128>(m)));
#else
  uint32_t b = 0;
  for (int l = 0; l < kLanes; ++l) b |= m[l] ? (1u << l) : 0u;
  return b;
#endif
}

/// tanh: Eigen's generic_fast_tanh_float (odd 13/even 6 rational, clamped where it reaches 1,
/// tanh(x) = x for |x| < 4e-4).
inline VF vtanh(VF a) {
  const VF x = vmax(vmin(a, splat(7.99881172180175781f)), splat(-7.99881172180175781f));
  const VF x2 = x * x;
  VF p = x2 * -2.76076847742355e-16f + 2.00018790482477e-13f;
  p = x2 * p + -8.60467152213735e-11f;
  p = x2 * p + 5.12229709037114e-08f;
  p = x2 * p + 1.48572235717979e-05f;
  p = x2 * p + 6.37261928875436e-04f;
  p = x2 * p + 4.89352455891786e-03f;
  p = x * p;
  VF q = x2 * 1.19825839466702e-06f + 1.18534705686654e-04f;
  q = x2 * q + 2.26843463243900e-03f;
  q = x2 * q + 4.89352518554385e-03f;
  return select(vabs(a) < 0.0004f, a, p / q);
}

/// atan2(y, x) in (-pi, pi]; atan2(0, 0) = 0. Reduces to t = min/max in [0, 1], then (t > tan
/// pi/8) to (t - 1)/(t + 1) + pi/4 in one division, then Cephes atanf's polynomial.
inline VF vatan2(VF y, VF x) {
  const VF ax = vabs(x), ay = vabs(y);
  const VF mn = vmin(ax, ay), mx = vmax(ax, ay);
  const VI big = mn > mx * 0.4142135623730950f;
  const VF num = select(big, mn - mx, mn);
  VF den = select(big, mn + mx, mx);
  den = select(den == 0.0f, splat(1.0f), den);
  const VF t = num / den;
  const VF z = t * t;
  VF r =
      ((8.05374449538e-2f * z - 1.38776856032e-1f) * z + 1.99777106478e-1f) * z - 3.33329491539e-1f;
  r = r * z * t + t;
  r = select(big, r + 0.785398163397448f, r);
  r = select(ay > ax, 1.57079632679490f - r, r);
  r = select(x < 0.0f, 3.14159265358979f - r, r);
  VI ybits;
  std::memcpy(&ybits, &y, sizeof y);
  VI rbits;
  std::memcpy(&rbits, &r, sizeof r);
  rbits ^= ybits & splat_i(static_cast<int32_t>(0x80000000u));  // the sign of y
  std::memcpy(&r, &rbits, sizeof r);
  return r;
}

/// asin(x) for x in [-1, 1].
inline VF vasin(VF x) {
  return vatan2(x, vsqrt(vmax((1.0f - x) * (1.0f + x), VF{})));
}

/// The mixing of noise_hash (core/srbd/perturbation.h) on lanes: h = key ^ step C1 ^ input C2
/// given, the rest here, bit for bit the scalar one.
inline VU noise_hash(VU h) {
  h ^= h >> 16;
  h *= 0x7FEB352Du;
  h ^= h >> 15;
  h *= 0x846CA68Bu;
  h ^= h >> 16;
  return h;
}
/// noise_unit: sqrt(3) (2u - 1), u = (h >> 8) 2^-24 (exact in float).
inline VF noise_unit(VU h) {
  const VI top = reinterpret_cast<VI>(h >> 8);
  return 1.7320508075688772f * (2.0f * (to_float(top) * 0x1.0p-24f) - 1.0f);
}

}  // namespace evoloco::simd
