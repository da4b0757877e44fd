#include "scene/surface_maps.h"

#include "core/error.h"

namespace tomato {

std::shared_ptr<const contact::SurfaceMap> loadSurfaceMap(const SceneDesc& scene,
                                                          const MapDesc& maps,
                                                          const Provenance& where,
                                                          const std::string& who) {
    if (maps.empty()) return nullptr;
    try {
        return std::make_shared<const contact::SurfaceMap>(
            contact::SurfaceMap::load(resolveScenePath(scene, maps.file), maps.height));
    } catch (const InputError& e) {
        throw e.locatedAt(where.at("maps"), who + ": ");
    }
}

void requireMapUvs(bool has_uvs, const Provenance& where, const std::string& who,
                   const std::string& mesh_file) {
    if (has_uvs) return;
    throw InputError({{where.at("maps"),
                       who + ": its mesh '" + mesh_file +
                           "' has no texture coordinates, which its maps need (the map is laid "
                           "on the mesh by its UVs); export the mesh with UVs or remove 'maps'"}});
}

contact::MappedSurface clothSurface(std::shared_ptr<const contact::SurfaceMap> map,
                                    const cloth::ClothMesh& mesh) {
    return contact::MappedSurface(
        std::move(map), mesh.isGrid()
                            ? contact::gridTexCoords(mesh.triangles, mesh.grid_nx, mesh.grid_ny)
                            : contact::fileTexCoords(mesh.corner_uvs));
}

}  // namespace tomato
