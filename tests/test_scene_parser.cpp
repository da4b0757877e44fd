// Scene language parser (grammar/scene.y, scene.l, scene/scene_parser.h): every
// construct, every error class with its exact location and message, includes, several
// errors per file, and the files in scenes/errors/ (each states what it expects).
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

#include "scene/scene_keywords.h"
#include "scene/scene_parser.h"
#include "scene/scene_validation.h"

using namespace tomato;
using ::testing::HasSubstr;
namespace fs = std::filesystem;

namespace {

const std::string kRoot = TOMATO_SOURCE_DIR;
const std::string kData = kRoot + "/tests/data/scenes";

std::vector<Diagnostic> errorsOf(const std::string& text, const std::string& file = "t.tomato",
                                 const SceneParseOptions& options = {}) {
    try {
        parseSceneString(text, file, options);
    } catch (const InputError& e) {
        return e.diagnostics();
    }
    return {};
}

std::string dump(const std::vector<Diagnostic>& ds) {
    std::string s;
    for (const auto& d : ds) s += "  " + d.str() + "\n";
    return s;
}

// Exactly one diagnostic, at line:col, whose message contains `part`.
void expectOne(const std::string& text, int line, int col, const std::string& part,
               const SceneParseOptions& options = {}) {
    const auto ds = errorsOf(text, "t.tomato", options);
    ASSERT_EQ(ds.size(), 1u) << text << "\n" << dump(ds);
    EXPECT_EQ(ds[0].where.line, line) << dump(ds);
    EXPECT_EQ(ds[0].where.column, col) << dump(ds);
    EXPECT_THAT(ds[0].message, HasSubstr(part)) << dump(ds);
}

const char* kMinimal = "scene \"m\" { cloth \"c\" { grid 4 4 } }";

// The reference scenes use statements this build cannot honour yet (png, maps, ...):
// parse them as an editor would, keeping those statements.
SceneParseOptions keepUnavailable() {
    SceneParseOptions o;
    o.accept_unavailable = true;
    return o;
}
const SceneParseOptions kKeepUnavailable = keepUnavailable();

}  // namespace

// ---- constructs ------------------------------------------------------------------------

TEST(SceneParser, EveryConstructOfTheReferenceScene) {
    const SceneDesc s = parseSceneFile(kData + "/everything.tomato", kKeepUnavailable);
    EXPECT_EQ(s.name, "everything");
    EXPECT_EQ(s.source_file, kData + "/everything.tomato");
    EXPECT_DOUBLE_EQ(s.duration, 2.5);
    EXPECT_DOUBLE_EQ(s.fps, 24);
    EXPECT_EQ(s.gravity, Vec3(0, -9.81, 0));
    ASSERT_EQ(s.cloths.size(), 2u);

    const ClothDesc& fin = s.cloths[0];
    EXPECT_EQ(fin.name, "fin");
    EXPECT_EQ(fin.shape, ClothShape::Mesh);
    EXPECT_EQ(fin.mesh, "meshes/quad.obj");
    EXPECT_DOUBLE_EQ(fin.scale, 2);
    EXPECT_EQ(fin.translate, Vec3(0, 1, 0));
    EXPECT_DOUBLE_EQ(fin.material.mass, 0.05);
    EXPECT_DOUBLE_EQ(fin.material.stretch, 5000);
    EXPECT_DOUBLE_EQ(fin.material.shear, 100);
    EXPECT_DOUBLE_EQ(fin.material.bend, 1);
    EXPECT_EQ(fin.material.damping_model, cloth::DampingModel::Spring);
    EXPECT_DOUBLE_EQ(fin.material.damping, 0.1);
    EXPECT_DOUBLE_EQ(fin.material.air_friction, 0.5);
    EXPECT_EQ(fin.material.wind, Vec3(1, 0, -0.5));
    EXPECT_EQ(fin.pin_mode, PinMode::Indices);
    EXPECT_EQ(fin.pins, (std::vector<int>{0, 1}));
    EXPECT_EQ(fin.integrator.kind, cloth::IntegratorKind::BackwardEuler);
    EXPECT_DOUBLE_EQ(fin.integrator.dt, 0.01);
    EXPECT_EQ(fin.integrator.solver, cloth::LinearSolverKind::CG);
    EXPECT_DOUBLE_EQ(fin.integrator.cg_tolerance, 1e-8);
    EXPECT_EQ(fin.integrator.cg_max_iterations, 500);
    EXPECT_EQ(fin.integrator.on_instability, cloth::OnInstability::HalveDt);

    const ClothDesc& sheet = s.cloths[1];
    EXPECT_EQ(sheet.shape, ClothShape::Grid);
    EXPECT_EQ(sheet.grid_nx, 4);
    EXPECT_EQ(sheet.grid_ny, 3);
    EXPECT_DOUBLE_EQ(sheet.size_x, 1);
    EXPECT_DOUBLE_EQ(sheet.size_y, 0.5);
    EXPECT_EQ(sheet.center, Vec3(0, 2, 0));
    EXPECT_EQ(sheet.material.damping_model, cloth::DampingModel::None);
    EXPECT_DOUBLE_EQ(sheet.material.damping, 0.05);  // the default value is kept
    EXPECT_EQ(sheet.pins, (std::vector<int>{0, 11}));
    EXPECT_EQ(sheet.integrator.kind, cloth::IntegratorKind::BDF2);
    EXPECT_EQ(sheet.integrator.solver, cloth::LinearSolverKind::Cholmod);
    EXPECT_EQ(sheet.integrator.on_instability, cloth::OnInstability::Implicit);

    ASSERT_EQ(s.fluids.size(), 1u);
    const FluidDesc& jet = s.fluids[0];
    EXPECT_EQ(jet.name, "jet");
    EXPECT_EQ(jet.settings.name, "jet");  // kept in step with the fluid's name
    const fluid::FluidSettings& js = jet.settings;
    EXPECT_EQ(js.solver, fluid::SolverKind::SPH);
    EXPECT_DOUBLE_EQ(js.rest_density, 998.2);
    EXPECT_DOUBLE_EQ(js.stiffness, 7);
    EXPECT_DOUBLE_EQ(js.near_stiffness, 12);
    EXPECT_DOUBLE_EQ(js.viscosity, 1e-3);
    EXPECT_DOUBLE_EQ(js.surface_tension, 0.07);
    EXPECT_DOUBLE_EQ(js.radius, 0.03);
    EXPECT_DOUBLE_EQ(js.cfl, 0.4);
    EXPECT_DOUBLE_EQ(js.min_dt, 1e-7);
    EXPECT_DOUBLE_EQ(js.xsph, 0.1);
    EXPECT_DOUBLE_EQ(js.wall_friction, 5);
    EXPECT_DOUBLE_EQ(js.density_tolerance, 1e-4);
    EXPECT_DOUBLE_EQ(js.divergence_tolerance, 2e-3);
    EXPECT_DOUBLE_EQ(js.max_density_tolerance, 0.01);
    EXPECT_EQ(js.max_iterations, 50);
    EXPECT_EQ(js.reorder_interval, 0);
    ASSERT_EQ(jet.emitters.size(), 2u);
    const fluid::EmitterSettings& nozzle = jet.emitters[0].settings;
    EXPECT_EQ(nozzle.kind, EmitterKind::Nozzle);
    EXPECT_EQ(nozzle.center, Vec3(0, 1.8, 0));
    EXPECT_EQ(nozzle.direction, Vec3(0, -1, 0));
    EXPECT_DOUBLE_EQ(nozzle.radius, 0.02);
    EXPECT_DOUBLE_EQ(nozzle.speed, 1.5);
    EXPECT_DOUBLE_EQ(nozzle.from, 0.5);
    EXPECT_DOUBLE_EQ(nozzle.to, 2.5);
    EXPECT_DOUBLE_EQ(nozzle.spacing, 0.005);
    const fluid::EmitterSettings& sphere = jet.emitters[1].settings;
    EXPECT_EQ(sphere.kind, EmitterKind::Sphere);
    EXPECT_EQ(sphere.center, Vec3(0.5, 1, 0));
    EXPECT_DOUBLE_EQ(sphere.radius, 0.1);
    EXPECT_EQ(sphere.velocity, Vec3(0, -1, 0));

    ASSERT_EQ(s.obstacles.size(), 3u);
    const ObstacleDesc& tank = s.obstacles[0];  // from parts/tank.tomato
    EXPECT_EQ(tank.name, "tank");
    EXPECT_EQ(tank.shape, ObstacleShape::Box);
    EXPECT_EQ(tank.min, Vec3(-1, 0, -0.5));
    EXPECT_EQ(tank.max, Vec3(1, 1, 0.5));
    EXPECT_TRUE(tank.inside);
    EXPECT_DOUBLE_EQ(tank.static_friction, 0.2);
    EXPECT_DOUBLE_EQ(tank.dynamic_friction, 0.1);
    EXPECT_THAT(tank.where.loc.file, HasSubstr("parts/tank.tomato"));
    EXPECT_EQ(tank.where.loc.line, 2);
    EXPECT_EQ(tank.where.loc.column, 10);
    const ObstacleDesc& ball = s.obstacles[1];
    EXPECT_EQ(ball.shape, ObstacleShape::Sphere);
    EXPECT_EQ(ball.center, Vec3(0, 0.5, 0));
    EXPECT_DOUBLE_EQ(ball.radius, 0.2);
    EXPECT_DOUBLE_EQ(ball.static_friction, 0.4);  // one value: static = dynamic
    EXPECT_DOUBLE_EQ(ball.dynamic_friction, 0.4);
    EXPECT_EQ(s.obstacles[2].shape, ObstacleShape::Mesh);
    EXPECT_EQ(s.obstacles[2].maps.file, "maps/friction.png");
    EXPECT_DOUBLE_EQ(s.obstacles[2].maps.height, 0.01);
    EXPECT_TRUE(ball.maps.empty());

    ASSERT_TRUE(s.camera.has_value());
    EXPECT_EQ(s.camera->eye, Vec3(1, 2, 3));
    EXPECT_EQ(s.camera->target, Vec3(0, 0.5, 0));
    EXPECT_EQ(s.camera->up, Vec3(0, 1, 0));
    EXPECT_DOUBLE_EQ(s.camera->fov, 60);
    ASSERT_EQ(s.lights.size(), 2u);
    EXPECT_EQ(s.lights[0].color, Vec3(1, 0.9, 0.8));
    EXPECT_DOUBLE_EQ(s.lights[1].intensity, 0.5);
    EXPECT_EQ(s.lights[1].color, Vec3(1, 1, 1));

    // An output block lists what is on: here only png.
    EXPECT_FALSE(s.output.obj);
    EXPECT_FALSE(s.output.ply);
    EXPECT_TRUE(s.output.png);
    EXPECT_EQ(s.output.png_width, 320);
    EXPECT_EQ(s.output.png_height, 240);
    EXPECT_FALSE(s.output.rib);
    EXPECT_FALSE(s.output.surface);
    EXPECT_FALSE(s.output.visibility);
    EXPECT_DOUBLE_EQ(s.output.surface_resolution, 0.01);
}

TEST(SceneParser, TheDesignSketchParses) {
    const SceneDesc s = parseSceneFile(kData + "/handkerchief.tomato", kKeepUnavailable);
    EXPECT_EQ(s.cloths.at(0).pin_mode, PinMode::Corners);
    EXPECT_DOUBLE_EQ(s.cloths.at(0).integrator.filter, 1.0);
    EXPECT_EQ(s.fluids.at(0).emitters.at(0).settings.kind, EmitterKind::Block);
    EXPECT_EQ(s.fluids.at(0).emitters.at(0).settings.min, Vec3(-0.1, 1.2, -0.1));
    EXPECT_EQ(s.obstacles.at(1).normal, Vec3(0, 1, 0));
    EXPECT_TRUE(s.output.obj && s.output.ply && s.output.png && s.output.rib && s.output.surface);
    EXPECT_TRUE(s.output.visibility);
}

TEST(SceneParser, DefaultsWhenAKeywordIsLeftOut) {
    const SceneDesc s = parseSceneString(kMinimal);
    const SceneDesc d;
    EXPECT_EQ(s.duration, d.duration);
    EXPECT_EQ(s.fps, d.fps);
    EXPECT_EQ(s.gravity, d.gravity);
    EXPECT_FALSE(s.camera.has_value());
    EXPECT_TRUE(s.lights.empty());
    // No output block: obj on, everything else off.
    EXPECT_TRUE(s.output.obj);
    EXPECT_FALSE(s.output.ply || s.output.png || s.output.rib || s.output.surface);
    const ClothDesc c;
    EXPECT_EQ(s.cloths[0].material, c.material);
    EXPECT_EQ(s.cloths[0].integrator, c.integrator);
    EXPECT_EQ(s.source_file, "");
    // A fluid left without settings gets fluid::FluidSettings' defaults, the one set
    // the language and the fluid module share.
    const SceneDesc f =
        parseSceneString("scene \"m\" { fluid \"w\" { block min 0 0 0 max 0.1 0.1 0.1 } }");
    fluid::FluidSettings fd;
    fd.name = "w";
    EXPECT_EQ(f.fluids[0].settings, fd);
    EXPECT_EQ(f.fluids[0].emitters[0].settings.spacing, fluid::EmitterSettings{}.spacing);
    // The values the scene language has always documented.
    EXPECT_EQ(fd.solver, fluid::SolverKind::SPH);
    EXPECT_EQ(fd.stiffness, 20);
    EXPECT_EQ(fd.radius, 0.04);
    EXPECT_EQ(fd.viscosity, 0.05);
    EXPECT_EQ(fd.dt, 0.0005);
    // An empty output block turns everything off.
    const SceneDesc off = parseSceneString("scene \"m\" { output { } }");
    EXPECT_FALSE(off.output.obj || off.output.ply || off.output.png);
}

TEST(SceneParser, ProvenanceRecordsEveryKeyword) {
    const SceneDesc s = parseSceneString(
        "scene \"p\" {\n  cloth \"c\" {\n    grid 4 4\n    mass 0.5   integrator rk4 dt 0.001\n  "
        "}\n}\n",
        "p.tomato");
    const Provenance& w = s.cloths[0].where;
    EXPECT_EQ(w.loc.str(), "p.tomato:2:9");
    EXPECT_EQ(w.at("grid").str(), "p.tomato:3:5");
    EXPECT_EQ(w.at("mass").str(), "p.tomato:4:5");
    EXPECT_EQ(w.at("integrator").str(), "p.tomato:4:16");
    EXPECT_EQ(w.at("dt").str(), "p.tomato:4:31");
    EXPECT_EQ(w.at("bend").str(), "p.tomato:2:9");  // absent: the object
    EXPECT_EQ(s.where.loc.str(), "p.tomato:1:7");
}

TEST(SceneParser, LexicalRules) {
    const SceneDesc s = parseSceneString(
        "# a comment\n"
        "scene \"q\\\"uo\\\\te\\n\\t\\r\" {   # after code\n"
        "  duration 1e1 fps +24 gravity .5 -5. -1.5E-3\n"
        "\tcloth \"c\" { grid 4 4 mass 2e-1 stretch 1E+3 }\n"
        "}",
        "l.tomato");
    EXPECT_EQ(s.name, "q\"uo\\te\n\t\r");
    EXPECT_DOUBLE_EQ(s.duration, 10);
    EXPECT_DOUBLE_EQ(s.fps, 24);
    EXPECT_EQ(s.gravity, Vec3(0.5, -5, -1.5e-3));
    EXPECT_DOUBLE_EQ(s.cloths[0].material.mass, 0.2);
    EXPECT_DOUBLE_EQ(s.cloths[0].material.stretch, 1000);
    // A tab counts as one column.
    EXPECT_EQ(s.cloths[0].where.loc.column, 8);
    // Keywords are words: a longer word is a name.
    expectOne("scene \"m\" { cloth \"c\" { grid 4 4 masses 1 } }", 1, 34,
              "unknown keyword 'masses' in cloth");
    // Subnormal numbers are fine, overflow is not.
    EXPECT_EQ(parseSceneString("scene \"m\" { gravity 5e-324 0 0 }").gravity.x(), 5e-324);
}

TEST(SceneParser, FluidRadiusAfterASphereEmitterBelongsToTheEmitter) {
    // Documented: emitter options are read greedily.
    const SceneDesc s = parseSceneString(
        "scene \"f\" { fluid \"w\" { radius 0.05 sphere center 0 0 0 radius 0.2 } }");
    EXPECT_DOUBLE_EQ(s.fluids[0].settings.radius, 0.05);
    EXPECT_DOUBLE_EQ(s.fluids[0].emitters[0].settings.radius, 0.2);
    // After a block emitter (which takes no radius) it is the fluid's again.
    const SceneDesc b = parseSceneString(
        "scene \"f\" { fluid \"w\" { block min 0 0 0 max 1 1 1 spacing 0.1 radius 0.3 } }");
    EXPECT_DOUBLE_EQ(b.fluids[0].settings.radius, 0.3);
    expectOne("scene \"f\" { fluid \"w\" { sphere center 0 0 0 radius 0.2 radius 0.04 } }", 1, 56,
              "'radius' given twice in this block (first at 1:45)");
}

TEST(SceneParser, IncludesSpliceTextInPlace) {
    const fs::path dir = fs::temp_directory_path() / "tomato_grammar_includes";
    fs::create_directories(dir / "sub");
    std::ofstream(dir / "main.tomato") << "include \"sub/head.tomato\"\n"
                                          "  cloth \"a\" { grid 4 4 }\n"
                                          "  include \"sub/more.tomato\"\n"
                                          "}\n";
    std::ofstream(dir / "sub" / "head.tomato") << "scene \"inc\" {\n";
    // Relative to the including file: sub/more.tomato includes sub/deep.tomato.
    std::ofstream(dir / "sub" / "more.tomato") << "include \"deep.tomato\"\n";
    std::ofstream(dir / "sub" / "deep.tomato") << "cloth \"b\" { grid 2 2 mass -1 }\n";
    try {
        parseSceneFile((dir / "main.tomato").string());
        FAIL() << "expected an error";
    } catch (const InputError& e) {
        ASSERT_EQ(e.diagnostics().size(), 1u) << e.what();
        const auto& d = e.diagnostics()[0];
        EXPECT_EQ(d.where.file, (dir / "sub" / "deep.tomato").string());
        EXPECT_EQ(d.where.line, 1);
        EXPECT_EQ(d.where.column, 22);
        EXPECT_EQ(d.message, "mass must be > 0, got -1");
    }
    std::ofstream(dir / "sub" / "deep.tomato") << "cloth \"b\" { grid 2 2 }\n";
    const SceneDesc s = parseSceneFile((dir / "main.tomato").string());
    ASSERT_EQ(s.cloths.size(), 2u);
    EXPECT_EQ(s.cloths[1].name, "b");
    EXPECT_EQ(s.cloths[0].where.loc.line, 2);  // back in main.tomato after head.tomato
    EXPECT_EQ(s.cloths[0].where.loc.file, (dir / "main.tomato").string());
    fs::remove_all(dir);
}

TEST(SceneParser, IncludesCanBeTurnedOff) {
    SceneParseOptions o;
    o.allow_includes = false;
    try {
        parseSceneString("include \"/etc/passwd\"\nscene \"x\" { }", "<string>", o);
        FAIL();
    } catch (const InputError& e) {
        ASSERT_GE(e.diagnostics().size(), 1u);
        EXPECT_THAT(e.diagnostics()[0].message, HasSubstr("include is not allowed"));
        EXPECT_EQ(e.diagnostics()[0].where.str(), "<string>:1:1");
    }
}

TEST(SceneParser, IncludeDepthIsLimited) {
    const fs::path dir = fs::temp_directory_path() / "tomato_grammar_depth";
    fs::create_directories(dir);
    for (int i = 0; i < 20; ++i) {
        // Appended piecewise: GCC 12 warns falsely (-Wrestrict) on "f" + std::to_string(i).
        std::string name = "f";
        name += std::to_string(i);
        name += ".tomato";
        std::ofstream(dir / name) << "include \"f" << i + 1 << ".tomato\"\n";
    }
    std::ofstream(dir / "f20.tomato") << "scene \"deep\" { }\n";
    const auto ds = [&] {
        try {
            parseSceneFile((dir / "f0.tomato").string());
        } catch (const InputError& e) {
            return e.diagnostics();
        }
        return std::vector<Diagnostic>{};
    }();
    ASSERT_FALSE(ds.empty());
    EXPECT_THAT(ds[0].message, HasSubstr("includes nested more than 16 deep"));
    EXPECT_THAT(ds[0].where.file, HasSubstr("f16.tomato"));
    fs::remove_all(dir);
}

// ---- errors ----------------------------------------------------------------------------

TEST(SceneParserErrors, EveryFileInScenesErrorsGivesItsExpectedDiagnostic) {
    int files = 0;
    for (const auto& entry : fs::directory_iterator(kRoot + "/scenes/errors")) {
        if (entry.path().extension() != ".tomato") continue;
        std::ifstream in(entry.path());
        std::string first;
        std::getline(in, first);
        std::smatch m;
        ASSERT_TRUE(std::regex_match(
            first, m, std::regex(R"(# expect: (?:(\S+\.tomato):)?(\d+):(\d+): (.*))")))
            << entry.path() << " has no '# expect: line:col: message' first line";
        ++files;
        const std::string path = entry.path().string();
        // The error may lie in a file it includes (named relative to it).
        const std::string where =
            m[1].matched ? (entry.path().parent_path() / m[1].str()).string() : path;
        try {
            parseSceneFile(path);
            ADD_FAILURE() << path << " parsed without error";
        } catch (const InputError& e) {
            const auto& ds = e.diagnostics();
            ASSERT_FALSE(ds.empty()) << path;
            SCOPED_TRACE(path + "\n" + dump(ds));
            EXPECT_EQ(ds[0].where.file, where);
            EXPECT_EQ(ds[0].where.line, std::stoi(m[2]));
            EXPECT_EQ(ds[0].where.column, std::stoi(m[3]));
            EXPECT_THAT(ds[0].message, HasSubstr(m[4].str()));
            EXPECT_EQ(
                ds[0].str().rfind(where + ":" + m[2].str() + ":" + m[3].str() + ": error: ", 0),
                0u);
        }
    }
    EXPECT_GE(files, 25);
}

TEST(SceneParserErrors, SeveralErrorsInOneFile) {
    const auto ds = errorsOf(
        "scene \"many\" {\n"
        "  fps 0\n"
        "  cloth \"c\" { grid 4 4 mass -1 colour 1 0 0 integrator leapfrog }\n"
        "  cloth \"c\" { grid 4 4 pin 99 }\n"
        "  camera { fov 180 }\n"
        "}\n");
    ASSERT_EQ(ds.size(), 7u) << dump(ds);
    EXPECT_EQ(ds[0].where.str(), "t.tomato:3:32");
    EXPECT_THAT(ds[0].message, HasSubstr("unknown keyword 'colour' in cloth"));
    EXPECT_EQ(ds[1].where.str(), "t.tomato:3:56");
    EXPECT_THAT(ds[1].message, HasSubstr("unknown integrator 'leapfrog'"));
    // Then validation, in scene order.
    EXPECT_EQ(ds[2].str(), "t.tomato:2:3: error: fps must be > 0, got 0");
    EXPECT_EQ(ds[3].str(), "t.tomato:3:24: error: mass must be > 0, got -1");
    EXPECT_EQ(ds[4].where.str(), "t.tomato:4:9");
    EXPECT_THAT(ds[4].message,
                HasSubstr("duplicate object name \"c\" (first used by cloth at t.tomato:3:9)"));
    EXPECT_EQ(ds[5].where.str(), "t.tomato:4:24");
    EXPECT_THAT(ds[5].message, HasSubstr("pin index 99 out of range"));
    EXPECT_EQ(ds[6].str(), "t.tomato:5:12: error: fov must be in (0, 180) degrees, got 180");
}

TEST(SceneParserErrors, SyntaxErrorsRecoverAtTheNextKeyword) {
    const auto ds = errorsOf(
        "scene \"s\" {\n"
        "  cloth \"a\" { grid 4 } \n"         // missing the second number
        "  cloth \"b\" { grid 4 4 mass } \n"  // missing the mass
        "  camera { eye 1 2 }\n"
        "}\n");
    ASSERT_EQ(ds.size(), 3u) << dump(ds);
    EXPECT_EQ(ds[0].str(), "t.tomato:2:22: error: unexpected '}', expected a number");
    EXPECT_EQ(ds[1].str(), "t.tomato:3:29: error: unexpected '}', expected a number");
    EXPECT_EQ(ds[2].str(), "t.tomato:4:20: error: unexpected '}', expected a number");
}

TEST(SceneParserErrors, MessagesForEachClass) {
    expectOne("scene \"x\" { cloth \"c\" { grid 4 4 damping sticky 1 } }", 1, 42,
              "unknown damping model 'sticky', expected none, spring, point or projected");
    expectOne("scene \"x\" { cloth \"c\" { grid 4 4 solver lu } }", 1, 41,
              "unknown linear solver 'lu', expected cg, cholmod or multigrid");
    expectOne("scene \"x\" { cloth \"c\" { grid 4 4 on_instability panic } }", 1, 49,
              "unknown on_instability reaction 'panic', expected stop, halve_dt or implicit");
    expectOne("scene \"x\" { fluid \"w\" { solver flip sphere center 0 0 0 radius 1 } }", 1, 32,
              "unknown fluid solver 'flip', expected sph, clavet or dfsph");
    expectOne("scene \"x\" { cloth \"c\" { grid 4 4 pin some } }", 1, 38,
              "unknown pin mode 'some', expected corners, none or vertex indices");
    expectOne("scene \"x\" { output { visibility maybe } }", 1, 33,
              "unknown visibility setting 'maybe', expected on or off", kKeepUnavailable);
    expectOne("scene \"x\" { cloth \"c\" { grid 4 4 mesh \"meshes/quad.obj\" } }", 1, 34,
              "a cloth is a grid or a mesh, not both (grid at 1:25)");
    expectOne("scene \"x\" { cloth \"c\" { grid 4 4 scale 2 } }", 1, 34,
              "'scale' applies to mesh cloths only, this cloth is a grid");
    expectOne("scene \"x\" { obstacle \"o\" { } }", 1, 22, "obstacle \"o\" needs a shape");
    expectOne("scene \"x\" { fluid \"w\" { block min 0 0 0 } }", 1, 25,
              "block emitter needs 'max'");
    expectOne("scene \"x\" { fluid \"w\" { block min 1 0 0 max 0 1 1 } }", 1, 41,
              "block min must be < max on every axis, got min 1 0 0 max 0 1 1");
    expectOne("scene \"x\" { obstacle \"o\" { box min 0 0 0 max 1 0 1 } }", 1, 42,
              "box min must be < max on every axis");
    expectOne("scene \"x\" { obstacle \"o\" { sphere center 0 0 0 } }", 1, 22,
              "radius must be > 0, got 0");
    expectOne("scene \"x\" { cloth \"c\" { grid 4 4 integrator rk4 dt -0.1 } }", 1, 49,
              "dt must be > 0, got -0.1");
    expectOne("scene \"x\" { cloth \"c\" { grid 4 4 solver cg tol 0 } }", 1, 44,
              "tol must be > 0, got 0");
    expectOne("scene \"x\" { cloth \"c\" { grid 4 4 filter -1 } }", 1, 34,
              "filter must be >= 0, got -1");
    expectOne("scene \"x\" { cloth \"c\" { grid 4 4 damping point -2 } }", 1, 34,
              "damping must be >= 0, got -2");
    expectOne("scene \"x\" { cloth \"c\" { grid 4 4 pin 3 3 } }", 1, 34,
              "pin index 3 listed twice");
    expectOne("scene \"x\" { cloth \"c\" { grid 4 4 pin -1 } }", 1, 34,
              "pin index must be >= 0, got -1");
    expectOne("scene \"x\" { cloth \"c\" { mesh \"" + kData + "/meshes/quad.obj\" pin corners } }",
              1, 48 + static_cast<int>(kData.size()) + 1, "pin corners needs a grid cloth");
    expectOne("scene \"x\" { cloth \"c\" { grid 4 4 size 0 1 } }", 1, 34,
              "size x must be > 0, got 0");
    expectOne("scene \"x\" { duration 0 }", 1, 13, "duration must be > 0, got 0");
    expectOne("scene \"x\" { output { surface resolution -0.1 } }", 1, 30,
              "resolution must be > 0, got -0.1", kKeepUnavailable);
    expectOne("scene \"x\" { light { intensity -1 } }", 1, 21, "intensity must be >= 0, got -1");
    expectOne("scene \"x\" { camera { eye 0 1 0 target 0 1 0 } }", 1, 32,
              "camera target must differ from eye");
    expectOne("scene \"x\" { camera { eye 0 0 1 target 0 0 0 up 0 0 2 } }", 1, 45,
              "camera up must not be parallel to the view direction");
    expectOne("scene \"x\" { fluid \"w\" { sphere center 0 0 0 radius 1 xsph 2 } }", 1, 54,
              "xsph must be in [0, 1], got 2");
    expectOne("scene \"x\" { fluid \"w\" { sphere center 0 0 0 radius 1 spacing 0 } }", 1, 54,
              "spacing must be > 0, got 0");
    expectOne(
        "scene \"x\" { fluid \"w\" { nozzle at 0 0 0 direction 0 0 0 radius 1 speed 1 to 1 } }", 1,
        41, "direction must be a non-zero vector");
    {
        const std::string mapped = "scene \"x\" { obstacle \"o\" { mesh \"" + kData +
                                   "/meshes/quad.obj\" maps \"nothere.png\" } }";
        expectOne(mapped, 1, int(mapped.find(" maps \"") + 2), "map file 'nothere.png' not found");
    }
    expectOne("scene \"x\" { obstacle \"o\" { plane friction -0.1 0.1 } }", 1, 34,
              "static friction must be >= 0", kKeepUnavailable);
    expectOne("scene \"\" { }", 1, 7, "scene name must not be empty");
    expectOne("scene \"x\" { cloth \"\" { grid 4 4 } }", 1, 19, "cloth name must not be empty");
    expectOne("scene \"x\" { cloth \"a/b\" { grid 4 4 } }", 1, 19, "must not contain '/'");
    expectOne("scene \"x\" { }\nscene \"y\" { }", 2, 7,
              "only one scene per file (the first is at 1:7)");
    expectOne("scene \"x\" { output { obj } output { ply } }", 1, 28,
              "only one output block per scene");
    expectOne("scen \"x\" { }", 1, 1,
              "unknown keyword 'scen' at the top level, did you mean 'scene'?");
    expectOne("scene \"x\" { cloth { grid 4 4 } }", 1, 19,
              "cloth needs a name in quotes before '{'");
    expectOne("scene \"x\" { cloth \"c\" { grid 4 4 xyzzy 1 2 { nested { 3 } } } }", 1, 34,
              "unknown keyword 'xyzzy' in cloth, expected one of: grid, size, center");
    expectOne("scene \"x\" { } }", 1, 15, "unexpected '}', expected end of file or 'scene'");
    expectOne("scene \"x\" { cloth \"c\" { grid 4 4 integrator } }", 1, 45,
              "unexpected '}', expected a name");
    expectOne("scene \"x\" { cloth \"c\" { grid 4 4 mass 0x10 } }", 1, 39, "bad number '0x10'");
    expectOne("scene \"x\" { cloth \"c\" { grid 4 4 mass 1e } }", 1, 39, "bad number '1e'");
    expectOne("scene \"x\" { cloth \"c\" { grid 4 4 max_iter 1e10 } }", 1, 43,
              "expected a whole number, got 1e+10");
    expectOne(std::string("scene \"x\" { \x01 }"), 1, 13, "unexpected character byte 0x01");
    expectOne("scene \"x\" {", 1, 12,
              "unexpected end of file, expected a scene keyword or '}' to close scene \"x\" opened "
              "at t.tomato:1:7");
}

TEST(SceneParserErrors, SyntaxErrorsSkipValidation) {
    // mass -1 would be a validation error; with a syntax error in the file only the
    // syntax error is reported (the desc is partial).
    const auto ds = errorsOf("scene \"x\" { cloth \"c\" { grid 4 4 mass -1 } duration }");
    ASSERT_EQ(ds.size(), 1u) << dump(ds);
    EXPECT_THAT(ds[0].message, HasSubstr("unexpected '}', expected a number"));
}

TEST(SceneParserErrors, TooManyErrorsStop) {
    std::string text = "scene \"x\" {\n";
    for (int i = 0; i < 200; ++i) text += "  bogus" + std::to_string(i) + "\n";
    text += "}\n";
    const auto ds = errorsOf(text);
    ASSERT_EQ(ds.size(), 51u);
    EXPECT_EQ(ds.back().message, "too many errors, stopping here");
}

TEST(SceneParserErrors, FilesThatCannotBeRead) {
    try {
        parseSceneFile("/nonexistent/scene.tomato");
        FAIL();
    } catch (const InputError& e) {
        EXPECT_EQ(e.diagnostics().at(0).str(),
                  "/nonexistent/scene.tomato: error: cannot open scene file: no such file; check "
                  "the path "
                  "(scenes/ holds the samples)");
    }
    EXPECT_THROW(parseSceneFile(kRoot + "/scenes"), InputError);
}

// ---- validation on hand-built descs ----------------------------------------------------

TEST(SceneValidation, WorksWithoutProvenance) {
    SceneDesc s;
    s.name = "built";
    ClothDesc c;
    c.name = "x";
    c.grid_nx = 1;
    s.cloths.push_back(c);
    ObstacleDesc o;
    o.name = "x";
    o.normal = Vec3::Zero();
    s.obstacles.push_back(o);
    const auto ds = validateScene(s);
    ASSERT_EQ(ds.size(), 3u) << dump(ds);
    EXPECT_EQ(ds[0].message, "grid must be at least 2 x 2 vertices, got 1 x 32");
    EXPECT_EQ(ds[1].message, "duplicate object name \"x\" (first used by cloth)");
    EXPECT_EQ(ds[2].message, "normal must be a non-zero vector, got 0 0 0");
    EXPECT_EQ(ds[0].str(), "error: grid must be at least 2 x 2 vertices, got 1 x 32");
    SceneDesc ok;
    ok.name = "fine";
    EXPECT_TRUE(validateScene(ok).empty());
}

// ---- docs ------------------------------------------------------------------------------

TEST(SceneLanguageDocs, EveryKeywordIsDocumented) {
    std::ifstream in(kRoot + "/docs/scene-language.md");
    ASSERT_TRUE(in) << "docs/scene-language.md is missing";
    std::stringstream ss;
    ss << in.rdbuf();
    const std::string doc = ss.str();
    for (const auto& block : sceneKeywordBlocks())
        for (auto kw : block.keywords) {
            std::string quoted =
                "`";  // appended, not "`" + ...: a GCC 12 -Wrestrict false positive
            quoted += kw;
            EXPECT_NE(doc.find(quoted), std::string::npos)
                << "keyword '" << kw << "' of " << block.block << " is not in the reference";
        }
}

TEST(SceneKeywords, NearestKeyword) {
    EXPECT_EQ(nearestKeyword("cloth", "masss"), "mass");
    EXPECT_EQ(nearestKeyword("cloth", "integrater"), "integrator");
    EXPECT_EQ(nearestKeyword("cloth", "zzzzzzzz"), "");
    EXPECT_EQ(nearestKeyword("nothing", "mass"), "");
}
