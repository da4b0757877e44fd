#include "cloth/cloth_mesh.h"

#include <cmath>
#include <string>

#include "core/error.h"

namespace tomato::cloth {

ClothMesh makeGrid(int nx, int ny, Real size_x, Real size_y, const Vec3& center) {
    if (nx < 2 || ny < 2)
        throw InputError("cloth grid needs at least 2x2 vertices, got " + std::to_string(nx) + "x" +
                         std::to_string(ny));
    if (!(size_x > 0) || !(size_y > 0))
        throw InputError("cloth grid size must be > 0, got " + std::to_string(size_x) + " x " +
                         std::to_string(size_y));
    ClothMesh mesh;
    mesh.grid_nx = nx;
    mesh.grid_ny = ny;
    mesh.rest.resize(static_cast<std::size_t>(nx) * ny);
    for (int j = 0; j < ny; ++j)
        for (int i = 0; i < nx; ++i) {
            const Real u = Real(i) / (nx - 1) - 0.5, w = Real(j) / (ny - 1) - 0.5;
            mesh.rest[i + nx * j] = center + Vec3(u * size_x, 0, w * size_y);
        }
    mesh.triangles.reserve(2 * static_cast<std::size_t>(nx - 1) * (ny - 1));
    for (int j = 0; j + 1 < ny; ++j)
        for (int i = 0; i + 1 < nx; ++i) {
            const Index a = i + nx * j, b = a + 1, c = a + nx, d = c + 1;
            // Alternate the diagonal so the sheet has no preferred shear direction.
            if ((i + j) % 2 == 0) {
                mesh.triangles.push_back({a, c, d});
                mesh.triangles.push_back({a, d, b});
            } else {
                mesh.triangles.push_back({a, c, b});
                mesh.triangles.push_back({b, c, d});
            }
        }
    return mesh;
}

std::vector<Index> gridCorners(int nx, int ny) { return {0, nx - 1, nx * (ny - 1), nx * ny - 1}; }

void validate(const ClothMesh& mesh) {
    if (mesh.rest.empty())
        throw InputError("the mesh has no vertices; a cloth needs a triangle mesh");
    const Index n = static_cast<Index>(mesh.rest.size());
    for (const Vec3& p : mesh.rest)
        if (!p.allFinite())
            throw InputError(
                "a vertex position is not finite (NaN or infinite); fix the mesh file or the "
                "cloth's scale");
    for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
        const auto& tri = mesh.triangles[t];
        for (Index v : tri)
            if (v < 0 || v >= n)
                throw InputError("triangle " + std::to_string(t) +
                                 " (counting from 0) has vertex index " + std::to_string(v) +
                                 " outside 0.." + std::to_string(n - 1) +
                                 "; fix that face's indices in the mesh file");
        if (tri[0] == tri[1] || tri[1] == tri[2] || tri[0] == tri[2])
            // Triangle numbers count the mesh's faces after triangulation; a repeat also
            // comes from two distinct vertices at one position, which import joins.
            throw InputError(
                "triangle " + std::to_string(t) + " (counting from 0) uses vertex " +
                std::to_string(tri[0] == tri[1] || tri[0] == tri[2] ? tri[0] : tri[1]) +
                " twice; remove that degenerate face from the mesh file, or move apart "
                "vertices that share a position");
    }
}

std::vector<Real> lumpedMasses(const ClothMesh& mesh, Real total_mass) {
    if (!(total_mass > 0))
        throw InputError("cloth mass must be > 0, got " + std::to_string(total_mass));
    validate(mesh);
    const std::size_t n = mesh.rest.size();
    std::vector<Real> area(n, 0.0);
    for (const auto& t : mesh.triangles) {
        const Vec3& a = mesh.rest[t[0]];
        const Real A = 0.5 * (mesh.rest[t[1]] - a).cross(mesh.rest[t[2]] - a).norm();
        for (Index v : t) area[v] += A / 3;
    }
    Real sum = 0;
    std::size_t with_area = 0;
    for (Real a : area)
        if (a > 0) sum += a, ++with_area;
    std::vector<Real> mass(n);
    if (with_area == 0) {
        // All degenerate (or no triangles): share the mass equally.
        for (auto& m : mass) m = total_mass / Real(n);
        return mass;
    }
    // Vertices without area get the mean share of the others, then everything is rescaled
    // so the total is exact.
    const Real mean = sum / Real(with_area);
    Real total = 0;
    for (std::size_t i = 0; i < n; ++i) total += (area[i] > 0 ? area[i] : mean);
    for (std::size_t i = 0; i < n; ++i)
        mass[i] = (area[i] > 0 ? area[i] : mean) * total_mass / total;
    return mass;
}

}  // namespace tomato::cloth
