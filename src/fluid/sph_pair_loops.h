#pragma once
// The weakly compressible solver's loops over one particle's neighbour list (density,
// pressure and viscosity, XSPH), in a portable version and, where the processor has
// AVX-512, one that runs eight pairs per instruction: picked once per process
// (bestSphPairLoops), as the DFSPH loops are (dfsph_pair_loops.h), so that both
// solvers are compared at the same level of optimisation. The vector loops compute
// each pair's terms with the portable operations (no FMA) and sum in eight lanes.
#include <vector>

#include "core/types.h"

namespace tomato::fluid {

// The kernels' constants (Poly6Kernel, SpikyKernel, ViscosityKernel of one h).
struct SphConstants {
    Real h, h2;
    Real poly6;     // Poly6Kernel::k
    Real spiky_dw;  // SpikyKernel::kg
    Real visc_lap;  // ViscosityKernel::kl
};

struct SphPairLoops {
    const char* name;
    // sum_j m_j W_poly6(x_i - x_j) over the fluid entries j < n of [b, e) (self
    // included); *boundary: the list holds boundary samples (left to the caller).
    Real (*density)(Index i, Index n, const Index* idx, Index b, Index e, const Real* x,
                    const Real* mass, const SphConstants& k, bool* boundary);
    // Over the fluid neighbours j != i within h: ap = -sum m_j (pr2_i + pr2_j) grad
    // W_spiky (eq. 9.5, pr2 = p / rho^2) and av = sum m_j / rho_j lap W_visc (v_j - v_i)
    // (mr = m / rho, per particle: one division less per pair); dv not null: the XSPH
    // sum of xsph() too, from the same velocities, in the same pass.
    void (*forces)(Index i, Index n, const Index* idx, Index b, Index e, const Real* x,
                   const Real* v, const Real* mass, const Real* mr, const Real* pr2,
                   const Real* rho, const SphConstants& k, Real* ap, Real* av, Real* dv);
    // XSPH: dv = sum 2 m_j / (rho_i + rho_j) W_poly6 (v_j - v_i) over the fluid neighbours.
    void (*xsph)(Index i, Index n, const Index* idx, Index b, Index e, const Real* x, const Real* v,
                 const Real* mass, const Real* rho, const SphConstants& k, Real* dv);
};

// Every version this processor runs, the portable one first, the fastest last.
std::vector<SphPairLoops> sphPairLoops();
const SphPairLoops& bestSphPairLoops();

}  // namespace tomato::fluid
