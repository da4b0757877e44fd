#pragma once
// The three loops over one particle's neighbour list that make most of a DFSPH step
// (density pass, density rate, velocity update), in a portable version and, where the
// processor has AVX-512, one that runs eight pairs per instruction. Picked once per
// process (bestPairLoops), as the neighbour search picks its radius kernel: the vector
// loops sum in eight lanes, so their sums differ from the portable ones in the last
// bits; the pair records they write are the same floats (same operations, no FMA).
#include <algorithm>
#include <cmath>
#include <vector>

#include "core/types.h"
#include "fluid/kernels.h"

namespace tomato::fluid {

// One neighbour-list entry as the DFSPH sweeps read it: 16 bytes, one stream.
struct DfsphPair {
    float x, y, z;  // m_j grad W_ij (zero for self and boundary entries)
    Index j;        // the neighbour; i itself for self and boundary entries
};

// The cubic spline's constants in float.
struct SplineConstants {
    float inv_h, k, lh2;  // 1 / h, 8 / (pi h^3), 48 / (pi h^5)
};
inline SplineConstants splineConstants(const CubicSplineKernel& W) {
    return {float(W.inv_h), float(W.k), float(W.l * W.inv_h * W.inv_h)};
}

// W and (dW/dr)/r of the cubic spline (CubicSplineKernel) from r^2, in float (the pair
// gradients are stored in float anyway; SPlisHSPlasH runs in float throughout). As
// W = k (2 (1-q)+^3 - 8 (1/2-q)+^3) it needs only max(), no branch; (dW/dr)/r is
// l (3q - 2) / h^2 inside q = 1/2, -l (1-q)+^2 / (h^2 q) outside. In the portable loop
// GCC compiles that select to a branch around the outer piece's division; an
// arithmetic select that always divides was measured 3 % slower on the whole DFSPH
// step (the branch mispredicts only on inner pairs, ~1/8); the AVX-512 loop computes
// both and blends. r^2 is the same for (i, j) and (j, i), so the gradient factor is
// too. At r = 0: W(0) and a finite factor (times r = 0: a zero gradient, so coincident
// particles need no test); beyond the support: 0, 0.
inline void splineWdWr(const SplineConstants& c, float r2, float& w, float& dwr) {
    const float q = std::sqrt(r2) * c.inv_h;
    const float f = std::max(1 - q, 0.0f), g = std::max(0.5f - q, 0.0f);
    w = c.k * (2 * f * f * f - 8 * g * g * g);
    const float d_in = c.lh2 * (3 * q - 2), d_out = -c.lh2 * f * f / (q + 1e-30f);
    dwr = q <= 0.5f ? d_in : d_out;
}

// The density pass's sums over particle i's fluid neighbours.
struct DensitySums {
    Real rho = 0, sw = 0, sq = 0;  // sum m_j W_ij; sum m_j W_ij warm_j; sum |g_ij|^2
    Real gx = 0, gy = 0, gz = 0;   // sum g_ij, g_ij = m_j grad W_ij as stored (float)
    bool boundary = false;         // the list holds boundary samples (left to the caller)
};

// The non-pressure pass's sums over particle i's list (one pass for all three).
struct ForceSums {
    Real a[3];   // viscosity: sum 10 nu m_j / rho_j (v_ij . r_ij) / (r^2 + 0.01 h^2) grad W_ij
    Real dv[3];  // XSPH: - sum 2 m_j W_ij / (rho_i + rho_j) v_ij
    Real kg[3];  // the density solve's warm start: sum (kr_i + kr_j) g_ij
};

struct DfsphPairLoops {
    const char* name;
    // Entries [b, e) of particle i's list (n fluid particles; x and mass of the fluid,
    // x as n xyz triples): writes the pair records and m_j W_ij (zero records, j = i,
    // for boundary entries j >= n) and returns the fluid sums.
    DensitySums (*density)(Index i, Index n, const Index* idx, Index b, Index e, const Real* x,
                           const Real* mass, const Real* warm, const SplineConstants& k,
                           DfsphPair* rec, float* w);
    // sum_j (v_i - v_j) . g_ij over records [b, e) (v as xyz triples).
    Real (*rate)(const DfsphPair* rec, Index b, Index e, const Real* v, const Real* vi);
    // sum_j (kr_i + kr_j) g_ij over records [b, e), into out[3].
    void (*kr)(const DfsphPair* rec, Index b, Index e, const float* kr, Real ki, Real* out);
    // The non-pressure sums of particle i over records [b, e) and weights w (x, v as
    // xyz triples; rho the densities; nu the kinematic viscosity, h2 = h^2).
    ForceSums (*forces)(Index i, const DfsphPair* rec, const float* w, Index b, Index e,
                        const Real* x, const Real* v, const Real* rho, const float* kr, Real nu,
                        Real h2);
};

// Every version this processor runs, the portable one first, the fastest last.
std::vector<DfsphPairLoops> dfsphPairLoops();
const DfsphPairLoops& bestDfsphPairLoops();

}  // namespace tomato::fluid
