// Scene validation (scene/scene_validation.h) of fluids and of statements this build
// cannot honour: the fluid module's own checks (fluid::validateFluid) put at the
// keyword that set the value, the solvers the language offers, obstacle maps and height
// maps rejected at their keyword, and the surface output and friction accepted.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "fluid/fluid.h"
#include "scene/scene_parser.h"
#include "scene/scene_validation.h"
#include "scene/scene_writer.h"

using namespace tomato;
using ::testing::HasSubstr;

namespace {

const std::string kRoot = TOMATO_SOURCE_DIR;
const std::string kMap = kRoot + "/tests/data/scenes/maps/friction.png";

std::vector<Diagnostic> errorsOf(const std::string& text, bool keep_unavailable = false) {
    SceneParseOptions o;
    o.accept_unavailable = keep_unavailable;
    try {
        parseSceneString(text, "v.tomato", o);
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

// A fluid with one block emitter (spacing 0.01) and `settings` before it.
std::string fluidWith(const std::string& settings) {
    return "scene \"f\" {\n  fluid \"w\" { " + settings + " block min 0 0 0 max 0.1 0.1 0.1 }\n}\n";
}

}  // namespace

// ---- fluid settings --------------------------------------------------------------------

TEST(SceneValidationFluid, IisphIsNoSolverOfTheLanguage) {
    const auto ds = errorsOf(fluidWith("solver iisph"));
    ASSERT_EQ(ds.size(), 1u) << dump(ds);
    EXPECT_EQ(ds[0].str(),
              "v.tomato:2:22: error: unknown fluid solver 'iisph', expected sph, clavet or dfsph");
    // The solvers it lists are the ones that parse.
    for (const char* name : {"sph", "clavet", "dfsph"}) {
        const SceneDesc s = parseSceneString(fluidWith(std::string("solver ") + name));
        EXPECT_STREQ(fluid::solverName(s.fluids[0].settings.solver), name);
    }
}

TEST(SceneValidationFluid, EverySettingOutOfRangeIsReportedAtItsKeyword) {
    struct Case {
        std::string statement, message;
    };
    const std::vector<Case> cases = {
        {"rest_density 0", "rest_density must be > 0, got 0"},
        {"stiffness 0", "stiffness must be > 0, got 0"},
        {"near_stiffness -1", "near_stiffness must be >= 0, got -1"},
        {"viscosity -0.5", "viscosity must be >= 0, got -0.5"},
        {"surface_tension -1", "surface_tension must be >= 0, got -1"},
        {"dt 0", "dt must be > 0, got 0"},
        {"cfl 1.5", "cfl must be in [0, 1], got 1.5"},
        {"min_dt 0", "min_dt must be > 0, got 0"},
        {"xsph -0.1", "xsph must be in [0, 1], got -0.1"},
        {"wall_friction -2", "wall_friction must be >= 0, got -2"},
        {"density_tolerance 0", "density_tolerance must be > 0, got 0"},
        {"divergence_tolerance -1e-3", "divergence_tolerance must be > 0, got -0.001"},
        {"max_density_tolerance -0.1", "max_density_tolerance must be >= 0, got -0.1"},
        {"max_iterations 0", "max_iterations must be >= 1, got 0"},
        {"reorder_interval -1", "reorder_interval must be >= 0 (0 = never), got -1"},
        {"radius 0.1", "radius 0.1 m should be 1.5 to 6 times the particle spacing 0.01 m"},
    };
    for (const Case& c : cases) {
        SCOPED_TRACE(c.statement);
        // Written after a first statement, so the location is the keyword's, not the fluid's.
        const auto ds = errorsOf(fluidWith("solver sph " + c.statement));
        ASSERT_EQ(ds.size(), 1u) << dump(ds);
        const Diagnostic& d = ds[0];
        EXPECT_EQ(d.where.str(), "v.tomato:2:26") << dump(ds);
        EXPECT_THAT(d.message, HasSubstr(c.message)) << dump(ds);
    }
}

TEST(SceneValidationFluid, SurfaceTensionWithoutAnSphSolverIsAnError) {
    for (const char* solver : {"clavet", "dfsph"}) {
        SCOPED_TRACE(solver);
        const auto ds =
            errorsOf(fluidWith(std::string("solver ") + solver + " surface_tension 0.07"));
        ASSERT_EQ(ds.size(), 1u) << dump(ds);
        EXPECT_THAT(ds[0].str(),
                    HasSubstr("surface_tension applies to the sph solver only, this fluid uses " +
                              std::string(solver)));
        // 0 is no surface tension: nothing is dropped.
        EXPECT_TRUE(
            errorsOf(fluidWith(std::string("solver ") + solver + " surface_tension 0")).empty());
    }
    EXPECT_TRUE(errorsOf(fluidWith("solver sph surface_tension 0.07")).empty());
}

TEST(SceneValidationFluid, MinDtAboveDtWithCflSteppingIsAnError) {
    const auto ds = errorsOf(fluidWith("cfl 0.4 dt 0.001 min_dt 0.01"));
    ASSERT_EQ(ds.size(), 1u) << dump(ds);
    EXPECT_EQ(ds[0].str(),
              "v.tomato:2:32: error: min_dt must be <= dt with cfl stepping, got min_dt 0.01 and "
              "dt 0.001");
    EXPECT_TRUE(errorsOf(fluidWith("dt 0.001 min_dt 0.01")).empty());  // fixed steps: min_dt unused
}

TEST(SceneValidationFluid, EmittersWithDifferentSpacingsPointAtTheSecond) {
    const auto ds = errorsOf(
        "scene \"f\" {\n  fluid \"w\" {\n    block min 0 0 0 max 0.1 0.1 0.1 spacing 0.01\n"
        "    block min 0.2 0 0 max 0.3 0.1 0.1 spacing 0.02\n  }\n}\n");
    ASSERT_EQ(ds.size(), 1u) << dump(ds);
    EXPECT_EQ(ds[0].str(),
              "v.tomato:4:39: error: all emitters must use the same spacing (got 0.01 and 0.02)");
}

TEST(SceneValidationFluid, TheFluidConstructorMakesTheSameChecks) {
    fluid::FluidSettings s;
    s.name = "w";
    s.max_iterations = 0;
    s.wall_friction = -1;
    fluid::EmitterSettings e;
    e.max = Vec3(0.1, 0.1, 0.1);
    try {
        fluid::Fluid f(s, {e}, {});
        FAIL() << "bad settings accepted";
    } catch (const InputError& err) {
        const auto& ds = err.diagnostics();
        ASSERT_EQ(ds.size(), 2u);
        EXPECT_EQ(ds[0].message, "fluid 'w': wall_friction must be >= 0, got -1");
        EXPECT_EQ(ds[1].message, "fluid 'w': max_iterations must be >= 1, got 0");
    }
    // The scene reports the same findings, with their keywords' locations.
    const auto ds = errorsOf(fluidWith("max_iterations 0 wall_friction -1"));
    ASSERT_EQ(ds.size(), 2u) << dump(ds);
    EXPECT_EQ(ds[0].str(), "v.tomato:2:32: error: wall_friction must be >= 0, got -1");
    EXPECT_EQ(ds[1].str(), "v.tomato:2:15: error: max_iterations must be >= 1, got 0");
    EXPECT_TRUE(
        fluid::validateFluid(fluid::FluidSettings{}, {e}).empty());  // the defaults are usable
}

TEST(SceneValidationFluid, WholeNumbersOnlyForCounts) {
    const auto ds = errorsOf(fluidWith("max_iterations 2.5"));
    ASSERT_EQ(ds.size(), 1u) << dump(ds);
    EXPECT_THAT(ds[0].message, HasSubstr("expected a whole number, got 2.5"));
}

// ---- surface maps (thesis sec. 6.4) -------------------------------------------------------

const std::string kQuad = kRoot + "/tests/data/scenes/meshes/quad.obj";

TEST(SceneValidationMaps, MapsOnMeshesAndClothsAreAccepted) {
    for (const std::string& text :
         {"scene \"u\" { obstacle \"o\" { mesh \"" + kQuad + "\" maps \"" + kMap + "\" } }",
          "scene \"u\" { obstacle \"o\" { mesh \"" + kQuad + "\" maps \"" + kMap +
              "\" height 0.01 } }",
          "scene \"u\" { cloth \"c\" { grid 4 4 maps \"" + kMap + "\" height 0 } }"})
        EXPECT_TRUE(errorsOf(text).empty()) << text << dump(errorsOf(text));
}

TEST(SceneValidationMaps, EachMistakeIsAnErrorAtTheMapsKeyword) {
    struct Case {
        std::string text, what;
    };
    const std::vector<Case> cases = {
        {"scene \"u\" { obstacle \"o\" { plane maps \"" + kMap + "\" } }",
         "maps need a mesh obstacle"},
        {"scene \"u\" { obstacle \"o\" { sphere radius 1 maps \"" + kMap + "\" } }",
         "maps need a mesh obstacle"},
        {"scene \"u\" { obstacle \"o\" { mesh \"" + kQuad + "\" maps \"" + kMap +
             "\" height -1 } }",
         "maps height must be >= 0 m"},
        {"scene \"u\" { cloth \"c\" { grid 4 4 maps \"nothere.png\" } }",
         "cloth \"c\": map file 'nothere.png' not found"},
    };
    for (const Case& c : cases) {
        SCOPED_TRACE(c.text);
        const auto ds = errorsOf(c.text);
        ASSERT_EQ(ds.size(), 1u) << dump(ds);
        EXPECT_EQ(ds[0].where.str(), "v.tomato:1:" + std::to_string(c.text.find(" maps \"") + 2));
        EXPECT_THAT(ds[0].message, HasSubstr(c.what));
    }
    // A desc built in code is checked the same way.
    SceneDesc s;
    s.name = "built";
    ObstacleDesc o;
    o.name = "floor";
    o.maps.file = kMap;  // on a plane
    s.obstacles.push_back(o);
    const auto ds = validateScene(s);
    ASSERT_EQ(ds.size(), 1u) << dump(ds);
    EXPECT_THAT(ds[0].message, HasSubstr("obstacle \"floor\": maps need a mesh obstacle"));
}

// The fluid surface exists (src/surface): its statements are plain input.
TEST(SceneValidationOutput, SurfaceStatementsAreAccepted) {
    for (const char* text : {"scene \"u\" { output { obj surface } }",
                             "scene \"u\" { output { surface resolution 0.01 visibility off } }",
                             "scene \"u\" { output { surface field thesis } }",
                             "scene \"u\" { output { surface field zhu_bridson } }"})
        EXPECT_TRUE(errorsOf(text).empty()) << text << dump(errorsOf(text));
    const auto ds = errorsOf("scene \"u\" { output { surface resolution 0 } }");
    ASSERT_EQ(ds.size(), 1u) << dump(ds);
    EXPECT_THAT(ds[0].message, HasSubstr("resolution must be > 0"));
}

// RIB export exists (io/rib_writer.h): `rib` is accepted like obj and ply.
TEST(SceneValidationUnavailable, RibIsAvailable) {
    const auto ds = errorsOf("scene \"u\" { output { obj rib } }");
    EXPECT_TRUE(ds.empty()) << dump(ds);
}

// PNG frames are rendered (src/render), so png and its colour modes are plain input.
TEST(SceneValidationOutput, PngAndItsColourModesAreAccepted) {
    for (const char* text :
         {"scene \"p\" { output { png } }", "scene \"p\" { output { png 320 240 } }",
          "scene \"p\" { output { png color velocity particles density } }",
          "scene \"p\" { output { obj color plain particles pressure } }"})
        EXPECT_TRUE(errorsOf(text).empty()) << text << dump(errorsOf(text));
    const auto ds = errorsOf("scene \"p\" { output { png color speedy } }");
    ASSERT_EQ(ds.size(), 1u) << dump(ds);
    EXPECT_THAT(ds[0].message, HasSubstr("speedy"));
    EXPECT_THAT(ds[0].message, HasSubstr("velocity"));
}

TEST(SceneValidationFiles, AMissingTextureNamesTheObjectAndTheKeyword) {
    const auto ds = errorsOf(
        "scene \"t\" {\n  cloth \"hanky\" { grid 4 4 texture \"nothere.png\" }\n"
        "  obstacle \"floor\" { plane texture \"nothere.png\" }\n}\n");
    ASSERT_EQ(ds.size(), 2u) << dump(ds);
    EXPECT_EQ(ds[0].where.line, 2);
    EXPECT_THAT(ds[0].message, HasSubstr("cloth \"hanky\": texture file 'nothere.png' not found"));
    EXPECT_EQ(ds[1].where.line, 3);
    EXPECT_THAT(ds[1].message,
                HasSubstr("obstacle \"floor\": texture file 'nothere.png' not found"));
    EXPECT_TRUE(
        errorsOf("scene \"t\" { cloth \"c\" { grid 4 4 texture \"" + kMap + "\" } }").empty());
}

// Nothing in the language is unavailable at present: the defaults and every statement
// pass strict validation.
TEST(SceneValidationUnavailable, TheDefaultsUseNothingUnavailable) {
    SceneDesc plain;
    plain.name = "plain";
    plain.obstacles.push_back(ObstacleDesc{});
    plain.obstacles.back().name = "floor";
    EXPECT_TRUE(validateScene(plain).empty()) << dump(validateScene(plain));
}

TEST(SceneValidationFiles, AMissingMeshNamesTheObjectTheKeywordAndWhatToDo) {
    const auto ds = errorsOf(
        "scene \"m\" {\n  cloth \"hanky\" { mesh \"nothere.obj\" }\n"
        "  obstacle \"table\" { mesh \"table_missing.obj\" }\n}\n");
    ASSERT_EQ(ds.size(), 2u) << dump(ds);
    EXPECT_EQ(ds[0].where.line, 2);
    EXPECT_EQ(ds[0].where.column, 19);  // the mesh keyword
    EXPECT_THAT(ds[0].message, HasSubstr("cloth \"hanky\": mesh file 'nothere.obj' not found"));
    EXPECT_THAT(ds[0].message, HasSubstr("fix the path or add the file"));
    EXPECT_EQ(ds[1].where.line, 3);
    EXPECT_THAT(ds[1].message,
                HasSubstr("obstacle \"table\": mesh file 'table_missing.obj' not found"));
}

// ---- cloth contact thickness -----------------------------------------------------------

TEST(SceneValidationCloth, ThicknessMustBePositiveAndIsWrittenBackOnlyWhenSet) {
    const auto ds = errorsOf("scene \"t\" {\n  cloth \"c\" { grid 4 4 thickness 0 }\n}\n");
    ASSERT_EQ(ds.size(), 1u) << dump(ds);
    EXPECT_EQ(ds[0].str(), "v.tomato:2:24: error: thickness must be > 0, got 0");
    const SceneDesc s =
        parseSceneString("scene \"t\" {\n  cloth \"c\" { grid 4 4 thickness 0.005 }\n}\n");
    EXPECT_EQ(s.cloths[0].thickness, 0.005);
    EXPECT_THAT(writeScene(s), HasSubstr("thickness 0.005"));
    EXPECT_EQ(parseSceneString(writeScene(s)), s);
    const SceneDesc d = parseSceneString("scene \"t\" {\n  cloth \"c\" { grid 4 4 }\n}\n");
    EXPECT_EQ(d.cloths[0].thickness, 0.001);
    EXPECT_EQ(writeScene(d).find("thickness"), std::string::npos);
}
