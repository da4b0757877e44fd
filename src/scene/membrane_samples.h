#pragma once
// A cloth's boundary samples for one fluid (docs/fluid.md "Moving samples"; Akinci et al.
// 2012 for moving boundaries): points fixed on the cloth's triangles by barycentric
// weights, about the fluid's spacing apart, so that the membrane enters the fluid's
// density and pressure as a solid's samples do. They lie on the cloth's mid-surface, one
// layer seen from both sides: a particle on either side feels the layer between it and
// the other side's liquid, and the pressure of each side pushes the cloth from that side.
// The impulses the fluid gives the samples go back to the triangle's vertices with the
// same weights, so the cloth receives exactly the momentum the liquid lost. A mapped
// cloth has no samples over its map's holes (thesis sec. 6.4): the liquid passes there,
// and samples would close the hole with their pressure.
#include <array>
#include <vector>

#include "contact/mapped_surface.h"
#include "core/types.h"

namespace tomato {

class MembraneSamples {
  public:
    MembraneSamples() = default;
    // rest: the cloth's vertices when the World is built (the sampling is fixed on the
    // material from then on); spacing: the fluid particles' spacing; map: the cloth's map
    // on these triangles (null: none), whose hole texels get no sample.
    MembraneSamples(const Vec3Array& rest, const std::vector<std::array<Index, 3>>& triangles,
                    Real spacing, const contact::MappedSurface* map = nullptr);

    Index size() const { return Index(samples_.size()); }
    // Appends each sample's position on the cloth with vertices x.
    void appendPositions(const Vec3Array& x, Vec3Array& out) const;
    // Appends each sample's velocity over a step from x0 to x1 of length h.
    void appendVelocities(const Vec3Array& x0, const Vec3Array& x1, Real h, Vec3Array& out) const;
    // Appends each sample's psi on the cloth with vertices x: psi_rest[first + s] (the
    // samples' psi where the sampling was laid out) times its triangle's area over its
    // area then. psi is rho0 times the area a sample stands for (Akinci 2012 eq. 4, in
    // a layer), so it follows the stretch without a neighbour search every step.
    void appendPsi(const Vec3Array& x, const std::vector<Real>& psi_rest, std::size_t first,
                   std::vector<Real>& out) const;
    // Adds impulses[first + s] of each sample s to its triangle's vertices, by weight.
    void spreadImpulses(const Vec3Array& impulses, Index first, Vec3Array& vertex_impulses) const;

  private:
    struct Sample {
        std::array<Index, 3> vertex;
        Vec3 weight;
        Real rest_area;  // of its triangle where the sampling was laid out
    };
    std::vector<Sample> samples_;
};

}  // namespace tomato
