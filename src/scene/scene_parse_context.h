#pragma once
// The state the scene grammar (grammar/scene.y, grammar/scene.l) works on while it reads
// one scene: the SceneDesc being filled, the diagnostics found so far, the include
// stack and the source positions Bison's locations carry. Internal to the parser: the
// public entry points are in scene/scene_parser.h.
#include <deque>
#include <string>
#include <string_view>
#include <vector>

#include "core/error.h"
#include "scene/scene_desc.h"
#include "scene/scene_parser.h"

namespace tomato::grammar {

// Bison's location type (api.location.type): a half-open span of source text. The file
// name points into SceneParseContext::file_names, which outlives the parse.
struct Position {
    const std::string* file = nullptr;
    int line = 1;
    int column = 1;
};
struct Span {
    Position begin, end;
    void step() { begin = end; }
    void columns(int n) { end.column += n; }
    void lines(int n) {
        end.line += n;
        end.column = 1;
    }
};

// The kind of block being read; names the context in messages ("not a cloth keyword").
enum class Block { Top, Scene, Cloth, Fluid, Obstacle, Camera, Light, Output, Emitter };

class SceneParseContext {
  public:
    SceneParseContext(const std::string& filename, const SceneParseOptions& options);

    SceneDesc scene;
    Span loc;  // the scanner's current token

    // --- diagnostics -------------------------------------------------------------
    SourceLocation at(const Span& s) const;
    SourceLocation at(const Position& p) const;
    void error(const Span& s, std::string message);        // semantic (validation still runs)
    void syntaxError(const Span& s, std::string message);  // syntax/lexical (it does not)
    const std::vector<Diagnostic>& diagnostics() const { return diagnostics_; }
    bool hadSyntaxError() const { return syntax_errors_ > 0; }

    // --- blocks ------------------------------------------------------------------
    void beginScene(const std::string& name, const Span& name_at);
    void beginCloth(const std::string& name, const Span& name_at);
    void beginFluid(const std::string& name, const Span& name_at);
    void beginObstacle(const std::string& name, const Span& name_at);
    void beginCamera(const Span& keyword_at);
    void beginLight(const Span& keyword_at);
    void beginOutput(const Span& keyword_at);
    void beginEmitter(EmitterKind kind, const Span& keyword_at);
    void endBlock();  // checks what a block requires, pops it
    Block block() const { return blocks_.empty() ? Block::Top : blocks_.back().kind; }
    std::string openBlockDescription() const;  // "cloth \"hanky\" opened at f:3:3"

    ClothDesc& cloth() { return scene.cloths.back(); }
    FluidDesc& fluid() { return scene.fluids.back(); }
    EmitterDesc& emitter() { return scene.fluids.back().emitters.back(); }
    ObstacleDesc& obstacle() { return scene.obstacles.back(); }
    CameraDesc& camera() { return *scene.camera; }
    LightDesc& light() { return scene.lights.back(); }
    OutputDesc& output() { return scene.output; }

    // Records `keyword` at `s` in `where`; false (and an error) when it is there already.
    bool key(Provenance& where, const char* keyword, const Span& s);

    // --- values ------------------------------------------------------------------
    int toInt(double v, const Span& s);
    void unknownKeyword(const std::string& word, const Span& s);
    void setDamping(const std::string& word, const Span& s);
    void setIntegrator(const std::string& word, const Span& s);
    void setClothSolver(const std::string& word, const Span& s);
    void setOnInstability(const std::string& word, const Span& s);
    void setFilterForm(const std::string& word, const Span& s);
    void setFluidSolver(const std::string& word, const Span& s);
    void setPinWord(const std::string& word, const Span& s);
    void setVisibility(const std::string& word, const Span& s);
    void setSelfContact(const std::string& word, const Span& s);
    void setSurfaceField(const std::string& word, const Span& s);
    void setClothColor(const std::string& word, const Span& s);
    void setParticleColor(const std::string& word, const Span& s);
    void quoteNameError(const std::string& name, const Span& s);
    void missingNameError(const char* block, const Span& brace);

    // --- includes (called by the scanner) ----------------------------------------
    // Reads the file an `include "path"` names; false (and an error) when it cannot.
    bool enterInclude(const std::string& path, const Span& path_at, std::string& text);
    void leaveInclude();                 // back in the including file, its position restored
    std::vector<void*> include_buffers;  // the scanner's suspended buffers (YY_BUFFER_STATE)
    Span include_at;                     // where the `include` keyword being read began
    std::size_t includeDepth() const { return includes_.size(); }
    void pushRootFile(const std::string& canonical_path);

    // The file name tokens of the root text carry.
    const std::string* rootFile() const { return &file_names.front(); }
    std::deque<std::string> file_names;  // stable addresses for Position::file

  private:
    struct OpenBlock {
        Block kind;
        Span at;
        std::string name;
    };
    struct IncludeFrame {
        std::string canonical;  // for cycle detection
        Span resume;            // the including file's position after the include
    };
    SceneParseOptions options_;
    std::vector<Diagnostic> diagnostics_;
    int syntax_errors_ = 0;
    std::vector<OpenBlock> blocks_;
    std::vector<std::string> file_stack_;     // canonical paths, root first (cycle check)
    std::vector<std::string> display_stack_;  // the same files as messages name them
    std::vector<IncludeFrame> includes_;
    bool scene_seen_ = false;
    bool output_seen_ = false;
    static constexpr std::size_t kMaxDiagnostics = 50;
};

// Scans and parses `text` (the root file's contents) into ctx (grammar/scene.l).
void runSceneGrammar(const std::string& text, SceneParseContext& ctx);

}  // namespace tomato::grammar
