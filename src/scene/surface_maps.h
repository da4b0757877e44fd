#pragma once
// Reading the `maps` of cloths and mesh obstacles (thesis sec. 6.4; contact/surface_map.h)
// for the contact stage, and laying a cloth's map on its triangles. Errors are InputErrors
// at the object's `maps` keyword naming the object and the file (exit status 2).
#include <memory>
#include <string>

#include "cloth/cloth_mesh.h"
#include "contact/mapped_surface.h"
#include "scene/scene_desc.h"

namespace tomato {

// The decoded map of `maps` (null when there is none). `who` names the object
// ("obstacle \"sheet\"").
std::shared_ptr<const contact::SurfaceMap> loadSurfaceMap(const SceneDesc& scene,
                                                          const MapDesc& maps,
                                                          const Provenance& where,
                                                          const std::string& who);

// A mapped mesh must carry texture coordinates: the InputError naming the object and
// its mesh file otherwise.
void requireMapUvs(bool has_uvs, const Provenance& where, const std::string& who,
                   const std::string& mesh_file);

// The map on a cloth's triangles: a grid's (i / (NX - 1), j / (NY - 1)), else the
// mesh's UVs.
contact::MappedSurface clothSurface(std::shared_ptr<const contact::SurfaceMap> map,
                                    const cloth::ClothMesh& mesh);

}  // namespace tomato
