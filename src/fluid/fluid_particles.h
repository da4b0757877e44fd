#pragma once
// Run-time state of one fluid's particles and of the boundary samples they see, as flat
// arrays (structure of arrays). A caller outside fluid/ may read these; only
// the Fluid and its solver write them.
#include <vector>

#include "core/types.h"

namespace tomato::fluid {

struct FluidParticles {
    Vec3Array x, v;
    std::vector<Real> mass, density, pressure;
    Index size() const { return Index(x.size()); }
    void reserve(std::size_t n) {
        x.reserve(n), v.reserve(n), mass.reserve(n), density.reserve(n), pressure.reserve(n);
    }
};

// Akinci et al. 2012 boundary particles: positions, velocities (zero for static solids;
// a moving membrane writes its own) and psi = rho0 * effective volume.
struct BoundarySamples {
    Vec3Array x, v;
    std::vector<Real> psi;
    Index size() const { return Index(x.size()); }
};

}  // namespace tomato::fluid
