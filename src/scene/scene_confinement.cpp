#include "scene/scene_confinement.h"

#include <cctype>
#include <filesystem>

#include "scene/scene_keywords.h"

namespace tomato {

namespace fs = std::filesystem;

bool insideFolder(const std::string& path, const std::string& dir) {
    std::error_code ec1, ec2;
    const fs::path p = fs::weakly_canonical(fs::absolute(path), ec1);
    const fs::path d = fs::weakly_canonical(fs::absolute(dir), ec2);
    if (ec1 || ec2) return false;
    // Component by component, so that /data/run2 is not inside /data/run.
    auto pi = p.begin();
    for (auto di = d.begin(); di != d.end(); ++di, ++pi) {
        if (di->empty()) continue;  // the trailing "" of "/dir/"
        if (pi == p.end() || *pi != *di) return false;
    }
    return true;
}

void confineScene(const SceneDesc& scene, const std::string& dir) {
    std::vector<Diagnostic> issues;
    auto check = [&](const std::string& written, const std::string& what, const Provenance& where,
                     const char* key) {
        if (written.empty()) return;
        const std::string resolved = resolveScenePath(scene, written);
        if (insideFolder(resolved, dir)) return;
        std::error_code ec;
        const std::string canonical = fs::weakly_canonical(fs::absolute(resolved), ec).string();
        issues.push_back({where.at(key), what + " '" + written +
                                             "' is outside the confinement folder " + dir +
                                             " (--confine; resolved to " + canonical +
                                             "); copy the file into that folder"});
    };
    for (const ClothDesc& c : scene.cloths) {
        if (c.shape == ClothShape::Mesh)
            check(c.mesh, "cloth \"" + c.name + "\": mesh", c.where, "mesh");
        check(c.texture, "cloth \"" + c.name + "\": texture", c.where, "texture");
        check(c.maps.file, "cloth \"" + c.name + "\": maps", c.where, "maps");
    }
    for (const ObstacleDesc& o : scene.obstacles) {
        const std::string who = "obstacle \"" + o.name + "\": ";
        if (o.shape == ObstacleShape::Mesh) check(o.mesh, who + "mesh", o.where, "mesh");
        check(o.maps.file, who + "maps", o.where, "maps");
        check(o.texture, who + "texture", o.where, "texture");
    }
    if (!issues.empty()) throw InputError(std::move(issues));
}

bool looksLikeSceneText(const std::string& text) {
    std::size_t i = 0;
    for (;;) {
        while (i < text.size() && std::isspace(static_cast<unsigned char>(text[i]))) ++i;
        if (i < text.size() && text[i] == '#') {
            while (i < text.size() && text[i] != '\n') ++i;
            continue;
        }
        break;
    }
    if (i == text.size()) return true;  // empty or comments only: a harmless include
    if (text[i] == '}') return true;
    std::size_t j = i;
    while (j < text.size() && (std::isalnum(static_cast<unsigned char>(text[j])) || text[j] == '_'))
        ++j;
    const std::string_view word(text.data() + i, j - i);
    if (word.empty()) return false;
    for (const KeywordBlock& b : sceneKeywordBlocks())
        for (std::string_view k : b.keywords)
            if (k == word) return true;
    return word == "include" || word == "scene";
}

}  // namespace tomato
