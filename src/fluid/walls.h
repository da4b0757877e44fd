#pragma once
// Analytic boundaries (boxes and planes) for the SPH solvers of thesis 9.1. A wall is
// a half-space; its effect on a fluid particle at distance d is that of a half-space
// of Akinci 2012 boundary particles continuing the fluid's lattice, tabulated once per
// kernel (WallField). A position clamp after each step guarantees that nothing leaks.
#include <functional>
#include <string>
#include <vector>

#include "core/aabb.h"
#include "fluid/fluid_settings.h"

namespace tomato::fluid {

class WallSet {
public:
    WallSet() = default;
    // Takes the Box and Plane entries of boundaries (meshes are skipped).
    explicit WallSet(const std::vector<Boundary>& boundaries);

    bool empty() const { return planes_.empty() && solids_.empty(); }
    // Calls f(d, n) for each wall whose fluid-side distance d is below range; n is the
    // wall normal pointing into the fluid.
    template <class F>
    void forEachNear(const Vec3& x, Real range, F&& f) const {
        for (const Plane& p : planes_) {
            const Real d = p.normal.dot(x - p.point);
            if (d < range) f(d, p.normal);
        }
        for (const Solid& s : solids_) {
            Vec3 n;
            const Real d = distanceOutside(s.box, x, n);
            if (d < range) f(d, n);
        }
    }
    // Moves x back to at least dmin from every wall and removes the velocity component
    // into it. Returns true when it moved the particle.
    bool clamp(Vec3& x, Vec3& v, Real dmin) const;
    // Name of a boundary x violates (outside a tank, under a plane, inside a solid box),
    // or nullptr.
    const std::string* violated(const Vec3& x) const;

private:
    struct Plane {
        Vec3 point, normal;
        std::string owner;
    };
    struct Solid {
        AABB box;
        std::string owner;
    };
    // Signed distance from a solid box's surface (negative inside) and outward normal.
    static Real distanceOutside(const AABB& b, const Vec3& x, Vec3& n);
    std::vector<Plane> planes_;
    std::vector<Solid> solids_;
};

// Density and density gradient a WallSet adds to a particle, for one kernel pair:
// rho_w(d) = m * sum over a mirrored half lattice of W, grad_w = m * sum of grad W
// (the gradient kernel may differ from the density kernel, as in Müller 2003).
class WallField {
public:
    WallField() = default;
    WallField(const WallSet* walls, Real h, Real spacing, Real mass,
              const std::function<Real(Real)>& W, const std::function<Real(Real)>& dW);
    // Adds the walls' density to rho and their gradient (sum of psi grad W) to grad.
    void add(const Vec3& x, Real& rho, Vec3& grad) const;
    bool empty() const { return walls_ == nullptr || walls_->empty(); }

private:
    const WallSet* walls_ = nullptr;
    Real h_ = 0, inv_step_ = 0;
    std::vector<Real> rho_, grad_;  // tabulated on d in [0, h]
};

}  // namespace tomato::fluid
