#include "fluid/dfsph_pair_loops.h"

#if defined(__x86_64__) || defined(__i386__)
#include "fluid/avx512_lanes.h"
#define TOMATO_X86 1
#endif

namespace tomato::fluid {
namespace {

DensitySums densityPortable(Index i, Index n, const Index* idx, Index b, Index e, const Real* x,
                            const Real* mass, const Real* warm, const SplineConstants& k,
                            DfsphPair* rec, float* w) {
    DensitySums s;
    const Real xi = x[3 * i], yi = x[3 * i + 1], zi = x[3 * i + 2];
    for (Index c = b; c < e; ++c) {
        const Index j = idx[c];
        if (j >= n) {  // boundary sample: a zero record, left to the caller
            rec[c] = DfsphPair{0, 0, 0, i};
            w[c] = 0;
            s.boundary = true;
            continue;
        }
        const Real rx = xi - x[3 * j], ry = yi - x[3 * j + 1], rz = zi - x[3 * j + 2];
        float wk, dwr;
        splineWdWr(k, float(rx * rx + ry * ry + rz * rz), wk, dwr);
        const Real mj = mass[j], mw = mj * wk, md = mj * dwr;
        s.rho += mw;
        s.sw += mw * warm[j];
        // Float pair gradient; the sums use it so that the solver's linearisation and
        // its updates see the same numbers. g_ji = -g_ij exactly (r is negated
        // exactly, r^2 is the same), so momentum is kept.
        const DfsphPair p{float(md * rx), float(md * ry), float(md * rz), j};
        rec[c] = p;
        w[c] = float(mw);
        const Real gx = p.x, gy = p.y, gz = p.z;
        s.gx += gx, s.gy += gy, s.gz += gz;
        s.sq += gx * gx + gy * gy + gz * gz;
    }
    return s;
}

Real ratePortable(const DfsphPair* rec, Index b, Index e, const Real* v, const Real* vi) {
    Real dx = 0, dy = 0, dz = 0;
    for (Index c = b; c < e; ++c) {
        const DfsphPair& g = rec[c];
        const Real* vj = v + 3 * g.j;
        dx += (vi[0] - vj[0]) * g.x, dy += (vi[1] - vj[1]) * g.y, dz += (vi[2] - vj[2]) * g.z;
    }
    return dx + dy + dz;
}

void krPortable(const DfsphPair* rec, Index b, Index e, const float* kr, Real ki, Real* out) {
    Real dx = 0, dy = 0, dz = 0;
    for (Index c = b; c < e; ++c) {
        const DfsphPair& g = rec[c];
        // kr_i + kr_j is the same double for (i, j) and (j, i), and g_ji = -g_ij
        // exactly: momentum is kept with float kr.
        const Real k = ki + Real(kr[g.j]);
        dx += k * g.x, dy += k * g.y, dz += k * g.z;
    }
    out[0] = dx, out[1] = dy, out[2] = dz;
}

ForceSums forcesPortable(Index i, const DfsphPair* rec, const float* w, Index b, Index e,
                         const Real* x, const Real* v, const Real* rho, const float* kr, Real nu,
                         Real h2) {
    const Real* xi = x + 3 * i;
    const Real* vi = v + 3 * i;
    const Real rhoi = rho[i], ki = kr[i];
    ForceSums s{};
    for (Index c = b; c < e; ++c) {
        const DfsphPair& g = rec[c];  // j = i itself (zero terms) for self and boundary
        const Index j = g.j;
        const Real* xj = x + 3 * j;
        const Real* vj = v + 3 * j;
        const Real rx = xi[0] - xj[0], ry = xi[1] - xj[1], rz = xi[2] - xj[2];
        const Real vx = vi[0] - vj[0], vy = vi[1] - vj[1], vz = vi[2] - vj[2];
        // One division for both terms: 1 / (A B) with A = rho_j (r^2 + 0.01 h^2)
        // (viscosity), B = rho_i + rho_j (XSPH).
        const Real rhoj = rho[j], A = rhoj * (rx * rx + ry * ry + rz * rz + 0.01 * h2),
                   B = rhoi + rhoj;
        const Real inv = 1 / (A * B);
        const Real t = (10 * nu * B * inv) * (vx * rx + vy * ry + vz * rz), u = 2 * w[c] * A * inv;
        const Real k = ki + Real(kr[j]);
        s.a[0] += t * g.x, s.a[1] += t * g.y, s.a[2] += t * g.z;
        s.dv[0] -= u * vx, s.dv[1] -= u * vy, s.dv[2] -= u * vz;
        s.kg[0] += k * g.x, s.kg[1] += k * g.y, s.kg[2] += k * g.z;
    }
    return s;
}

#if defined(TOMATO_X86)
// AVX-512 versions: eight entries per step, the last partial step masked. No FMA
// (fp-contract off), so each pair's record and weight are the portable ones' floats
// exactly; only the order of the sums differs. The density and non-pressure passes
// read eight xyz triples per step (avx512::loadTriples) and the records as two 512-bit
// halves transposed in registers; the sweeps read one record and one neighbour per
// pair (rateAvx512).
using avx512::laneMask;
using avx512::loadTriples;
using avx512::norm2;

// The float masks of the records of lanes [0, 4) (half 0) or [4, 8) (half 1) of a
// lane mask (always a prefix): four floats per record.
TOMATO_AVX512 inline __mmask16 recordMask(__mmask8 m, int half) {
    const unsigned bits = (unsigned(m) >> (4 * half)) & 0xF;
    const int count = __builtin_popcount(bits);
    return __mmask16(count == 4 ? 0xFFFFu : (1u << (4 * count)) - 1);
}

TOMATO_AVX512 DensitySums densityAvx512(Index i, Index n, const Index* idx, Index b, Index e,
                                        const Real* x, const Real* mass, const Real* warm,
                                        const SplineConstants& k, DfsphPair* rec, float* w) {
    const __m512d xi = _mm512_set1_pd(x[3 * i]), yi = _mm512_set1_pd(x[3 * i + 1]),
                  zi = _mm512_set1_pd(x[3 * i + 2]);
    const __m256 inv_h = _mm256_set1_ps(k.inv_h), kk = _mm256_set1_ps(k.k),
                 lh2 = _mm256_set1_ps(k.lh2);
    const __m256 one = _mm256_set1_ps(1), half = _mm256_set1_ps(0.5f), zero = _mm256_setzero_ps();
    const __m256 two = _mm256_set1_ps(2), eight = _mm256_set1_ps(8), three = _mm256_set1_ps(3);
    const __m256 tiny = _mm256_set1_ps(1e-30f), nlh2 = _mm256_set1_ps(-k.lh2);
    const __m256i nv = _mm256_set1_epi32(n), self = _mm256_set1_epi32(i);
    const __m512i ixyzj0 =
        _mm512_setr_epi32(0, 8, 16, 24, 1, 9, 17, 25, 2, 10, 18, 26, 3, 11, 19, 27);
    const __m512i ixyzj1 =
        _mm512_setr_epi32(4, 12, 20, 28, 5, 13, 21, 29, 6, 14, 22, 30, 7, 15, 23, 31);
    __m512d rho = _mm512_setzero_pd(), sw = rho, sq = rho, gxs = rho, gys = rho, gzs = rho;
    bool boundary = false;
    for (Index c = b; c < e; c += 8) {
        const __mmask8 valid = laneMask(c, e);
        const __m256i j = _mm256_maskz_loadu_epi32(valid, idx + c);
        const __mmask8 fl = _mm256_mask_cmplt_epi32_mask(valid, j, nv);  // fluid lanes
        boundary = boundary || fl != valid;
        // Non-fluid lanes read x_i (so r = 0) and get a zero mass below.
        alignas(32) Index js[8];
        const __m256i jr = _mm256_mask_blend_epi32(fl, self, j);  // also the records' j
        _mm256_store_si256(reinterpret_cast<__m256i*>(js), jr);
        __m512d xj, yj, zj;
        loadTriples(x, js, xj, yj, zj);
        const __m512d z0 = _mm512_setzero_pd();
        const __m512d mj = _mm512_mask_i32gather_pd(z0, fl, j, mass, 8);
        const __m512d wj = _mm512_mask_i32gather_pd(z0, fl, j, warm, 8);
        const __m512d rx = _mm512_sub_pd(xi, xj), ry = _mm512_sub_pd(yi, yj),
                      rz = _mm512_sub_pd(zi, zj);
        const __m512d r2 = norm2(rx, ry, rz);
        // The spline as in splineWdWr, the same operations in the same order.
        const __m256 q = _mm256_mul_ps(_mm256_sqrt_ps(_mm512_cvtpd_ps(r2)), inv_h);
        const __m256 f = _mm256_max_ps(_mm256_sub_ps(one, q), zero),
                     g = _mm256_max_ps(_mm256_sub_ps(half, q), zero);
        const __m256 f3 = _mm256_mul_ps(_mm256_mul_ps(_mm256_mul_ps(two, f), f), f);
        const __m256 g3 = _mm256_mul_ps(_mm256_mul_ps(_mm256_mul_ps(eight, g), g), g);
        const __m256 wk = _mm256_mul_ps(kk, _mm256_sub_ps(f3, g3));
        const __m256 d_in = _mm256_mul_ps(lh2, _mm256_sub_ps(_mm256_mul_ps(three, q), two));
        const __m256 d_out =
            _mm256_div_ps(_mm256_mul_ps(_mm256_mul_ps(nlh2, f), f), _mm256_add_ps(q, tiny));
        const __m256 dwr =
            _mm256_mask_blend_ps(_mm256_cmp_ps_mask(q, half, _CMP_LE_OQ), d_out, d_in);
        const __m512d mw = _mm512_maskz_mul_pd(fl, mj, _mm512_cvtps_pd(wk));
        const __m512d md = _mm512_mul_pd(mj, _mm512_cvtps_pd(dwr));
        rho = _mm512_add_pd(rho, mw);
        sw = _mm512_add_pd(sw, _mm512_mul_pd(mw, wj));
        // Non-fluid lanes: md = 0 (mj = 0), so a zero record; their j is i itself.
        const __m256 gx = _mm512_cvtpd_ps(_mm512_mul_pd(md, rx)),
                     gy = _mm512_cvtpd_ps(_mm512_mul_pd(md, ry)),
                     gz = _mm512_cvtpd_ps(_mm512_mul_pd(md, rz));
        const __m512d gxd = _mm512_cvtps_pd(gx), gyd = _mm512_cvtps_pd(gy),
                      gzd = _mm512_cvtps_pd(gz);
        gxs = _mm512_add_pd(gxs, gxd), gys = _mm512_add_pd(gys, gyd), gzs = _mm512_add_pd(gzs, gzd);
        sq = _mm512_add_pd(sq, norm2(gxd, gyd, gzd));
        _mm256_mask_storeu_ps(w + c, valid, _mm512_cvtpd_ps(mw));
        // Records: x0 y0 z0 j0 x1 ... from [x | y] and [z | j].
        const __m512 xy = _mm512_insertf32x8(_mm512_castps256_ps512(gx), gy, 1);
        const __m512 zjr =
            _mm512_insertf32x8(_mm512_castps256_ps512(gz), _mm256_castsi256_ps(jr), 1);
        float* out = &rec[c].x;
        _mm512_mask_storeu_ps(out, recordMask(valid, 0), _mm512_permutex2var_ps(xy, ixyzj0, zjr));
        _mm512_mask_storeu_ps(out + 16, recordMask(valid, 1),
                              _mm512_permutex2var_ps(xy, ixyzj1, zjr));
    }
    DensitySums s;
    s.rho = _mm512_reduce_add_pd(rho), s.sw = _mm512_reduce_add_pd(sw),
    s.sq = _mm512_reduce_add_pd(sq);
    s.gx = _mm512_reduce_add_pd(gxs), s.gy = _mm512_reduce_add_pd(gys),
    s.gz = _mm512_reduce_add_pd(gzs);
    s.boundary = boundary;
    return s;
}

// Records c .. c+7 (lanes of m) as x, y, z (float) and j; zero beyond m.
TOMATO_AVX512 inline void loadRecords(const DfsphPair* rec, __mmask8 m, __m256& x, __m256& y,
                                      __m256& z, __m256i& j) {
    const float* p = &rec->x;
    const __m512 a = _mm512_maskz_loadu_ps(recordMask(m, 0), p),
                 bq = _mm512_maskz_loadu_ps(recordMask(m, 1), p + 16);
    const __m512i ixy = _mm512_setr_epi32(0, 4, 8, 12, 16, 20, 24, 28, 1, 5, 9, 13, 17, 21, 25, 29);
    const __m512i izj =
        _mm512_setr_epi32(2, 6, 10, 14, 18, 22, 26, 30, 3, 7, 11, 15, 19, 23, 27, 31);
    const __m512 xy = _mm512_permutex2var_ps(a, ixy, bq), zj = _mm512_permutex2var_ps(a, izj, bq);
    x = _mm512_castps512_ps256(xy);
    y = _mm256_castpd_ps(_mm512_extractf64x4_pd(_mm512_castps_pd(xy), 1));
    z = _mm512_castps512_ps256(zj);
    j = _mm256_castpd_si256(_mm512_extractf64x4_pd(_mm512_castps_pd(zj), 1));
}

TOMATO_AVX512 ForceSums forcesAvx512(Index i, const DfsphPair* rec, const float* w, Index b,
                                     Index e, const Real* x, const Real* v, const Real* rho,
                                     const float* kr, Real nu, Real h2) {
    const __m512d xi = _mm512_set1_pd(x[3 * i]), yi = _mm512_set1_pd(x[3 * i + 1]),
                  zi = _mm512_set1_pd(x[3 * i + 2]);
    const __m512d vxi = _mm512_set1_pd(v[3 * i]), vyi = _mm512_set1_pd(v[3 * i + 1]),
                  vzi = _mm512_set1_pd(v[3 * i + 2]);
    const __m512d rhoi = _mm512_set1_pd(rho[i]), ki = _mm512_set1_pd(kr[i]);
    const __m512d soft = _mm512_set1_pd(0.01 * h2), tnu = _mm512_set1_pd(10 * nu),
                  two = _mm512_set1_pd(2);
    const __m512d one = _mm512_set1_pd(1);
    __m512d ax = _mm512_setzero_pd(), ay = ax, az = ax, dx = ax, dy = ax, dz = ax, kx = ax, ky = ax,
            kz = ax;
    for (Index c = b; c < e; c += 8) {
        const __mmask8 valid = laneMask(c, e);
        __m256 gxf, gyf, gzf;
        __m256i j;
        loadRecords(rec + c, valid, gxf, gyf, gzf, j);  // lanes past e: j = 0, g = 0
        alignas(32) Index js[8];
        _mm256_store_si256(reinterpret_cast<__m256i*>(js), j);
        __m512d xj, yj, zj, vxj, vyj, vzj;
        loadTriples(x, js, xj, yj, zj);
        loadTriples(v, js, vxj, vyj, vzj);
        const __m512d rhoj = _mm512_i32gather_pd(j, rho, 8);
        const __m512d krj = _mm512_cvtps_pd(_mm256_i32gather_ps(kr, j, 4));
        const __m512d wj = _mm512_cvtps_pd(_mm256_maskz_loadu_ps(valid, w + c));
        const __m512d gx = _mm512_cvtps_pd(gxf), gy = _mm512_cvtps_pd(gyf),
                      gz = _mm512_cvtps_pd(gzf);
        const __m512d rx = _mm512_sub_pd(xi, xj), ry = _mm512_sub_pd(yi, yj),
                      rz = _mm512_sub_pd(zi, zj);
        const __m512d vx = _mm512_sub_pd(vxi, vxj), vy = _mm512_sub_pd(vyi, vyj),
                      vz = _mm512_sub_pd(vzi, vzj);
        const __m512d r2 = norm2(rx, ry, rz);
        const __m512d A = _mm512_mul_pd(rhoj, _mm512_add_pd(r2, soft)),
                      B = _mm512_add_pd(rhoi, rhoj);
        const __m512d inv = _mm512_div_pd(one, _mm512_mul_pd(A, B));
        const __m512d vr = _mm512_add_pd(
            _mm512_add_pd(_mm512_mul_pd(vx, rx), _mm512_mul_pd(vy, ry)), _mm512_mul_pd(vz, rz));
        const __m512d t = _mm512_mul_pd(_mm512_mul_pd(_mm512_mul_pd(tnu, B), inv), vr);
        const __m512d u = _mm512_mul_pd(_mm512_mul_pd(_mm512_mul_pd(two, wj), A), inv);
        const __m512d k = _mm512_add_pd(ki, krj);
        ax = _mm512_add_pd(ax, _mm512_mul_pd(t, gx)), ay = _mm512_add_pd(ay, _mm512_mul_pd(t, gy));
        az = _mm512_add_pd(az, _mm512_mul_pd(t, gz));
        dx = _mm512_sub_pd(dx, _mm512_mul_pd(u, vx)), dy = _mm512_sub_pd(dy, _mm512_mul_pd(u, vy));
        dz = _mm512_sub_pd(dz, _mm512_mul_pd(u, vz));
        kx = _mm512_add_pd(kx, _mm512_mul_pd(k, gx)), ky = _mm512_add_pd(ky, _mm512_mul_pd(k, gy));
        kz = _mm512_add_pd(kz, _mm512_mul_pd(k, gz));
    }
    return ForceSums{
        {_mm512_reduce_add_pd(ax), _mm512_reduce_add_pd(ay), _mm512_reduce_add_pd(az)},
        {_mm512_reduce_add_pd(dx), _mm512_reduce_add_pd(dy), _mm512_reduce_add_pd(dz)},
        {_mm512_reduce_add_pd(kx), _mm512_reduce_add_pd(ky), _mm512_reduce_add_pd(kz)}};
}

// The two sweeps' loops gather one neighbour per pair (its velocity, its kr), which
// eight-lane gathers make slower than the portable loop on this AMD EPYC: here
// each pair is one masked 256-bit load of v_j (x, y, z, -) against its record
// widened to (g_x, g_y, g_z, 0), summed lane-wise.
// A record as (g_x, g_y, g_z, 0) and an xyz triple as (x, y, z, 0).
TOMATO_AVX512 inline __m256d gradient4(const DfsphPair& r) {
    return _mm256_cvtps_pd(_mm_blend_ps(_mm_loadu_ps(&r.x), _mm_setzero_ps(), 0x8));
}
TOMATO_AVX512 inline __m256d triple4(const Real* p) {
    return _mm256_maskload_pd(p, _mm256_setr_epi64x(-1, -1, -1, 0));
}

// Two running sums (pairs c, c + 1) so the additions overlap; term(c) is pair c's.
template <class Term>
TOMATO_AVX512 inline __m256d sumPairs(Index b, Index e, Term term) {
    __m256d a0 = _mm256_setzero_pd(), a1 = a0;
    Index c = b;
    for (; c + 2 <= e; c += 2) a0 = _mm256_add_pd(a0, term(c)), a1 = _mm256_add_pd(a1, term(c + 1));
    if (c < e) a0 = _mm256_add_pd(a0, term(c));
    return _mm256_add_pd(a0, a1);
}

TOMATO_AVX512 Real rateAvx512(const DfsphPair* rec, Index b, Index e, const Real* v,
                              const Real* vi) {
    const __m256d v4 = triple4(vi);
    alignas(32) Real s[4];
    _mm256_store_pd(s, sumPairs(b, e, [&](Index c) {
                        return _mm256_mul_pd(_mm256_sub_pd(v4, triple4(v + 3 * rec[c].j)),
                                             gradient4(rec[c]));
                    }));
    return s[0] + s[1] + s[2];
}

TOMATO_AVX512 void krAvx512(const DfsphPair* rec, Index b, Index e, const float* kr, Real ki,
                            Real* out) {
    alignas(32) Real s[4];
    _mm256_store_pd(s, sumPairs(b, e, [&](Index c) {
                        return _mm256_mul_pd(_mm256_set1_pd(ki + Real(kr[rec[c].j])),
                                             gradient4(rec[c]));
                    }));
    out[0] = s[0], out[1] = s[1], out[2] = s[2];
}
#endif

}  // namespace

std::vector<DfsphPairLoops> dfsphPairLoops() {
    std::vector<DfsphPairLoops> l{
        {"portable", &densityPortable, &ratePortable, &krPortable, &forcesPortable}};
#if defined(TOMATO_X86)
    if (avx512::supported())
        l.push_back({"avx512", &densityAvx512, &rateAvx512, &krAvx512, &forcesAvx512});
#endif
    return l;
}

const DfsphPairLoops& bestDfsphPairLoops() {
    static const DfsphPairLoops best = dfsphPairLoops().back();
    return best;
}

}  // namespace tomato::fluid
