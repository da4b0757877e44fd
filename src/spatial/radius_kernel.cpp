#include "spatial/radius_kernel.h"

#include <cstdint>
#include <utility>
#include <vector>

#include "spatial/distance.h"
#if defined(__x86_64__) || defined(__i386__)
#include <immintrin.h>
#define TOMATO_X86 1
#endif

namespace tomato::spatial {

Index* appendWithinRadius(Real px, Real py, Real pz, Real r2, const Real* xs, const Real* ys,
                          const Real* zs, const Index* ids, const IndexRange* runs, int n_runs,
                          Index* dst) {
#if defined(__SSE2__)
    const __m128d vx = _mm_set1_pd(px), vy = _mm_set1_pd(py), vz = _mm_set1_pd(pz),
                  vr = _mm_set1_pd(r2);
#endif
    for (int run = 0; run < n_runs; ++run) {
        Index j = runs[run].begin;
        const Index end = runs[run].end;
#if defined(__SSE2__)
        for (; j + 2 <= end; j += 2) {
            const __m128d dx = _mm_sub_pd(vx, _mm_loadu_pd(xs + j));
            const __m128d dy = _mm_sub_pd(vy, _mm_loadu_pd(ys + j));
            const __m128d dz = _mm_sub_pd(vz, _mm_loadu_pd(zs + j));
            const __m128d d2 =
                _mm_add_pd(_mm_add_pd(_mm_mul_pd(dx, dx), _mm_mul_pd(dy, dy)), _mm_mul_pd(dz, dz));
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

// Four candidates: d2 <= r2 per lane (and lane in `valid`), hits packed to the front of dst.
__attribute__((target("avx2"), always_inline)) inline Index* fourWithinRadius(
    __m256d vx, __m256d vy, __m256d vz, __m256d vr, __m256d x, __m256d y, __m256d z, __m128i idv,
    int valid, Index* dst) {
    const __m256d dx = _mm256_sub_pd(vx, x);
    const __m256d dy = _mm256_sub_pd(vy, y);
    const __m256d dz = _mm256_sub_pd(vz, z);
    const __m256d d2 = _mm256_add_pd(_mm256_add_pd(_mm256_mul_pd(dx, dx), _mm256_mul_pd(dy, dy)),
                                     _mm256_mul_pd(dz, dz));
    const int mask = _mm256_movemask_pd(_mm256_cmp_pd(d2, vr, _CMP_LE_OQ)) & valid;
    const __m128i packed = _mm_shuffle_epi8(
        idv, _mm_load_si128(reinterpret_cast<const __m128i*>(kCompress.shuffle[mask])));
    _mm_storeu_si128(reinterpret_cast<__m128i*>(dst), packed);
    return dst + kCompress.count[mask];
}

__attribute__((target("avx2"))) Index* appendWithinRadiusAvx2(Real px, Real py, Real pz, Real r2,
                                                              const Real* xs, const Real* ys,
                                                              const Real* zs, const Index* ids,
                                                              const IndexRange* runs, int n_runs,
                                                              Index* dst) {
    const __m256d vx = _mm256_set1_pd(px), vy = _mm256_set1_pd(py), vz = _mm256_set1_pd(pz),
                  vr = _mm256_set1_pd(r2);
    const __m256i lanes64 = _mm256_setr_epi64x(0, 1, 2, 3);
    const __m128i lanes32 = _mm_setr_epi32(0, 1, 2, 3);
    for (int run = 0; run < n_runs; ++run) {
        Index j = runs[run].begin;
        const Index end = runs[run].end;
        for (; j + 4 <= end; j += 4)
            dst = fourWithinRadius(vx, vy, vz, vr, _mm256_loadu_pd(xs + j), _mm256_loadu_pd(ys + j),
                                   _mm256_loadu_pd(zs + j),
                                   _mm_loadu_si128(reinterpret_cast<const __m128i*>(ids + j)), 0xf,
                                   dst);
        if (j < end) {
            // The last 1-3 candidates: masked loads (lanes past `end` are not read, so
            // nothing past the arrays is touched) and the lane mask on the hits.
            const Index left = end - j;
            const __m256i m64 = _mm256_cmpgt_epi64(_mm256_set1_epi64x(left), lanes64);
            const __m128i m32 = _mm_cmpgt_epi32(_mm_set1_epi32(left), lanes32);
            dst = fourWithinRadius(vx, vy, vz, vr, _mm256_maskload_pd(xs + j, m64),
                                   _mm256_maskload_pd(ys + j, m64), _mm256_maskload_pd(zs + j, m64),
                                   _mm_maskload_epi32(ids + j, m32), (1 << left) - 1, dst);
        }
    }
    return dst;
}
// Eight candidates per instruction: the hit mask compresses the ids in a register, and
// the last 1-7 candidates of a run use masked loads and a masked store (no scalar loop,
// nothing read or written past the run or the hits). fp-contract off: a fused
// multiply-add would round differently from squaredDistance().
__attribute__((target("avx512f,avx512vl,popcnt"), optimize("fp-contract=off"))) Index*
appendWithinRadiusAvx512(Real px, Real py, Real pz, Real r2, const Real* xs, const Real* ys,
                         const Real* zs, const Index* ids, const IndexRange* runs, int n_runs,
                         Index* dst) {
    const __m512d vx = _mm512_set1_pd(px), vy = _mm512_set1_pd(py), vz = _mm512_set1_pd(pz),
                  vr = _mm512_set1_pd(r2);
    for (int run = 0; run < n_runs; ++run) {
        Index j = runs[run].begin;
        const Index end = runs[run].end;
        for (; j + 8 <= end; j += 8) {
            const __m512d dx = _mm512_sub_pd(vx, _mm512_loadu_pd(xs + j));
            const __m512d dy = _mm512_sub_pd(vy, _mm512_loadu_pd(ys + j));
            const __m512d dz = _mm512_sub_pd(vz, _mm512_loadu_pd(zs + j));
            const __m512d d2 = _mm512_add_pd(
                _mm512_add_pd(_mm512_mul_pd(dx, dx), _mm512_mul_pd(dy, dy)), _mm512_mul_pd(dz, dz));
            const __mmask8 hit = _mm512_cmp_pd_mask(d2, vr, _CMP_LE_OQ);
            const __m256i idv = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(ids + j));
            _mm256_storeu_si256(reinterpret_cast<__m256i*>(dst),
                                _mm256_maskz_compress_epi32(hit, idv));
            dst += __builtin_popcount(hit);
        }
        if (j < end) {
            const __mmask8 valid = __mmask8((1u << (end - j)) - 1);
            const __m512d dx = _mm512_sub_pd(vx, _mm512_maskz_loadu_pd(valid, xs + j));
            const __m512d dy = _mm512_sub_pd(vy, _mm512_maskz_loadu_pd(valid, ys + j));
            const __m512d dz = _mm512_sub_pd(vz, _mm512_maskz_loadu_pd(valid, zs + j));
            const __m512d d2 = _mm512_add_pd(
                _mm512_add_pd(_mm512_mul_pd(dx, dx), _mm512_mul_pd(dy, dy)), _mm512_mul_pd(dz, dz));
            const __mmask8 hit = _mm512_mask_cmp_pd_mask(valid, d2, vr, _CMP_LE_OQ);
            const __m256i idv = _mm256_maskz_loadu_epi32(valid, ids + j);
            const int count = __builtin_popcount(hit);
            _mm256_mask_storeu_epi32(dst, __mmask8((1u << count) - 1),
                                     _mm256_maskz_compress_epi32(hit, idv));
            dst += count;
        }
    }
    return dst;
}
}  // namespace
#endif

std::vector<std::pair<const char*, RadiusKernel>> radiusKernels() {
    std::vector<std::pair<const char*, RadiusKernel>> k{{"portable", &appendWithinRadius}};
#if defined(TOMATO_X86)
    if (__builtin_cpu_supports("avx2")) k.push_back({"avx2", &appendWithinRadiusAvx2});
    if (__builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512vl") &&
        __builtin_cpu_supports("popcnt"))
        k.push_back({"avx512", &appendWithinRadiusAvx512});
#endif
    return k;
}

RadiusKernel bestRadiusKernel() {
    // Chosen once: the last (fastest) of the kernels this processor runs.
    static const RadiusKernel best = radiusKernels().back().second;
    return best;
}

}  // namespace tomato::spatial
