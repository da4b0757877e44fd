#pragma once
// MappedSurface: a SurfaceMap (surface_map.h) laid on the triangles of one membrane or
// obstacle (thesis sec. 6.4): where each triangle's corners lie on the map, the highest
// point of each triangle's thickened surface (the bound the CCD starts from), and, per
// contact point, what the map asks of the response. MappedSurface::at is the one call a
// contact response makes per hit, for particles (contact_solver.h) and cloth vertices
// alike: hole or not, the lift of the contact surface, its normal, and the scales of the
// restitution and of the friction cone there.
#include <array>
#include <memory>
#include <vector>

#include "contact/surface_map.h"
#include "core/types.h"

namespace tomato::contact {

// What the map asks of one contact at a triangle point.
struct MapContact {
    bool hole = false;  // no surface there: the contact does not happen
    Real lift = 0;      // m: the contact surface lies this far from the triangle, along n_side
    Vec3 normal = Vec3::Zero();  // unit normal of the thickened surface, on n_side's side
    Real normal_scale = 1;       // f_n (eq. 6.13): multiplies the restitution
    Real tangential_scale = 1;   // f_t (eq. 6.13): multiplies the static and dynamic friction
};

class MappedSurface {
  public:
    MappedSurface() = default;
    // corners[k]: the texture coordinates of triangle k's corners (same order as its
    // vertices). Computes every triangle's largest height once.
    MappedSurface(std::shared_ptr<const SurfaceMap> map,
                  std::vector<std::array<TexCoord, 3>> corners);

    const SurfaceMap& map() const { return *map_; }
    Index triangleCount() const { return Index(corners_.size()); }
    const std::array<TexCoord, 3>& corners(Index tri) const { return corners_[std::size_t(tri)]; }
    // The largest height (m) the map gives anywhere on triangle tri.
    Real maxHeight(Index tri) const { return max_height_[std::size_t(tri)]; }
    TexCoord texCoord(Index tri, Real u, Real v, Real w) const {
        return texCoordAt(corners(tri), u, v, w);
    }

    // The map at the point u a + v b + w c of triangle tri, its corners now at (a, b, c),
    // for a contact coming from the side of the unit normal n_side (the triangle's normal
    // turned towards the point). Sec. 6.4.1: the contact surface is the triangle lifted by
    // the height along n_side, its normal the carrier's plus the normal map's.
    MapContact at(Index tri, Real u, Real v, Real w, const Vec3& a, const Vec3& b, const Vec3& c,
                  const Vec3& n_side) const;

  private:
    std::shared_ptr<const SurfaceMap> map_;
    std::vector<std::array<TexCoord, 3>> corners_;
    std::vector<Real> max_height_;
};

// A grid cloth's texture coordinates (cloth/cloth_mesh.h makeGrid: vertex i + nx j lies at
// (i / (nx - 1), j / (ny - 1)) on the map), per triangle corner.
std::vector<std::array<TexCoord, 3>> gridTexCoords(
    const std::vector<std::array<Index, 3>>& triangles, int nx, int ny);
// A mesh file's corner UVs (u, v) as map coordinates (u, 1 - v): a file's v = 0 is the
// image's bottom row.
std::vector<std::array<TexCoord, 3>> fileTexCoords(
    const std::vector<std::array<std::array<Real, 2>, 3>>& corner_uvs);

}  // namespace tomato::contact
