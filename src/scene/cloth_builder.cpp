#include "scene/cloth_builder.h"

#include "scene/mesh_import.h"

namespace tomato {

cloth::ClothMesh buildClothMesh(const SceneDesc& scene, const ClothDesc& desc) {
    if (desc.shape == ClothShape::Grid)
        return cloth::makeGrid(desc.grid_nx, desc.grid_ny, desc.size_x, desc.size_y, desc.center);
    const std::string path = resolveScenePath(scene, desc.mesh);
    TriangleMesh mesh;
    try {
        mesh = importMesh(path);
    } catch (const InputError& e) {
        // Point at the scene's `mesh` keyword as well as at the file itself.
        std::vector<Diagnostic> ds;
        for (const auto& d : e.diagnostics())
            ds.push_back({desc.where.at("mesh"), "cloth \"" + desc.name + "\": " + d.str()});
        throw InputError(ds);
    }
    cloth::ClothMesh out;
    out.rest.reserve(mesh.vertices.size());
    for (const Vec3& p : mesh.vertices) out.rest.push_back(desc.scale * p + desc.translate);
    out.triangles = std::move(mesh.triangles);
    return out;
}

std::vector<Index> pinnedVertices(const ClothDesc& desc, Index vertex_count) {
    switch (desc.pin_mode) {
        case PinMode::None: return {};
        case PinMode::Corners:
            if (desc.shape != ClothShape::Grid)
                throw InputError({{desc.where.at("pin"),
                                   "cloth \"" + desc.name +
                                       "\": `pin corners` needs a grid cloth; list vertex indices for a mesh"}});
            return cloth::gridCorners(desc.grid_nx, desc.grid_ny);
        case PinMode::Indices: {
            std::vector<Index> out;
            for (int i : desc.pins) {
                if (i < 0 || i >= vertex_count)
                    throw InputError({{desc.where.at("pin"),
                                       "cloth \"" + desc.name + "\": pin index " + std::to_string(i) +
                                           " is out of range, the cloth has " + std::to_string(vertex_count) +
                                           " vertices (0.." + std::to_string(vertex_count - 1) + ")"}});
                out.push_back(Index(i));
            }
            return out;
        }
    }
    return {};
}

cloth::Cloth buildCloth(const SceneDesc& scene, const ClothDesc& desc) {
    cloth::ClothMesh mesh = buildClothMesh(scene, desc);
    const auto n = static_cast<Index>(mesh.rest.size());
    std::vector<Index> pins = pinnedVertices(desc, n);
    return cloth::Cloth(std::move(mesh), desc.material, std::move(pins), desc.integrator);
}

}  // namespace tomato
