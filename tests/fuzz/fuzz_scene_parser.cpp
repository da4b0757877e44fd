// libFuzzer target for the scene parser (scripts/fuzz.sh): any byte string must either
// parse or throw InputError — never crash, hang, leak or trip a sanitizer. A scene that
// parses must survive the writer round trip: parse(write(s)) == s.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "scene/scene_parser.h"
#include "scene/scene_writer.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string text(reinterpret_cast<const char*>(data), size);
    tomato::SceneParseOptions options;
    options.allow_includes = false;  // no file access from fuzz input
    // Keep the statements this build cannot honour yet, as the studio does: the writer
    // must round-trip them too.
    options.accept_unavailable = true;
    tomato::SceneDesc scene;
    try {
        scene = tomato::parseSceneString(text, "<string>", options);
    } catch (const tomato::InputError& e) {
        if (e.diagnostics().empty()) std::abort();  // an error must say what is wrong
        return 0;
    }
    const std::string written = tomato::writeScene(scene);
    try {
        const tomato::SceneDesc back = tomato::parseSceneString(written, "<string>", options);
        if (!(back == scene)) {
            std::fprintf(stderr, "round trip changed the scene:\n%s\n", written.c_str());
            std::abort();
        }
    } catch (const tomato::InputError& e) {
        std::fprintf(stderr, "written scene does not parse:\n%s\n%s\n", e.what(), written.c_str());
        std::abort();
    }
    return 0;
}
