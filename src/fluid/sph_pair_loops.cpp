#include "fluid/sph_pair_loops.h"

#include <cmath>

#include "fluid/kernels.h"
#if defined(__x86_64__) || defined(__i386__)
#include "fluid/avx512_lanes.h"
#define TOMATO_X86 1
#endif

namespace tomato::fluid {
namespace {

inline Real poly6(const SphConstants& k, Real r2) {  // Poly6Kernel::W
    if (r2 >= k.h2) return 0;
    const Real d = k.h2 - r2;
    return k.poly6 * d * d * d;
}

Real densityPortable(Index i, Index n, const Index* idx, Index b, Index e, const Real* x,
                     const Real* mass, const SphConstants& k, bool* boundary) {
    const Real* xi = x + 3 * i;
    Real rho = 0;
    bool any = false;
    for (Index c = b; c < e; ++c) {
        const Index j = idx[c];
        if (j >= n) {
            any = true;
            continue;
        }
        const Real* xj = x + 3 * j;
        const Real rx = xi[0] - xj[0], ry = xi[1] - xj[1], rz = xi[2] - xj[2];
        rho += mass[j] * poly6(k, rx * rx + ry * ry + rz * rz);
    }
    *boundary = any;
    return rho;
}

template <bool Xsph>
void forcesPortableT(Index i, Index n, const Index* idx, Index b, Index e, const Real* x,
                     const Real* v, const Real* mass, const Real* mr, const Real* pr2,
                     const Real* rho, const SphConstants& k, Real* ap, Real* av, Real* dv) {
    const Real* xi = x + 3 * i;
    const Real* vi = v + 3 * i;
    const Real pi = pr2[i];
    Real a[3] = {0, 0, 0}, w[3] = {0, 0, 0}, d[3] = {0, 0, 0};
    for (Index c = b; c < e; ++c) {
        const Index j = idx[c];
        if (j >= n || j == i) continue;
        const Real* xj = x + 3 * j;
        const Real rx = xi[0] - xj[0], ry = xi[1] - xj[1], rz = xi[2] - xj[2];
        const Real r2 = rx * rx + ry * ry + rz * rz;
        if (r2 >= k.h2) continue;
        const Real rl = std::sqrt(r2), mj = mass[j];
        // SpikyKernel::grad: (dW/dr / r) r, zero for coincident particles.
        const Real gr =
            rl <= kCoincidentFraction * k.h ? 0 : k.spiky_dw * (k.h - rl) * (k.h - rl) / rl;
        const Real s = mj * (pi + pr2[j]), t = mr[j] * (k.visc_lap * (k.h - rl));
        const Real* vj = v + 3 * j;
        a[0] -= s * (gr * rx), a[1] -= s * (gr * ry), a[2] -= s * (gr * rz);
        w[0] += t * (vj[0] - vi[0]), w[1] += t * (vj[1] - vi[1]), w[2] += t * (vj[2] - vi[2]);
        if constexpr (Xsph) {  // as xsphPortable (pairs beyond h have W = 0 there)
            const Real u = (2 * mj / (rho[i] + rho[j])) * poly6(k, r2);
            d[0] += u * (vj[0] - vi[0]), d[1] += u * (vj[1] - vi[1]), d[2] += u * (vj[2] - vi[2]);
        }
    }
    for (int q = 0; q < 3; ++q) ap[q] = a[q], av[q] = w[q];
    if constexpr (Xsph)
        for (int q = 0; q < 3; ++q) dv[q] = d[q];
}

void forcesPortable(Index i, Index n, const Index* idx, Index b, Index e, const Real* x,
                    const Real* v, const Real* mass, const Real* mr, const Real* pr2,
                    const Real* rho, const SphConstants& k, Real* ap, Real* av, Real* dv) {
    if (dv) return forcesPortableT<true>(i, n, idx, b, e, x, v, mass, mr, pr2, rho, k, ap, av, dv);
    forcesPortableT<false>(i, n, idx, b, e, x, v, mass, mr, pr2, rho, k, ap, av, dv);
}

void xsphPortable(Index i, Index n, const Index* idx, Index b, Index e, const Real* x,
                  const Real* v, const Real* mass, const Real* rho, const SphConstants& k,
                  Real* dv) {
    const Real* xi = x + 3 * i;
    const Real* vi = v + 3 * i;
    Real d[3] = {0, 0, 0};
    for (Index c = b; c < e; ++c) {
        const Index j = idx[c];
        if (j >= n || j == i) continue;
        const Real* xj = x + 3 * j;
        const Real* vj = v + 3 * j;
        const Real rx = xi[0] - xj[0], ry = xi[1] - xj[1], rz = xi[2] - xj[2];
        const Real s = (2 * mass[j] / (rho[i] + rho[j])) * poly6(k, rx * rx + ry * ry + rz * rz);
        d[0] += s * (vj[0] - vi[0]), d[1] += s * (vj[1] - vi[1]), d[2] += s * (vj[2] - vi[2]);
    }
    dv[0] = d[0], dv[1] = d[1], dv[2] = d[2];
}

#if defined(TOMATO_X86)
using avx512::laneMask;
using avx512::loadTriples;
using avx512::norm2;

// Entries c .. c+7: the lanes that are fluid neighbours (j < n, and j != i unless
// self is wanted), j with the other lanes pointing at i, and x_j.
struct Lanes {
    __mmask8 fluid;
    __m256i j;
    alignas(32) Index js[8];
};

TOMATO_AVX512 inline Lanes lanes(const Index* idx, Index c, Index e, Index i, Index n, bool self) {
    Lanes l;
    const __mmask8 valid = laneMask(c, e);
    const __m256i j = _mm256_maskz_loadu_epi32(valid, idx + c);
    __mmask8 f = _mm256_mask_cmplt_epi32_mask(valid, j, _mm256_set1_epi32(n));
    if (!self) f &= _mm256_cmpneq_epi32_mask(j, _mm256_set1_epi32(i));
    l.fluid = f;
    l.j = _mm256_mask_blend_epi32(f, _mm256_set1_epi32(i), j);
    _mm256_store_si256(reinterpret_cast<__m256i*>(l.js), l.j);
    return l;
}

// Poly6Kernel::W in eight lanes (zero beyond h and in lanes off m).
TOMATO_AVX512 inline __m512d poly6(__mmask8 m, __m512d r2, const SphConstants& k) {
    const __m512d h2 = _mm512_set1_pd(k.h2);
    const __m512d d = _mm512_sub_pd(h2, r2);
    const __mmask8 in = _mm512_mask_cmp_pd_mask(m, r2, h2, _CMP_LT_OQ);
    return _mm512_maskz_mul_pd(in, _mm512_mul_pd(_mm512_mul_pd(_mm512_set1_pd(k.poly6), d), d), d);
}

TOMATO_AVX512 Real densityAvx512(Index i, Index n, const Index* idx, Index b, Index e,
                                 const Real* x, const Real* mass, const SphConstants& k,
                                 bool* boundary) {
    const __m512d xi = _mm512_set1_pd(x[3 * i]), yi = _mm512_set1_pd(x[3 * i + 1]),
                  zi = _mm512_set1_pd(x[3 * i + 2]);
    __m512d rho = _mm512_setzero_pd();
    bool any = false;
    for (Index c = b; c < e; c += 8) {
        const Lanes l = lanes(idx, c, e, i, n, true);
        any = any || l.fluid != laneMask(c, e);
        __m512d xj, yj, zj;
        loadTriples(x, l.js, xj, yj, zj);
        const __m512d r2 =
            norm2(_mm512_sub_pd(xi, xj), _mm512_sub_pd(yi, yj), _mm512_sub_pd(zi, zj));
        const __m512d mj = _mm512_mask_i32gather_pd(_mm512_setzero_pd(), l.fluid, l.j, mass, 8);
        rho = _mm512_add_pd(rho, _mm512_mul_pd(mj, poly6(l.fluid, r2, k)));
    }
    *boundary = any;
    return _mm512_reduce_add_pd(rho);
}

template <bool Xsph>
TOMATO_AVX512 void forcesAvx512T(Index i, Index n, const Index* idx, Index b, Index e,
                                 const Real* x, const Real* v, const Real* mass, const Real* mr,
                                 const Real* pr2, const Real* rho, const SphConstants& k, Real* ap,
                                 Real* av, Real* dv) {
    const __m512d xi = _mm512_set1_pd(x[3 * i]), yi = _mm512_set1_pd(x[3 * i + 1]),
                  zi = _mm512_set1_pd(x[3 * i + 2]);
    const __m512d vxi = _mm512_set1_pd(v[3 * i]), vyi = _mm512_set1_pd(v[3 * i + 1]),
                  vzi = _mm512_set1_pd(v[3 * i + 2]);
    const __m512d pi = _mm512_set1_pd(pr2[i]), h = _mm512_set1_pd(k.h), h2 = _mm512_set1_pd(k.h2);
    const __m512d kdw = _mm512_set1_pd(k.spiky_dw), klap = _mm512_set1_pd(k.visc_lap);
    const __m512d rmin = _mm512_set1_pd(kCoincidentFraction * k.h), z0 = _mm512_setzero_pd();
    const __m512d rhoi = _mm512_set1_pd(rho[i]), two = _mm512_set1_pd(2);
    __m512d ax = z0, ay = z0, az = z0, wx = z0, wy = z0, wz = z0, dx = z0, dy = z0, dz = z0;
    for (Index c = b; c < e; c += 8) {
        const Lanes l = lanes(idx, c, e, i, n, false);
        __m512d xj, yj, zj;
        loadTriples(x, l.js, xj, yj, zj);
        const __m512d rx = _mm512_sub_pd(xi, xj), ry = _mm512_sub_pd(yi, yj),
                      rz = _mm512_sub_pd(zi, zj);
        const __m512d r2 = norm2(rx, ry, rz);
        const __mmask8 in = _mm512_mask_cmp_pd_mask(l.fluid, r2, h2, _CMP_LT_OQ);
        if (!in) continue;
        const __m512d rl = _mm512_sqrt_pd(r2), hr = _mm512_sub_pd(h, rl);
        const __mmask8 apart = _mm512_mask_cmp_pd_mask(in, rl, rmin, _CMP_GT_OQ);
        const __m512d gr =
            _mm512_maskz_div_pd(apart, _mm512_mul_pd(_mm512_mul_pd(kdw, hr), hr), rl);
        const __m512d mj = _mm512_mask_i32gather_pd(z0, in, l.j, mass, 8);
        const __m512d mrj = _mm512_mask_i32gather_pd(z0, in, l.j, mr, 8);
        const __m512d pj = _mm512_mask_i32gather_pd(z0, in, l.j, pr2, 8);
        const __m512d s = _mm512_mul_pd(mj, _mm512_add_pd(pi, pj));
        const __m512d t = _mm512_maskz_mul_pd(in, mrj, _mm512_mul_pd(klap, hr));
        ax = _mm512_sub_pd(ax, _mm512_mul_pd(s, _mm512_mul_pd(gr, rx)));
        ay = _mm512_sub_pd(ay, _mm512_mul_pd(s, _mm512_mul_pd(gr, ry)));
        az = _mm512_sub_pd(az, _mm512_mul_pd(s, _mm512_mul_pd(gr, rz)));
        __m512d vxj, vyj, vzj;
        loadTriples(v, l.js, vxj, vyj, vzj);
        wx = _mm512_add_pd(wx, _mm512_mul_pd(t, _mm512_sub_pd(vxj, vxi)));
        wy = _mm512_add_pd(wy, _mm512_mul_pd(t, _mm512_sub_pd(vyj, vyi)));
        wz = _mm512_add_pd(wz, _mm512_mul_pd(t, _mm512_sub_pd(vzj, vzi)));
        if constexpr (Xsph) {
            const __m512d rhoj = _mm512_mask_i32gather_pd(rhoi, in, l.j, rho, 8);
            const __m512d u = _mm512_mul_pd(
                _mm512_div_pd(_mm512_mul_pd(two, mj), _mm512_add_pd(rhoi, rhoj)), poly6(in, r2, k));
            dx = _mm512_add_pd(dx, _mm512_mul_pd(u, _mm512_sub_pd(vxj, vxi)));
            dy = _mm512_add_pd(dy, _mm512_mul_pd(u, _mm512_sub_pd(vyj, vyi)));
            dz = _mm512_add_pd(dz, _mm512_mul_pd(u, _mm512_sub_pd(vzj, vzi)));
        }
    }
    ap[0] = _mm512_reduce_add_pd(ax), ap[1] = _mm512_reduce_add_pd(ay),
    ap[2] = _mm512_reduce_add_pd(az);
    av[0] = _mm512_reduce_add_pd(wx), av[1] = _mm512_reduce_add_pd(wy),
    av[2] = _mm512_reduce_add_pd(wz);
    if constexpr (Xsph)
        dv[0] = _mm512_reduce_add_pd(dx), dv[1] = _mm512_reduce_add_pd(dy),
        dv[2] = _mm512_reduce_add_pd(dz);
}

TOMATO_AVX512 void forcesAvx512(Index i, Index n, const Index* idx, Index b, Index e, const Real* x,
                                const Real* v, const Real* mass, const Real* mr, const Real* pr2,
                                const Real* rho, const SphConstants& k, Real* ap, Real* av,
                                Real* dv) {
    if (dv) return forcesAvx512T<true>(i, n, idx, b, e, x, v, mass, mr, pr2, rho, k, ap, av, dv);
    forcesAvx512T<false>(i, n, idx, b, e, x, v, mass, mr, pr2, rho, k, ap, av, dv);
}

TOMATO_AVX512 void xsphAvx512(Index i, Index n, const Index* idx, Index b, Index e, const Real* x,
                              const Real* v, const Real* mass, const Real* rho,
                              const SphConstants& k, Real* dv) {
    const __m512d xi = _mm512_set1_pd(x[3 * i]), yi = _mm512_set1_pd(x[3 * i + 1]),
                  zi = _mm512_set1_pd(x[3 * i + 2]);
    const __m512d vxi = _mm512_set1_pd(v[3 * i]), vyi = _mm512_set1_pd(v[3 * i + 1]),
                  vzi = _mm512_set1_pd(v[3 * i + 2]);
    const __m512d rhoi = _mm512_set1_pd(rho[i]), two = _mm512_set1_pd(2), z0 = _mm512_setzero_pd();
    __m512d dx = z0, dy = z0, dz = z0;
    for (Index c = b; c < e; c += 8) {
        const Lanes l = lanes(idx, c, e, i, n, false);
        __m512d xj, yj, zj, vxj, vyj, vzj;
        loadTriples(x, l.js, xj, yj, zj);
        loadTriples(v, l.js, vxj, vyj, vzj);
        const __m512d r2 =
            norm2(_mm512_sub_pd(xi, xj), _mm512_sub_pd(yi, yj), _mm512_sub_pd(zi, zj));
        const __m512d mj = _mm512_mask_i32gather_pd(z0, l.fluid, l.j, mass, 8);
        const __m512d rhoj = _mm512_i32gather_pd(l.j, rho, 8);
        const __m512d s =
            _mm512_mul_pd(_mm512_div_pd(_mm512_mul_pd(two, mj), _mm512_add_pd(rhoi, rhoj)),
                          poly6(l.fluid, r2, k));
        dx = _mm512_add_pd(dx, _mm512_mul_pd(s, _mm512_sub_pd(vxj, vxi)));
        dy = _mm512_add_pd(dy, _mm512_mul_pd(s, _mm512_sub_pd(vyj, vyi)));
        dz = _mm512_add_pd(dz, _mm512_mul_pd(s, _mm512_sub_pd(vzj, vzi)));
    }
    dv[0] = _mm512_reduce_add_pd(dx), dv[1] = _mm512_reduce_add_pd(dy),
    dv[2] = _mm512_reduce_add_pd(dz);
}
#endif

}  // namespace

std::vector<SphPairLoops> sphPairLoops() {
    std::vector<SphPairLoops> l{{"portable", &densityPortable, &forcesPortable, &xsphPortable}};
#if defined(TOMATO_X86)
    if (avx512::supported()) l.push_back({"avx512", &densityAvx512, &forcesAvx512, &xsphAvx512});
#endif
    return l;
}

const SphPairLoops& bestSphPairLoops() {
    static const SphPairLoops best = sphPairLoops().back();
    return best;
}

}  // namespace tomato::fluid
