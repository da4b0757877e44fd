#include "io/ply_writer.h"

#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <ostream>

#include "core/error.h"
#include "io/atomic_file.h"

namespace tomato::io {
namespace {

void putFloat(std::string& out, Real value) {
    const float f = float(value);
    std::uint32_t u;
    std::memcpy(&u, &f, 4);
    if constexpr (std::endian::native == std::endian::big) u = __builtin_bswap32(u);
    char b[4];
    std::memcpy(b, &u, 4);
    out.append(b, 4);
}

}  // namespace

void writeFluidPly(const std::string& path, const Vec3Array& x, const Vec3Array& v,
                   const std::vector<Real>& density, const std::vector<Real>& pressure) {
    const std::size_t n = x.size();
    if (v.size() != n || density.size() != n || pressure.size() != n)
        throw InputError(
            "PLY '" + path + "': positions, velocities, densities and pressures differ in count (" +
            std::to_string(n) + ", " + std::to_string(v.size()) + ", " +
            std::to_string(density.size()) + ", " + std::to_string(pressure.size()) + ")");
    std::string body;
    body.reserve(n * 32);
    for (std::size_t i = 0; i < n; ++i) {
        const Real vals[8] = {x[i].x(), x[i].y(), x[i].z(),   v[i].x(),
                              v[i].y(), v[i].z(), density[i], pressure[i]};
        for (Real r : vals) {
            // float range too: a finite double beyond 3.4e38 would become inf.
            if (!std::isfinite(r) || std::abs(r) > 3.0e38)
                throw InputError("PLY '" + path + "': particle " + std::to_string(i) +
                                 " has a non-finite value; nothing written");
            putFloat(body, r);
        }
    }
    writeFileAtomically(
        path,
        [&](std::ostream& os) {
            os << "ply\nformat binary_little_endian 1.0\ncomment Tomato fluid particles\n"
               << "element vertex " << n << "\n"
               << "property float x\nproperty float y\nproperty float z\n"
               << "property float vx\nproperty float vy\nproperty float vz\n"
               << "property float density\nproperty float pressure\nend_header\n";
            os.write(body.data(), std::streamsize(body.size()));
        },
        true);
}

void writeMeshPly(const std::string& path, const Vec3Array& x, const Vec3Array& normals,
                  const std::vector<std::array<Index, 3>>& triangles) {
    const std::size_t n = x.size();
    if (normals.size() != n)
        throw InputError("PLY '" + path + "': " + std::to_string(normals.size()) + " normals for " +
                         std::to_string(n) + " vertices");
    std::string body;
    body.reserve(n * 24 + triangles.size() * 13);
    for (std::size_t i = 0; i < n; ++i) {
        const Real vals[6] = {x[i].x(),       x[i].y(),       x[i].z(),
                              normals[i].x(), normals[i].y(), normals[i].z()};
        for (Real r : vals) {
            if (!std::isfinite(r) || std::abs(r) > 3.0e38)
                throw InputError("PLY '" + path + "': vertex " + std::to_string(i) +
                                 " has a non-finite value; nothing written");
            putFloat(body, r);
        }
    }
    for (const auto& t : triangles) {
        body.push_back(char(3));
        for (Index k : t) {
            std::uint32_t u = std::uint32_t(k);
            if constexpr (std::endian::native == std::endian::big) u = __builtin_bswap32(u);
            char b[4];
            std::memcpy(b, &u, 4);
            body.append(b, 4);
        }
    }
    writeFileAtomically(
        path,
        [&](std::ostream& os) {
            os << "ply\nformat binary_little_endian 1.0\ncomment Tomato fluid surface\n"
               << "element vertex " << n << "\n"
               << "property float x\nproperty float y\nproperty float z\n"
               << "property float nx\nproperty float ny\nproperty float nz\n"
               << "element face " << triangles.size() << "\n"
               << "property list uchar int vertex_indices\nend_header\n";
            os.write(body.data(), std::streamsize(body.size()));
        },
        true);
}

}  // namespace tomato::io
