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

    bool empty() const { return planes_.empty() && solids_.empty() && tanks_.empty(); }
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
    // Tanks (boxes that keep the fluid inside): calls f(d, axis, sign) with, per axis,
    // the distance to the nearer face when it is below range; sign = +1 for the min
    // face (normal +axis), -1 for the max face. Reported as a group so the solid's
    // edges and corners are counted once (WallField, inclusion-exclusion).
    template <class F>
    void forEachTank(const Vec3& x, Real range, F&& f) const {
        for (const Solid& t : tanks_) {
            Real d[3];
            int sign[3];
            for (int a = 0; a < 3; ++a) {
                const Real lo = x[a] - t.box.min[a], hi = t.box.max[a] - x[a];
                if (lo <= hi)
                    d[a] = lo, sign[a] = 1;
                else
                    d[a] = hi, sign[a] = -1;
            }
            f(d, sign, range);
        }
    }
    // Moves x back to at least dmin from every wall and removes the velocity component
    // into it. Returns true when it moved the particle.
    bool clamp(Vec3& x, Vec3& v, Real dmin) const;
    // Boundary viscosity: scales the velocity component tangential to each wall closer
    // than range by 1 / (1 + rate (1 - d/range)^2), rate = friction * dt (no-slip walls).
    void damp(const Vec3& x, Vec3& v, Real range, Real rate) const;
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
    std::vector<Solid> tanks_;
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
    std::vector<Real> rho_, grad_;  // half-space, tabulated on d in [0, h]
    // Quarter-space (edge) and octant (corner) sums for tanks, on coarser grids; the
    // gradient stored is its component along the first distance's normal.
    int n2_ = 0, n3_ = 0;
    std::vector<Real> rho2_, grad2_, rho3_, grad3_;
    Real half(Real d, Real& g) const;
    Real quarter(Real d1, Real d2, Real& g1, Real& g2) const;
    Real octant(const Real d[3], Real g[3]) const;
};

}  // namespace tomato::fluid
