#include "scene/scene_parser.h"

#include <filesystem>
#include <fstream>
#include <iterator>

#include "scene/scene_confinement.h"
#include "scene/scene_parse_context.h"
#include "scene/scene_validation.h"

namespace tomato {

namespace {

SceneDesc parseText(const std::string& text, const std::string& filename,
                    const SceneParseOptions& options, const std::string& canonical_root) {
    grammar::SceneParseContext ctx(filename, options);
    if (!canonical_root.empty()) ctx.pushRootFile(canonical_root);
    grammar::runSceneGrammar(text, ctx);
    std::vector<Diagnostic> diagnostics = ctx.diagnostics();
    if (diagnostics.empty() && ctx.scene.where.loc.line == 0) {
        diagnostics.push_back({SourceLocation{filename, 1, 1},
                               "no scene: a scene file holds scene \"name\" { ... }"});
    }
    SceneDesc scene = std::move(ctx.scene);
    if (filename != "<string>") scene.source_file = filename;
    // Values are checked only once the text parsed cleanly: after a syntax error the
    // desc is partial and would draw false alarms.
    // Confinement before validation: a file outside the folder is refused before anything
    // (even whether it exists) is looked up.
    if (!options.confine.empty() && !ctx.hadSyntaxError() && ctx.scene.where.loc.line > 0) {
        try {
            confineScene(scene, options.confine);
        } catch (const InputError& e) {
            diagnostics.insert(diagnostics.end(), e.diagnostics().begin(), e.diagnostics().end());
            throw InputError(std::move(diagnostics));
        }
    }
    if (!ctx.hadSyntaxError() && ctx.scene.where.loc.line > 0) {
        auto more = validateScene(
            scene, options.accept_unavailable ? Unavailable::Accept : Unavailable::Reject);
        diagnostics.insert(diagnostics.end(), more.begin(), more.end());
    }
    if (!diagnostics.empty()) throw InputError(std::move(diagnostics));
    return scene;
}

}  // namespace

SceneDesc parseSceneString(const std::string& text, const std::string& filename) {
    return parseSceneString(text, filename, SceneParseOptions{});
}

SceneDesc parseSceneString(const std::string& text, const std::string& filename,
                           const SceneParseOptions& options) {
    if (text.size() > options.max_file_bytes)
        throw InputError({Diagnostic{
            SourceLocation{filename, 0, 0},
            "scene text is larger than " + std::to_string(options.max_file_bytes) + " bytes"}});
    std::string canonical;
    if (filename != "<string>") {
        std::error_code ec;
        canonical = std::filesystem::weakly_canonical(filename, ec).string();
    }
    return parseText(text, filename, options, canonical);
}

SceneDesc parseSceneFile(const std::string& path) {
    return parseSceneFile(path, SceneParseOptions{});
}

SceneDesc parseSceneFile(const std::string& path, const SceneParseOptions& options) {
    namespace fs = std::filesystem;
    std::error_code ec;
    const auto st = fs::status(path, ec);
    const auto fail = [&](const std::string& why) {
        return InputError({Diagnostic{SourceLocation{path, 0, 0}, why}});
    };
    if (!fs::exists(st))
        throw fail(
            "cannot open scene file: no such file; check the path (scenes/ holds the samples)");
    if (!fs::is_regular_file(st))
        throw fail("cannot open scene file: not a regular file; give the path of a .tomato file");
    if (fs::file_size(path, ec) > options.max_file_bytes)
        throw fail("scene file is larger than " + std::to_string(options.max_file_bytes) +
                   " bytes");
    std::ifstream in(path, std::ios::binary);
    if (!in) throw fail("cannot open scene file: it cannot be read; check its permissions");
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    return parseText(text, path, options, fs::weakly_canonical(path, ec).string());
}

}  // namespace tomato
