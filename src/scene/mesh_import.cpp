#include "scene/mesh_import.h"

#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <assimp/Importer.hpp>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>

#include "core/error.h"

namespace tomato {

namespace {

// The path is in the message, not only in the location, because a builder re-locates
// the diagnostic at the scene statement that names the file (cloth_builder.cpp,
// fluid_builder.cpp) and the user still needs to know which file is bad.
[[noreturn]] void fail(const std::string& path, const std::string& what) {
    throw InputError(std::vector<Diagnostic>{
        Diagnostic{SourceLocation{}, "mesh file \"" + path + "\": " + what}});
}

}  // namespace

TriangleMesh importMesh(const std::string& path) {
    namespace fs = std::filesystem;
    std::error_code ec;
    if (!fs::exists(path, ec))
        fail(path,
             "mesh file not found; check the path (relative paths are resolved against the scene "
             "file's folder)");
    if (!fs::is_regular_file(path, ec)) fail(path, "mesh path is not a regular file");
    if (fs::file_size(path, ec) == 0)
        fail(path, "mesh file is empty; expected an OBJ, PLY or STL triangle mesh");
    {
        std::ifstream probe(path, std::ios::binary);
        if (!probe) fail(path, "mesh file cannot be opened for reading; check its permissions");
    }

    Assimp::Importer importer;
    // Points and lines are kept (not dropped) so that a file of lines is reported as
    // such instead of as "empty".
    const unsigned flags =
        aiProcess_Triangulate | aiProcess_JoinIdenticalVertices | aiProcess_ValidateDataStructure;
    const aiScene* scene = importer.ReadFile(path, flags);
    if (!scene || (scene->mFlags & AI_SCENE_FLAGS_INCOMPLETE) || !scene->mRootNode) {
        std::string why = importer.GetErrorString();
        fail(path, "cannot read mesh (" +
                       (why.empty() ? std::string("unknown format or corrupt file") : why) +
                       "); expected an OBJ, PLY or STL triangle mesh");
    }

    TriangleMesh out;
    std::size_t non_triangles = 0;
    bool every_mesh_has_uvs = scene->mNumMeshes > 0;
    for (unsigned m = 0; m < scene->mNumMeshes; ++m)
        every_mesh_has_uvs = every_mesh_has_uvs && scene->mMeshes[m]->HasTextureCoords(0);
    // assimp joins only vertices that agree in every attribute, so a UV seam or a split
    // normal leaves two vertices at one position; those are welded here (by exact
    // position, across all the file's meshes), and the UVs stay with the corners.
    std::map<std::array<Real, 3>, Index> by_position;
    for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
        const aiMesh* mesh = scene->mMeshes[m];
        std::vector<Index> welded(mesh->mNumVertices);
        for (unsigned v = 0; v < mesh->mNumVertices; ++v) {
            const aiVector3D& p = mesh->mVertices[v];
            Vec3 q(p.x, p.y, p.z);
            if (!q.allFinite())
                fail(path, "vertex " + std::to_string(v) + " has a non-finite coordinate");
            const auto [it, added] = by_position.emplace(std::array<Real, 3>{q.x(), q.y(), q.z()},
                                                         static_cast<Index>(out.vertices.size()));
            if (added) out.vertices.push_back(q);
            welded[v] = it->second;
        }
        for (unsigned f = 0; f < mesh->mNumFaces; ++f) {
            const aiFace& face = mesh->mFaces[f];
            if (face.mNumIndices != 3) {
                ++non_triangles;
                continue;
            }
            const unsigned* c = face.mIndices;
            out.triangles.push_back({welded[c[0]], welded[c[1]], welded[c[2]]});
            if (every_mesh_has_uvs) {
                CornerUvs uv;
                for (int k = 0; k < 3; ++k) {
                    const aiVector3D& t = mesh->mTextureCoords[0][c[k]];
                    uv[k] = {t.x, t.y};
                    if (!std::isfinite(uv[k][0]) || !std::isfinite(uv[k][1]))
                        fail(path,
                             "face " + std::to_string(f) + " has a non-finite texture coordinate");
                }
                out.corner_uvs.push_back(uv);
            }
        }
    }
    if (out.triangles.empty()) {
        if (non_triangles > 0)
            fail(path, "mesh has no triangles, only " + std::to_string(non_triangles) +
                           " point or line primitives; expected a triangle (or polygon) mesh");
        fail(path, "mesh has no faces; expected a triangle mesh");
    }
    if (non_triangles > 0)
        fail(path, "mesh mixes triangles with " + std::to_string(non_triangles) +
                       " point or line primitives; remove them (a cloth or obstacle needs "
                       "triangles only)");

    // Drop vertices no triangle uses (e.g. from a stray point primitive) so that every
    // cloth vertex gets mass from some triangle.
    std::vector<Index> remap(out.vertices.size(), -1);
    Vec3Array used;
    for (auto& t : out.triangles)
        for (Index& i : t) {
            if (remap[i] < 0) {
                remap[i] = Index(used.size());
                used.push_back(out.vertices[i]);
            }
            i = remap[i];
        }
    out.vertices = std::move(used);
    return out;
}

}  // namespace tomato
