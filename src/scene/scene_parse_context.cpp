#include "scene/scene_parse_context.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>

#include "scene/scene_confinement.h"
#include "scene/scene_keywords.h"
#include "scene/scene_writer.h"

namespace tomato::grammar {

namespace fs = std::filesystem;

SceneParseContext::SceneParseContext(const std::string& filename, const SceneParseOptions& options)
    : options_(options) {
    file_names.push_back(filename);
    loc.begin.file = loc.end.file = &file_names.front();
    display_stack_.push_back(filename);
}

// ---- diagnostics ----------------------------------------------------------------------

SourceLocation SceneParseContext::at(const Position& p) const {
    return SourceLocation{p.file ? *p.file : std::string(), p.line, p.column};
}
SourceLocation SceneParseContext::at(const Span& s) const { return at(s.begin); }

void SceneParseContext::error(const Span& s, std::string message) {
    if (diagnostics_.size() < kMaxDiagnostics) {
        diagnostics_.push_back(Diagnostic{at(s), std::move(message)});
    } else if (diagnostics_.size() == kMaxDiagnostics) {
        diagnostics_.push_back(Diagnostic{at(s), "too many errors, stopping here"});
    }
}

void SceneParseContext::syntaxError(const Span& s, std::string message) {
    ++syntax_errors_;
    error(s, std::move(message));
}

namespace {
// "3:5" in the same file, "other.tomato:3:5" elsewhere.
std::string shortWhere(const SourceLocation& first, const SourceLocation& now) {
    const std::string lc = std::to_string(first.line) + ":" + std::to_string(first.column);
    return first.file == now.file ? lc : first.file + ":" + lc;
}
}  // namespace

bool SceneParseContext::key(Provenance& where, const char* keyword, const Span& s) {
    auto [it, inserted] = where.keys.emplace(keyword, at(s));
    if (!inserted) {
        error(s, std::string("'") + keyword + "' given twice in this block (first at " +
                     shortWhere(it->second, at(s)) + ")");
    }
    return inserted;
}

// ---- blocks ---------------------------------------------------------------------------

void SceneParseContext::beginScene(const std::string& name, const Span& name_at) {
    if (scene_seen_) {
        error(name_at, "only one scene per file (the first is at " +
                           shortWhere(scene.where.loc, at(name_at)) + ")");
    } else {
        scene.name = name;
        scene.where.loc = at(name_at);
        scene_seen_ = true;
    }
    blocks_.push_back({Block::Scene, name_at, name});
}

void SceneParseContext::beginCloth(const std::string& name, const Span& name_at) {
    ClothDesc c;
    c.name = name;
    c.where.loc = at(name_at);
    scene.cloths.push_back(std::move(c));
    blocks_.push_back({Block::Cloth, name_at, name});
}

void SceneParseContext::beginFluid(const std::string& name, const Span& name_at) {
    FluidDesc f;
    f.name = name;
    f.settings.name = name;
    f.where.loc = at(name_at);
    scene.fluids.push_back(std::move(f));
    blocks_.push_back({Block::Fluid, name_at, name});
}

void SceneParseContext::beginObstacle(const std::string& name, const Span& name_at) {
    ObstacleDesc o;
    o.name = name;
    o.where.loc = at(name_at);
    scene.obstacles.push_back(std::move(o));
    blocks_.push_back({Block::Obstacle, name_at, name});
}

void SceneParseContext::beginCamera(const Span& keyword_at) {
    if (scene.camera) {
        error(keyword_at, "only one camera per scene (the first is at " +
                              shortWhere(scene.camera->where.loc, at(keyword_at)) + ")");
    } else {
        scene.camera.emplace();
        scene.camera->where.loc = at(keyword_at);
    }
    blocks_.push_back({Block::Camera, keyword_at, {}});
}

void SceneParseContext::beginLight(const Span& keyword_at) {
    scene.lights.emplace_back();
    scene.lights.back().where.loc = at(keyword_at);
    blocks_.push_back({Block::Light, keyword_at, {}});
}

void SceneParseContext::beginOutput(const Span& keyword_at) {
    if (output_seen_) {
        error(keyword_at, "only one output block per scene (the first is at " +
                              shortWhere(scene.output.where.loc, at(keyword_at)) + ")");
    } else {
        // An output block lists everything that is on: start from all off.
        OutputDesc o;
        o.obj = o.ply = o.png = o.rib = o.surface = false;
        o.where.loc = at(keyword_at);
        scene.output = std::move(o);
        output_seen_ = true;
    }
    blocks_.push_back({Block::Output, keyword_at, {}});
}

void SceneParseContext::beginEmitter(EmitterKind kind, const Span& keyword_at) {
    EmitterDesc e;
    e.settings.kind = kind;
    e.where.loc = at(keyword_at);
    scene.fluids.back().emitters.push_back(std::move(e));
}

namespace {
bool has(const Provenance& p, const char* k) { return p.keys.count(k) > 0; }

const char* shapeWord(ObstacleShape s) {
    switch (s) {
        case ObstacleShape::Mesh:
            return "mesh";
        case ObstacleShape::Box:
            return "box";
        case ObstacleShape::Plane:
            return "plane";
        case ObstacleShape::Sphere:
            return "sphere";
    }
    return "";
}
}  // namespace

void SceneParseContext::endBlock() {
    if (blocks_.empty()) return;
    const OpenBlock b = blocks_.back();
    blocks_.pop_back();
    // After a syntax error the block may be partial: its checks would be false alarms.
    if (hadSyntaxError()) return;
    // A block that lacks what it needs or mixes shapes is a structural error: like a
    // syntax error, it stops validation (whose findings would repeat it).
    const auto error_at = [&](const SourceLocation& where, std::string message) {
        ++syntax_errors_;
        if (diagnostics_.size() <= kMaxDiagnostics)
            diagnostics_.push_back({where, std::move(message)});
    };
    switch (b.kind) {
        case Block::Cloth: {
            const ClothDesc& c = scene.cloths.back();
            const auto& k = c.where.keys;
            if (has(c.where, "grid") && has(c.where, "mesh")) {
                const auto& g = k.at("grid");
                const auto& m = k.at("mesh");
                const bool mesh_later = std::tie(m.line, m.column) > std::tie(g.line, g.column);
                error_at(mesh_later ? m : g, "a cloth is a grid or a mesh, not both (" +
                                                 std::string(mesh_later ? "grid" : "mesh") +
                                                 " at " + shortWhere(mesh_later ? g : m, m) + ")");
            } else if (!has(c.where, "grid") && !has(c.where, "mesh")) {
                error_at(c.where.loc, "cloth " + quoteString(c.name) +
                                          " needs a shape: grid NX NY [size SX SY] [center X Y Z], "
                                          "or mesh \"file\"");
            } else if (c.shape == ClothShape::Grid) {
                for (const char* kw : {"scale", "translate"})
                    if (has(c.where, kw))
                        error_at(k.at(kw),
                                 std::string("'") + kw +
                                     "' applies to mesh cloths only, this cloth is a grid");
            } else {
                for (const char* kw : {"size", "center"})
                    if (has(c.where, kw))
                        error_at(k.at(kw),
                                 std::string("'") + kw +
                                     "' applies to grid cloths only, this cloth is a mesh");
            }
            break;
        }
        case Block::Fluid: {
            for (const EmitterDesc& e : scene.fluids.back().emitters) {
                const EmitterKind kind = e.settings.kind;
                std::vector<const char*> required;
                if (kind == EmitterKind::Block) required = {"min", "max"};
                if (kind == EmitterKind::Sphere) required = {"center", "radius"};
                if (kind == EmitterKind::Nozzle) required = {"at", "radius", "speed", "to"};
                for (const char* kw : required)
                    if (!has(e.where, kw))
                        error_at(e.where.loc, std::string(fluid::emitterName(kind)) +
                                                  " emitter needs '" + kw + "'");
            }
            break;
        }
        case Block::Obstacle: {
            const ObstacleDesc& o = scene.obstacles.back();
            static const std::vector<std::pair<ObstacleShape, std::vector<const char*>>> shapes = {
                {ObstacleShape::Mesh, {"mesh", "scale", "translate"}},
                {ObstacleShape::Box, {"box", "min", "max", "inside"}},
                {ObstacleShape::Plane, {"plane", "point", "normal"}},
                {ObstacleShape::Sphere, {"sphere", "center", "radius"}},
            };
            // The shape keywords in the order written; the first one decides.
            std::vector<std::pair<SourceLocation, ObstacleShape>> given;
            for (const auto& [shape, kws] : shapes)
                if (has(o.where, kws[0])) given.push_back({o.where.keys.at(kws[0]), shape});
            std::sort(given.begin(), given.end(), [](const auto& a, const auto& b) {
                return std::tie(a.first.line, a.first.column) <
                       std::tie(b.first.line, b.first.column);
            });
            if (given.empty()) {
                error_at(o.where.loc, "obstacle " + quoteString(o.name) +
                                          " needs a shape: mesh \"file\", box min X Y Z max X Y Z, "
                                          "plane point X Y Z normal X Y Z, or sphere center X Y Z "
                                          "radius R");
                break;
            }
            for (std::size_t i = 1; i < given.size(); ++i)
                error_at(given[i].first,
                         std::string("an obstacle has one shape; this one is already a ") +
                             shapeWord(given[0].second) + " (at " +
                             shortWhere(given[0].first, given[i].first) + ")");
            if (given.size() > 1) break;
            for (const auto& [shape, kws] : shapes) {
                if (shape == o.shape) continue;
                for (const char* kw : kws)
                    if (has(o.where, kw) && std::string_view(kw) != shapeWord(shape))
                        error_at(o.where.keys.at(kw),
                                 std::string("'") + kw + "' applies to " + shapeWord(shape) +
                                     " obstacles only, this one is a " + shapeWord(o.shape));
            }
            break;
        }
        default:
            break;
    }
}

std::string SceneParseContext::openBlockDescription() const {
    if (blocks_.empty()) return "the block";
    const OpenBlock& b = blocks_.back();
    static const char* words[] = {"file",   "scene", "cloth",  "fluid",  "obstacle",
                                  "camera", "light", "output", "emitter"};
    std::string s = words[static_cast<int>(b.kind)];
    if (b.kind == Block::Scene || b.kind == Block::Cloth || b.kind == Block::Fluid ||
        b.kind == Block::Obstacle)
        s += " " + quoteString(b.name);
    return s + " opened at " + at(b.at).str();
}

// ---- values ---------------------------------------------------------------------------

int SceneParseContext::toInt(double v, const Span& s) {
    if (!(std::floor(v) == v) || std::fabs(v) > 2147483647.0) {
        syntaxError(s, "expected a whole number, got " + formatReal(v));
        return 0;
    }
    return static_cast<int>(v);
}

void SceneParseContext::unknownKeyword(const std::string& raw, const Span& s) {
    // A short excerpt at most: the word may come from a file that is no scene at all.
    const std::string word = raw.size() > 24 ? raw.substr(0, 24) + "..." : raw;
    static const char* words[] = {"file",   "scene", "cloth",  "fluid",  "obstacle",
                                  "camera", "light", "output", "emitter"};
    const std::string block = words[static_cast<int>(this->block())];
    std::string msg = "unknown keyword '" + word + "' " +
                      (block == "file" ? std::string("at the top level") : "in " + block);
    const std::string_view near = nearestKeyword(block, word);
    if (!near.empty()) {
        msg += ", did you mean '" + std::string(near) + "'?";
    } else if (const KeywordBlock* kb = findKeywordBlock(block)) {
        msg += ", expected one of:";
        for (std::size_t i = 0; i < kb->keywords.size(); ++i)
            msg += (i ? ", " : " ") + std::string(kb->keywords[i]);
    }
    error(s, msg);
}

namespace {
template <class Enum, std::size_t N>
bool pick(const std::string& word, const std::pair<const char*, Enum> (&choices)[N], Enum& out) {
    for (const auto& [name, value] : choices)
        if (word == name) {
            out = value;
            return true;
        }
    return false;
}
template <class Enum, std::size_t N>
std::string choiceList(const std::pair<const char*, Enum> (&choices)[N]) {
    std::string s;
    for (std::size_t i = 0; i < N; ++i) {
        if (i > 0) s += i + 1 == N ? " or " : ", ";
        s += choices[i].first;
    }
    return s;
}
template <class Enum, std::size_t N>
void choose(SceneParseContext& ctx, const char* what, const std::string& word, const Span& s,
            const std::pair<const char*, Enum> (&choices)[N], Enum& out) {
    if (!pick(word, choices, out))
        ctx.error(
            s, std::string("unknown ") + what + " '" + word + "', expected " + choiceList(choices));
}
}  // namespace

void SceneParseContext::setDamping(const std::string& word, const Span& s) {
    using cloth::DampingModel;
    static const std::pair<const char*, DampingModel> c[] = {
        {"none", DampingModel::None},
        {"spring", DampingModel::Spring},
        {"point", DampingModel::Point},
        {"projected", DampingModel::Projected}};
    choose(*this, "damping model", word, s, c, cloth().material.damping_model);
}

void SceneParseContext::setIntegrator(const std::string& word, const Span& s) {
    using cloth::IntegratorKind;
    static const std::pair<const char*, IntegratorKind> c[] = {
        {"forward_euler", IntegratorKind::ForwardEuler},
        {"symplectic_euler", IntegratorKind::SymplecticEuler},
        {"verlet", IntegratorKind::Verlet},
        {"rk4", IntegratorKind::RK4},
        {"backward_euler", IntegratorKind::BackwardEuler},
        {"bdf2", IntegratorKind::BDF2}};
    choose(*this, "integrator", word, s, c, cloth().integrator.kind);
}

void SceneParseContext::setClothSolver(const std::string& word, const Span& s) {
    using cloth::LinearSolverKind;
    static const std::pair<const char*, LinearSolverKind> c[] = {
        {"cg", LinearSolverKind::CG},
        {"cholmod", LinearSolverKind::Cholmod},
        {"multigrid", LinearSolverKind::Multigrid}};
    choose(*this, "linear solver", word, s, c, cloth().integrator.solver);
}

void SceneParseContext::setOnInstability(const std::string& word, const Span& s) {
    using cloth::OnInstability;
    static const std::pair<const char*, OnInstability> c[] = {
        {"stop", OnInstability::Stop},
        {"halve_dt", OnInstability::HalveDt},
        {"implicit", OnInstability::Implicit}};
    choose(*this, "on_instability reaction", word, s, c, cloth().integrator.on_instability);
}

void SceneParseContext::setFilterForm(const std::string& word, const Span& s) {
    using cloth::FilterForm;
    static const std::pair<const char*, FilterForm> c[] = {{"consistent", FilterForm::Consistent},
                                                           {"thesis", FilterForm::Thesis}};
    choose(*this, "velocity filter form", word, s, c, cloth().integrator.filter_form);
}

void SceneParseContext::setFluidSolver(const std::string& word, const Span& s) {
    // The fluid module's list, so the language offers exactly the solvers that exist.
    if (!fluid::solverByName(word, fluid().settings.solver))
        error(s, "unknown fluid solver '" + word + "', expected " + fluid::solverNames());
}

void SceneParseContext::setPinWord(const std::string& word, const Span& s) {
    static const std::pair<const char*, PinMode> c[] = {{"corners", PinMode::Corners},
                                                        {"none", PinMode::None}};
    if (!pick(word, c, cloth().pin_mode))
        error(s, "unknown pin mode '" + word + "', expected corners, none or vertex indices");
    cloth().pins.clear();
}

void SceneParseContext::setVisibility(const std::string& word, const Span& s) {
    static const std::pair<const char*, bool> c[] = {{"on", true}, {"off", false}};
    choose(*this, "visibility setting", word, s, c, output().visibility);
}

void SceneParseContext::setSelfContact(const std::string& word, const Span& s) {
    static const std::pair<const char*, bool> c[] = {{"on", true}, {"off", false}};
    choose(*this, "self_contact setting", word, s, c, cloth().self_contact);
}

void SceneParseContext::setSurfaceField(const std::string& word, const Span& s) {
    static const std::pair<const char*, SurfaceField> c[] = {
        {"zhu_bridson", SurfaceField::ZhuBridson}, {"thesis", SurfaceField::Thesis}};
    choose(*this, "surface field", word, s, c, output().surface_field);
}

void SceneParseContext::setClothColor(const std::string& word, const Span& s) {
    static const std::pair<const char*, ClothColor> c[] = {{"plain", ClothColor::Plain},
                                                           {"velocity", ClothColor::Velocity}};
    choose(*this, "cloth colour", word, s, c, output().cloth_color);
}

void SceneParseContext::setParticleColor(const std::string& word, const Span& s) {
    static const std::pair<const char*, ParticleColor> c[] = {
        {"speed", ParticleColor::Speed},
        {"density", ParticleColor::Density},
        {"pressure", ParticleColor::Pressure}};
    choose(*this, "particle colour", word, s, c, output().particle_color);
}

void SceneParseContext::quoteNameError(const std::string& name, const Span& s) {
    error(s, "object names are strings in quotes: write \"" + name + "\"");
}

void SceneParseContext::missingNameError(const char* block, const Span& brace) {
    syntaxError(brace, std::string(block) + " needs a name in quotes before '{', as in " + block +
                           " \"name\" { ... }");
}

// ---- includes -------------------------------------------------------------------------

void SceneParseContext::pushRootFile(const std::string& canonical_path) {
    file_stack_.push_back(canonical_path);
}

bool SceneParseContext::enterInclude(const std::string& path, const Span& path_at,
                                     std::string& text) {
    if (!options_.allow_includes) {
        error(path_at, "include is not allowed in this text (includes are off)");
        return false;
    }
    if (static_cast<int>(includes_.size()) >= options_.max_include_depth) {
        error(path_at,
              "includes nested more than " + std::to_string(options_.max_include_depth) + " deep");
        return false;
    }
    const fs::path written(path);
    const std::string& current = *loc.begin.file;
    fs::path p = written;
    if (!written.is_absolute() && current != "<string>")
        p = fs::path(current).parent_path() / written;
    p = p.lexically_normal();
    const std::string display = p.string();
    std::error_code ec;
    const auto st = fs::status(p, ec);
    if (path.empty() || !fs::exists(st)) {
        error(path_at, "include file '" + path + "' not found (looked for " + display + ")");
        return false;
    }
    if (!fs::is_regular_file(st)) {
        error(path_at, "include file '" + path + "' is not a regular file");
        return false;
    }
    const auto size = fs::file_size(p, ec);
    if (ec || size > options_.max_file_bytes) {
        error(path_at, "include file '" + path + "' is larger than " +
                           std::to_string(options_.max_file_bytes) + " bytes");
        return false;
    }
    const std::string canonical = fs::weakly_canonical(p, ec).string();
    if (!options_.confine.empty() && !insideFolder(p.string(), options_.confine)) {
        // Refused before a byte is read: the message names the path, nothing of the file.
        error(path_at, "include file '" + path + "' is outside the confinement folder " +
                           options_.confine + " (--confine; resolved to " + canonical +
                           "); copy what it needs into that folder");
        return false;
    }
    if (std::find(file_stack_.begin(), file_stack_.end(), canonical) != file_stack_.end()) {
        std::string chain;
        for (const auto& d : display_stack_) chain += d + " -> ";
        error(path_at, "include cycle: " + chain + display);
        return false;
    }
    std::ifstream in(p, std::ios::binary);
    if (!in) {
        error(path_at, "cannot read include file '" + path + "'");
        return false;
    }
    text.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
    if (!looksLikeSceneText(text)) {
        // A file that is not a scene (`include "/etc/passwd"`) is named, never quoted:
        // its first word is not echoed as an "unknown keyword".
        text.clear();
        error(path_at, "include file '" + path +
                           "' is not a scene file (it does not begin with a keyword of the scene "
                           "language); nothing of it is shown");
        return false;
    }
    includes_.push_back({canonical, loc});
    file_stack_.push_back(canonical);
    display_stack_.push_back(display);
    file_names.push_back(display);
    loc = Span{};
    loc.begin.file = loc.end.file = &file_names.back();
    return true;
}

void SceneParseContext::leaveInclude() {
    if (includes_.empty()) return;
    loc = includes_.back().resume;
    includes_.pop_back();
    file_stack_.pop_back();
    display_stack_.pop_back();
}

}  // namespace tomato::grammar
