#pragma once
// Eight of the evolver's random streams side by side: the mutation's ziggurat normals of eight
// genomes (MapElites::make_genomes), the same numbers as each stream's Rng::normal_zig. Why:
// one normal per parameter per genome was 4-9% of the evolver's CPU (docs/evolver-profile.md),
// one draw at a time, bound by the latency of the xoshiro state update and, once that was
// side by side, by the fast test's branch and the wedges (docs/evolver.md, "The mutation's
// normals").
//
// How, in two passes:
// 1. The eight streams' next draws are made ahead, side by side in the 64-bit lanes of an
//    AVX-512 register (xoshiro256** is integer shifts, rotations and xors, and the
//    multiplications by 5 and 9 as shift + add: exact, the same bits as Rng::next). For every
//    draw the same register also gives the ziggurat's fast test (|u| < ratio[i], the tables
//    gathered) and its value u x[i]; the values are stored stream by stream (an 8 x 8
//    transpose) with a bit per draw saying whether it passed.
// 2. Each stream's draws are then read in order, 56 at a time. A draw that fails the test
//    (the wedges, the tail) takes the next draw as its uniform, so in a run of failing draws
//    every second one starts a wedge: which draws start one follows from the bits alone (a
//    carry trick). The wedges are decided one by one (Rng::wedge_accepts, the one wedge code;
//    the value is the same u x[i]); the draws passing the test and the accepted wedges are
//    packed into the output (compress). A tail (block 0, a variable number of draws) ends the
//    56 and goes through Rng::zig_rest; near the end of the draws made ahead the stream goes
//    on one draw at a time by Rng::zig_normal, and then from an Rng continuing it.
// A stream's draws are used in the same order and by the same tests as by Rng::normal_zig, so
// the numbers are the same. Tests: Rng.EightStreamsGiveEachStreamsZigguratNormals
// (tests/unit/evolver/rng_test.cpp), MapElites.EightStreamBatchIsTheScalarBatch.
#include <algorithm>
#include <array>
#include <cstdint>
#include <cstring>
#include <vector>

#include "evolver/rng.h"

#if defined(__AVX512F__) && defined(__AVX512DQ__)  // DQ: the unsigned 64-bit to double
#include <immintrin.h>
#define EVOLOCO_RNG_LANES 1

namespace evoloco {

class RngLanes8 {
 public:
  static constexpr int kLanes = 8;
  /// spare: draws made ahead beyond one per normal wanted (the wedges and the tail, 2.8% of the
  /// draws, take one to a few more); more than that come from the continued stream.
  explicit RngLanes8(int spare = 16) : spare_(spare) {}

  void set(int lane, const Rng& r) {
    const auto s = r.state();
    for (int k = 0; k < 4; ++k) s_[k][lane] = s[k];
  }

  /// n normal_zig draws of every lane: out[lane * n + j] is lane's j-th. The lanes' streams
  /// are used up (set them again for the next genomes).
  void normals(const ZigguratTables& t, int n, double* out) {
    const int m = (n + spare_ + 7) / 8 * 8;  // draws made ahead per lane, whole transposes
    bits_.resize(static_cast<size_t>(m) * kLanes);
    values_.resize(static_cast<size_t>(m) * kLanes + kLanes);  // + a register's read past the end
    passed_.resize(static_cast<size_t>(m) + 8);                // + a word's read past the end
    make_ahead(t, m);
    for (int l = 0; l < kLanes; ++l) lane_normals(t, n, m, l, out + static_cast<size_t>(l) * n);
  }

 private:
  // Pass 1: m draws of every lane (bits_, interleaved: draw j of lane l at j * kLanes + l),
  // their fast-test values (values_, lane by lane: lane l's draw j at l * m + j) and whether
  // they passed (passed_, lane by lane: byte l * m / 8 + j / 8, bit j % 8).
  void make_ahead(const ZigguratTables& t, int m) {
    __m512i s0 = _mm512_loadu_si512(s_[0]), s1 = _mm512_loadu_si512(s_[1]),
            s2 = _mm512_loadu_si512(s_[2]), s3 = _mm512_loadu_si512(s_[3]);
    const __m512i block_bits = _mm512_set1_epi64(0x7f);
    const __m512d two_pow_m52 = _mm512_set1_pd(0x1.0p-52), one = _mm512_set1_pd(1.0);
    for (int j0 = 0; j0 < m; j0 += 8) {
      __m512d value[8] = {};
      uint64_t passed = 0;  // byte k: draw j0 + k of the 8 lanes
      for (int k = 0; k < 8; ++k) {
        // Rng::next(): rotl(s1 * 5, 7) * 9, then the state update.
        const __m512i r = _mm512_rol_epi64(_mm512_add_epi64(_mm512_slli_epi64(s1, 2), s1), 7);
        const __m512i bits = _mm512_add_epi64(_mm512_slli_epi64(r, 3), r);
        _mm512_storeu_si512(bits_.data() + static_cast<size_t>(j0 + k) * kLanes, bits);
        const __m512i t17 = _mm512_slli_epi64(s1, 17);
        s2 = _mm512_xor_si512(s2, s0);
        s3 = _mm512_xor_si512(s3, s1);
        s1 = _mm512_xor_si512(s1, s2);
        s0 = _mm512_xor_si512(s0, s3);
        s2 = _mm512_xor_si512(s2, t17);
        s3 = _mm512_rol_epi64(s3, 45);
        // Rng::zig_u: 2 (bits >> 11) 2^-53 - 1, every step exact; Rng::zig_block; the fast test.
        const __m512d u = _mm512_sub_pd(
            _mm512_mul_pd(_mm512_cvtepu64_pd(_mm512_srli_epi64(bits, 11)), two_pow_m52), one);
        const __m512i block = _mm512_and_si512(bits, block_bits);
        const __m512d ratio = _mm512_i64gather_pd(block, t.ratio.data(), 8);
        const __m512d edge = _mm512_i64gather_pd(block, t.x.data(), 8);
        passed |= static_cast<uint64_t>(_mm512_cmp_pd_mask(_mm512_abs_pd(u), ratio, _CMP_LT_OQ))
                  << (8 * k);
        value[k] = _mm512_mul_pd(u, edge);
      }
      transpose8x8(value);
      passed = transpose8x8_bits(passed);
      for (int l = 0; l < kLanes; ++l) {
        _mm512_storeu_pd(values_.data() + static_cast<size_t>(l) * m + j0, value[l]);
        passed_[static_cast<size_t>(l) * (m / 8) + j0 / 8] =
            static_cast<uint8_t>(passed >> (8 * l));
      }
    }
    _mm512_storeu_si512(s_[0], s0);  // each stream after its m draws
    _mm512_storeu_si512(s_[1], s1);
    _mm512_storeu_si512(s_[2], s2);
    _mm512_storeu_si512(s_[3], s3);
  }

  // Pass 2: lane l's n normals from its m draws made ahead, then its stream.
  void lane_normals(const ZigguratTables& t, int n, int m, int l, double* out) const {
    constexpr int kWindow = 56;  // draws read at once: a word read at any bit, 8 to spare
    constexpr uint64_t kEven = 0x5555555555555555ull;
    const double* value = values_.data() + static_cast<size_t>(l) * m;
    const uint8_t* passed = passed_.data() + static_cast<size_t>(l) * (m / 8);
    const uint64_t* const bits = bits_.data() + l;  // lane l's draw j: bits[j * kLanes]
    const uint64_t* const end = bits + static_cast<size_t>(m) * kLanes;
    Rng rest = Rng::from_state({s_[0][l], s_[1][l], s_[2][l], s_[3][l]});
    int j = 0, d = 0;  // normals made, draws used
    while (j < n && m - d >= 2) {
      int w = std::min(kWindow, m - d);  // draws d .. d + w - 1, bit k for draw d + k
      uint64_t window = (uint64_t{1} << w) - 1;
      uint64_t word;
      std::memcpy(&word, passed + d / 8, sizeof word);
      const uint64_t failed = ~(word >> (d % 8)) & window;
      // In each run of failed draws, every second one from the run's first starts a wedge or
      // the tail; the one after each start is its uniform. The runs starting on an odd bit are
      // the failed bits that adding their first bit carries through.
      const uint64_t odd_first = failed & ~(failed << 1) & ~kEven;
      const uint64_t odd_runs = failed & ~(failed + odd_first);
      uint64_t starts = (failed & ~odd_runs & kEven) | (odd_runs & ~kEven);
      if ((starts >> (w - 1)) & 1) {  // its uniform is beyond: it starts the next window
        --w;
        window >>= 1;
        starts &= window;
      }
      bool tail = false;
      uint64_t accepted = 0;
      for (uint64_t s = starts; s != 0; s &= s - 1) {
        const int k = __builtin_ctzll(s);
        const int block = Rng::zig_block(bits[static_cast<size_t>(d + k) * kLanes]);
        if (block == 0) {  // the tail takes a variable number of draws: the window ends here
          w = k;
          window = (uint64_t{1} << k) - 1;
          tail = true;
          break;
        }
        const double u = Rng::uniform_of(bits[static_cast<size_t>(d + k + 1) * kLanes]);
        accepted |= static_cast<uint64_t>(Rng::wedge_accepts(t, block, value[d + k], u)) << k;
      }
      const uint64_t emit = ((~failed & ~(starts << 1)) | accepted) & window;
      for (int c = 0; c < w && j < n; c += 8) {
        const auto take = static_cast<__mmask8>(emit >> c);
        const int got = __builtin_popcount(take);
        const __m512d packed = _mm512_maskz_compress_pd(take, _mm512_loadu_pd(value + d + c));
        _mm512_mask_storeu_pd(out + j, static_cast<__mmask8>((1u << std::min(got, n - j)) - 1),
                              packed);
        j += got;
      }
      d += w;
      if (tail && j < n) {
        Ahead src{bits + static_cast<size_t>(d + 1) * kLanes, end, &rest};
        out[j++] = slow(t, bits[static_cast<size_t>(d) * kLanes], src);
        d = static_cast<int>((src.p - bits) / kLanes);
      }
    }
    // The draws made ahead (nearly) used up: one at a time as Rng::zig_normal, then the stream.
    const uint64_t* p = bits + static_cast<size_t>(d) * kLanes;
    for (; j < n; ++j) {
      Ahead src{p, end, &rest};
      out[j] = Rng::zig_normal(t, src);
      p = src.p;
    }
  }

  // r[k] lane l -> r[l] lane k.
  static void transpose8x8(__m512d* r) {
    const __m512d t0 = _mm512_unpacklo_pd(r[0], r[1]), t1 = _mm512_unpackhi_pd(r[0], r[1]);
    const __m512d t2 = _mm512_unpacklo_pd(r[2], r[3]), t3 = _mm512_unpackhi_pd(r[2], r[3]);
    const __m512d t4 = _mm512_unpacklo_pd(r[4], r[5]), t5 = _mm512_unpackhi_pd(r[4], r[5]);
    const __m512d t6 = _mm512_unpacklo_pd(r[6], r[7]), t7 = _mm512_unpackhi_pd(r[6], r[7]);
    const __m512d u0 = _mm512_shuffle_f64x2(t0, t2, 0x88), u1 = _mm512_shuffle_f64x2(t1, t3, 0x88);
    const __m512d u2 = _mm512_shuffle_f64x2(t0, t2, 0xdd), u3 = _mm512_shuffle_f64x2(t1, t3, 0xdd);
    const __m512d u4 = _mm512_shuffle_f64x2(t4, t6, 0x88), u5 = _mm512_shuffle_f64x2(t5, t7, 0x88);
    const __m512d u6 = _mm512_shuffle_f64x2(t4, t6, 0xdd), u7 = _mm512_shuffle_f64x2(t5, t7, 0xdd);
    r[0] = _mm512_shuffle_f64x2(u0, u4, 0x88);
    r[1] = _mm512_shuffle_f64x2(u1, u5, 0x88);
    r[2] = _mm512_shuffle_f64x2(u2, u6, 0x88);
    r[3] = _mm512_shuffle_f64x2(u3, u7, 0x88);
    r[4] = _mm512_shuffle_f64x2(u0, u4, 0xdd);
    r[5] = _mm512_shuffle_f64x2(u1, u5, 0xdd);
    r[6] = _mm512_shuffle_f64x2(u2, u6, 0xdd);
    r[7] = _mm512_shuffle_f64x2(u3, u7, 0xdd);
  }
  // Byte k bit l -> byte l bit k (an 8 x 8 bit matrix transposed by three swaps).
  static uint64_t transpose8x8_bits(uint64_t x) {
    uint64_t t = (x ^ (x >> 7)) & 0x00AA00AA00AA00AAull;
    x ^= t ^ (t << 7);
    t = (x ^ (x >> 14)) & 0x0000CCCC0000CCCCull;
    x ^= t ^ (t << 14);
    t = (x ^ (x >> 28)) & 0x00000000F0F0F0F0ull;
    return x ^ t ^ (t << 28);
  }

  // A stream's draws made ahead (every kLanes-th value from p), then the stream itself.
  struct Ahead {
    const uint64_t* p;
    const uint64_t* end;
    Rng* rest;
    uint64_t next() {
      if (p == end) return rest->next();
      const uint64_t b = *p;
      p += kLanes;
      return b;
    }
  };
  // The rest of a draw that failed the fast test, as Rng::zig_normal goes on.
  __attribute__((noinline)) static double slow(const ZigguratTables& t, uint64_t bits, Ahead& src) {
    double x;
    if (Rng::zig_rest(t, bits, src, x)) return x;
    return Rng::zig_normal(t, src);
  }

  alignas(64) uint64_t s_[4][kLanes] = {};
  int spare_;
  std::vector<uint64_t> bits_;
  std::vector<double> values_;
  std::vector<uint8_t> passed_;
};

}  // namespace evoloco

#endif
