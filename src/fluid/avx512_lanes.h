#pragma once
// Helpers for the fluid solvers' AVX-512 pair loops (dfsph_pair_loops.cpp,
// sph_pair_loops.cpp): eight neighbour-list entries per step, the last step masked.
// x86 only, for functions compiled with TOMATO_AVX512 and called where
// avx512::supported() holds. No FMA (fp-contract off), so a vector loop's per-pair values
// are its portable twin's exactly; only the order of the sums differs.
#if defined(__x86_64__) || defined(__i386__)
#include <immintrin.h>

#include "core/types.h"

// GCC 12 warns "__Y is (maybe) used uninitialized" inside its own AVX-512 headers (their
// _mm*_undefined_* pass-through operands) once they are inlined: not ours. Only the
// vector loop files include this header.
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#pragma GCC diagnostic ignored "-Wuninitialized"
#define TOMATO_AVX512 \
    __attribute__((target("avx512f,avx512vl,avx512dq,popcnt"), optimize("fp-contract=off")))

namespace tomato::fluid::avx512 {

inline bool supported() {
    return __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512vl") &&
           __builtin_cpu_supports("avx512dq") && __builtin_cpu_supports("popcnt");
}

// Lanes [0, m) of a step that starts at entry c of [c, e).
TOMATO_AVX512 inline __mmask8 laneMask(Index c, Index e) {
    const Index m = e - c;
    return m >= 8 ? __mmask8(0xFF) : __mmask8((1u << m) - 1);
}

// The xyz triples base[3 j[l]], l = 0..7, as x, y, z lanes: eight masked 256-bit loads
// and a transpose in registers (three eight-lane gathers are slower on AMD EPYC).
TOMATO_AVX512 inline void loadTriples(const Real* base, const Index* j, __m512d& x, __m512d& y,
                                      __m512d& z) {
    const __m256i xyz = _mm256_setr_epi64x(-1, -1, -1, 0);
    auto row = [&](int l) { return _mm256_maskload_pd(base + 3 * j[l], xyz); };
    const __m512d t0 =
        _mm512_insertf64x4(_mm512_castpd256_pd512(row(0)), row(4), 1);  // x0 y0 z0 - x4 y4 z4 -
    const __m512d t1 = _mm512_insertf64x4(_mm512_castpd256_pd512(row(1)), row(5), 1);
    const __m512d t2 = _mm512_insertf64x4(_mm512_castpd256_pd512(row(2)), row(6), 1);
    const __m512d t3 = _mm512_insertf64x4(_mm512_castpd256_pd512(row(3)), row(7), 1);
    const __m512d u0 = _mm512_unpacklo_pd(t0, t1),
                  u1 = _mm512_unpackhi_pd(t0, t1);  // x0 x1 z0 z1 .., y0 y1 - -
    const __m512d u2 = _mm512_unpacklo_pd(t2, t3), u3 = _mm512_unpackhi_pd(t2, t3);
    const __m512i lo = _mm512_setr_epi64(0, 1, 8, 9, 4, 5, 12, 13),
                  hi = _mm512_setr_epi64(2, 3, 10, 11, 6, 7, 14, 15);
    x = _mm512_permutex2var_pd(u0, lo, u2), z = _mm512_permutex2var_pd(u0, hi, u2);
    y = _mm512_permutex2var_pd(u1, lo, u3);
}

// The squared norm x^2 + y^2 + z^2, in the portable loops' order.
TOMATO_AVX512 inline __m512d norm2(__m512d x, __m512d y, __m512d z) {
    return _mm512_add_pd(_mm512_add_pd(_mm512_mul_pd(x, x), _mm512_mul_pd(y, y)),
                         _mm512_mul_pd(z, z));
}

}  // namespace tomato::fluid::avx512
#endif
