#include "scene/cloth_builder.h"

#include "core/error.h"
#include "scene/mesh_import.h"
#include "scene/surface_maps.h"

namespace tomato {

namespace {

std::string quoted(const std::string& s) { return "\"" + s + "\""; }

// What names the cloth's geometry in a message: the cloth, and its mesh file if any.
std::string subject(const ClothDesc& desc) {
    std::string s = "cloth " + quoted(desc.name);
    if (desc.shape == ClothShape::Mesh) s += ", mesh file " + quoted(desc.mesh);
    return s;
}

}  // namespace

cloth::ClothMesh buildClothMesh(const SceneDesc& scene, const ClothDesc& desc) {
    if (desc.shape == ClothShape::Grid) {
        try {
            return cloth::makeGrid(desc.grid_nx, desc.grid_ny, desc.size_x, desc.size_y,
                                   desc.center);
        } catch (const InputError& e) {
            throw e.locatedAt(desc.where.at("grid"), subject(desc) + ": ");
        }
    }
    const std::string path = resolveScenePath(scene, desc.mesh);
    const SourceLocation& at = desc.where.at("mesh");
    TriangleMesh mesh;
    try {
        mesh = importMesh(path);  // its messages name the file
    } catch (const InputError& e) {
        throw e.locatedAt(at, "cloth " + quoted(desc.name) + ": ");
    }
    cloth::ClothMesh out;
    out.rest.reserve(mesh.vertices.size());
    for (const Vec3& p : mesh.vertices) out.rest.push_back(desc.scale * p + desc.translate);
    out.triangles = std::move(mesh.triangles);
    out.corner_uvs = std::move(mesh.corner_uvs);
    if (!desc.maps.empty())
        requireMapUvs(out.hasUvs(), desc.where, "cloth " + quoted(desc.name), desc.mesh);
    // Checked here rather than first in the Cloth constructor, where the error would no
    // longer know which file it came from.
    try {
        cloth::validate(out);
    } catch (const InputError& e) {
        throw e.locatedAt(at, "cloth " + quoted(desc.name) + ", mesh file " + quoted(path) + ": ");
    }
    return out;
}

std::vector<Index> pinnedVertices(const ClothDesc& desc, Index vertex_count) {
    switch (desc.pin_mode) {
        case PinMode::None:
            return {};
        case PinMode::Corners:
            if (desc.shape != ClothShape::Grid)
                throw InputError(
                    {{desc.where.at("pin"),
                      subject(desc) +
                          ": `pin corners` needs a grid cloth; list vertex indices for a mesh"}});
            return cloth::gridCorners(desc.grid_nx, desc.grid_ny);
        case PinMode::Indices: {
            std::vector<Index> out;
            for (int i : desc.pins) {
                if (i < 0 || i >= vertex_count)
                    throw InputError(
                        {{desc.where.at("pin"),
                          subject(desc) + ": pin index " + std::to_string(i) +
                              " is out of range, the cloth has " + std::to_string(vertex_count) +
                              " vertices; use indices 0.." + std::to_string(vertex_count - 1)}});
                out.push_back(Index(i));
            }
            return out;
        }
    }
    return {};
}

cloth::Cloth buildCloth(const ClothDesc& desc, cloth::ClothMesh mesh) {
    const auto n = static_cast<Index>(mesh.rest.size());
    std::vector<Index> pins = pinnedVertices(desc, n);
    try {
        return cloth::Cloth(std::move(mesh), desc.material, std::move(pins), desc.integrator);
    } catch (const InputError& e) {
        throw e.locatedAt(desc.where.loc, subject(desc) + ": ");
    }
}

cloth::Cloth buildCloth(const SceneDesc& scene, const ClothDesc& desc) {
    return buildCloth(desc, buildClothMesh(scene, desc));
}

}  // namespace tomato
