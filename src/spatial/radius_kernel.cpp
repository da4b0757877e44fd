#include "spatial/radius_kernel.h"

#include <cstdint>

#include "spatial/distance.h"
#if defined(__x86_64__) || defined(__i386__)
#include <immintrin.h>
#define TOMATO_X86 1
#endif

namespace tomato::spatial {

Index* appendWithinRadius(Real px, Real py, Real pz, Real r2, const Real* xs, const Real* ys, const Real* zs,
                          const Index* ids, Index begin, Index end, Index* dst) {
    Index j = begin;
#if defined(__SSE2__)
    const __m128d vx = _mm_set1_pd(px), vy = _mm_set1_pd(py), vz = _mm_set1_pd(pz), vr = _mm_set1_pd(r2);
    for (; j + 2 <= end; j += 2) {
        const __m128d dx = _mm_sub_pd(vx, _mm_loadu_pd(xs + j));
        const __m128d dy = _mm_sub_pd(vy, _mm_loadu_pd(ys + j));
        const __m128d dz = _mm_sub_pd(vz, _mm_loadu_pd(zs + j));
        const __m128d d2 = _mm_add_pd(_mm_add_pd(_mm_mul_pd(dx, dx), _mm_mul_pd(dy, dy)), _mm_mul_pd(dz, dz));
        const int mask = _mm_movemask_pd(_mm_cmple_pd(d2, vr));
        const Index i0 = ids[j], i1 = ids[j + 1];
        dst[0] = (mask & 1) ? i0 : i1;
        dst[1] = i1;
        dst += (mask & 1) + (mask >> 1);
    }
#endif
    for (; j < end; ++j) {
        *dst = ids[j];
        dst += squaredDistance(px, py, pz, xs[j], ys[j], zs[j]) <= r2;
    }
    return dst;
}

#if defined(TOMATO_X86)
namespace {
// For each 4-bit hit mask, the byte shuffle that packs the hit ids to the front.
struct CompressTable {
    alignas(16) std::uint8_t shuffle[16][16];
    std::uint8_t count[16];
    constexpr CompressTable() : shuffle{}, count{} {
        for (int m = 0; m < 16; ++m) {
            int k = 0;
            for (int lane = 0; lane < 4; ++lane)
                if (m & (1 << lane)) {
                    for (int b = 0; b < 4; ++b) shuffle[m][4 * k + b] = std::uint8_t(4 * lane + b);
                    ++k;
                }
            for (int b = 4 * k; b < 16; ++b) shuffle[m][b] = 0x80;
            count[m] = std::uint8_t(k);
        }
    }
};
constexpr CompressTable kCompress{};

__attribute__((target("avx2"))) Index* appendWithinRadiusAvx2(Real px, Real py, Real pz, Real r2, const Real* xs,
                                                              const Real* ys, const Real* zs, const Index* ids,
                                                              Index begin, Index end, Index* dst) {
    Index j = begin;
    const __m256d vx = _mm256_set1_pd(px), vy = _mm256_set1_pd(py), vz = _mm256_set1_pd(pz),
                  vr = _mm256_set1_pd(r2);
    for (; j + 4 <= end; j += 4) {
        const __m256d dx = _mm256_sub_pd(vx, _mm256_loadu_pd(xs + j));
        const __m256d dy = _mm256_sub_pd(vy, _mm256_loadu_pd(ys + j));
        const __m256d dz = _mm256_sub_pd(vz, _mm256_loadu_pd(zs + j));
        const __m256d d2 =
            _mm256_add_pd(_mm256_add_pd(_mm256_mul_pd(dx, dx), _mm256_mul_pd(dy, dy)), _mm256_mul_pd(dz, dz));
        const int mask = _mm256_movemask_pd(_mm256_cmp_pd(d2, vr, _CMP_LE_OQ));
        const __m128i idv = _mm_loadu_si128(reinterpret_cast<const __m128i*>(ids + j));
        const __m128i packed =
            _mm_shuffle_epi8(idv, _mm_load_si128(reinterpret_cast<const __m128i*>(kCompress.shuffle[mask])));
        _mm_storeu_si128(reinterpret_cast<__m128i*>(dst), packed);
        dst += kCompress.count[mask];
    }
    for (; j < end; ++j) {
        *dst = ids[j];
        dst += squaredDistance(px, py, pz, xs[j], ys[j], zs[j]) <= r2;
    }
    return dst;
}
}  // namespace
#endif

RadiusKernel bestRadiusKernel() {
#if defined(TOMATO_X86)
    if (__builtin_cpu_supports("avx2")) return &appendWithinRadiusAvx2;
#endif
    return &appendWithinRadius;
}

}  // namespace tomato::spatial
