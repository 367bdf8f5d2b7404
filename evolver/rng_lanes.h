#pragma once
// Eight of the evolver's random streams side by side: the mutation's ziggurat normals of eight
// genomes (MapElites::make_genomes), the same numbers as each stream's Rng::normal_zig. Why:
// one normal per parameter per genome was 4-9% of the evolver's CPU (docs/evolver-profile.md),
// one draw at a time, bound by the latency of the xoshiro state update.
//
// How: the eight streams' next draws are made ahead, side by side in the 64-bit lanes of an
// AVX-512 register (xoshiro256** is integer shifts, rotations and xors, and the
// multiplications by 5 and 9 as shift + add: exact, the same bits as Rng::next). Then each
// stream's normals are drawn by Rng::zig_normal, the one ziggurat code, from its draws in that
// buffer in order and, should a stream need more than were made (the wedges and the tail take
// extra draws), from an Rng continuing the stream after them. A stream's draws are used in
// the same order as by Rng::normal_zig, so the numbers are the same. Test:
// MapElites.EightStreamBatchIsTheScalarBatch (tests/unit/evolver/map_elites_test.cpp).
#include <array>
#include <cstdint>
#include <vector>

#include "evolver/rng.h"

#if defined(__AVX512F__)
#include <immintrin.h>
#define EVOLOCO_RNG_LANES 1

namespace evoloco {

class RngLanes8 {
 public:
  static constexpr int kLanes = 8;
  /// spare: draws made ahead beyond one per normal wanted (the wedges and the tail, 2.8% of the
  /// draws, take one to a few more); more than that come from the continued stream.
  explicit RngLanes8(int spare = 32) : spare_(spare) {}

  void set(int lane, const Rng& r) {
    const auto s = r.state();
    for (int k = 0; k < 4; ++k) s_[k][lane] = s[k];
  }

  /// n normal_zig draws of every lane: out[lane * n + j] is lane's j-th. The lanes' streams
  /// are used up (set them again for the next genomes).
  void normals(const ZigguratTables& t, int n, double* out) {
    const int m = n + spare_;
    bits_.resize(static_cast<size_t>(m) * kLanes);
    __m512i s0 = _mm512_loadu_si512(s_[0]), s1 = _mm512_loadu_si512(s_[1]),
            s2 = _mm512_loadu_si512(s_[2]), s3 = _mm512_loadu_si512(s_[3]);
    for (int j = 0; j < m; ++j) {
      // Rng::next(): rotl(s1 * 5, 7) * 9, then the state update.
      const __m512i r = _mm512_rol_epi64(_mm512_add_epi64(_mm512_slli_epi64(s1, 2), s1), 7);
      _mm512_storeu_si512(bits_.data() + static_cast<size_t>(j) * kLanes,
                          _mm512_add_epi64(_mm512_slli_epi64(r, 3), r));
      const __m512i t17 = _mm512_slli_epi64(s1, 17);
      s2 = _mm512_xor_si512(s2, s0);
      s3 = _mm512_xor_si512(s3, s1);
      s1 = _mm512_xor_si512(s1, s2);
      s0 = _mm512_xor_si512(s0, s3);
      s2 = _mm512_xor_si512(s2, t17);
      s3 = _mm512_rol_epi64(s3, 45);
    }
    _mm512_storeu_si512(s_[0], s0);  // each stream after its m draws
    _mm512_storeu_si512(s_[1], s1);
    _mm512_storeu_si512(s_[2], s2);
    _mm512_storeu_si512(s_[3], s3);
    for (int l = 0; l < kLanes; ++l) {
      // The read position in a register (the slow path gets a copy and hands it back): kept
      // in memory, its store and reload each draw bounded the loop.
      const uint64_t* p = bits_.data() + l;
      const uint64_t* const end = p + static_cast<size_t>(m) * kLanes;
      Rng rest = Rng::from_state({s_[0][l], s_[1][l], s_[2][l], s_[3][l]});
      double* o = out + static_cast<size_t>(l) * n;
      for (int j = 0; j < n; ++j) {
        if (p == end) {  // made-ahead draws used up: the stream goes on
          o[j] = Rng::zig_normal(t, rest);
          continue;
        }
        // Rng::zig_normal's fast path, inline; the rest out of line.
        const uint64_t bits = *p;
        p += kLanes;
        const double u = Rng::zig_u(bits);
        const int i = Rng::zig_block(bits);
        if (std::fabs(u) < t.ratio[i]) {
          o[j] = u * t.x[i];
        } else {
          Ahead src{p, end, &rest};
          o[j] = slow(t, bits, src);
          p = src.p;
        }
      }
    }
  }

 private:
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
};

}  // namespace evoloco

#endif
