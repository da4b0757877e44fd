#include "contact/mapped_surface.h"

#include <algorithm>

namespace tomato::contact {

MappedSurface::MappedSurface(std::shared_ptr<const SurfaceMap> map,
                             std::vector<std::array<TexCoord, 3>> corners)
    : map_(std::move(map)), corners_(std::move(corners)) {
    max_height_.reserve(corners_.size());
    for (const auto& c : corners_) {
        const TexCoord lo{std::min({c[0][0], c[1][0], c[2][0]}),
                          std::min({c[0][1], c[1][1], c[2][1]})};
        const TexCoord hi{std::max({c[0][0], c[1][0], c[2][0]}),
                          std::max({c[0][1], c[1][1], c[2][1]})};
        max_height_.push_back(map_->maxHeight(lo, hi));
    }
}

MapContact MappedSurface::at(Index tri, Real u, Real v, Real w, const Vec3& a, const Vec3& b,
                             const Vec3& c, const Vec3& n_side) const {
    MapContact out;
    const MapSample s = map_->sample(texCoord(tri, u, v, w));
    out.hole = s.hole;
    out.lift = s.height;
    out.normal_scale = s.normal_scale;
    out.tangential_scale = s.tangential_scale;
    out.normal = mappedNormal(n_side, a, b, c, corners(tri), s.dh_ds, s.dh_dt);
    return out;
}

std::vector<std::array<TexCoord, 3>> gridTexCoords(
    const std::vector<std::array<Index, 3>>& triangles, int nx, int ny) {
    std::vector<std::array<TexCoord, 3>> out;
    out.reserve(triangles.size());
    const Real dx = nx > 1 ? Real(1) / Real(nx - 1) : 0, dy = ny > 1 ? Real(1) / Real(ny - 1) : 0;
    for (const auto& t : triangles) {
        std::array<TexCoord, 3> c;
        for (int k = 0; k < 3; ++k)
            c[std::size_t(k)] = {Real(t[std::size_t(k)] % nx) * dx,
                                 Real(t[std::size_t(k)] / nx) * dy};
        out.push_back(c);
    }
    return out;
}

std::vector<std::array<TexCoord, 3>> fileTexCoords(
    const std::vector<std::array<std::array<Real, 2>, 3>>& corner_uvs) {
    std::vector<std::array<TexCoord, 3>> out;
    out.reserve(corner_uvs.size());
    for (const auto& t : corner_uvs)
        out.push_back({TexCoord{t[0][0], 1 - t[0][1]}, TexCoord{t[1][0], 1 - t[1][1]},
                       TexCoord{t[2][0], 1 - t[2][1]}});
    return out;
}

}  // namespace tomato::contact
