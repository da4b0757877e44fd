// Scene writer (scene/scene_writer.h): parse(write(s)) == s for every sample scene and
// for hand-built descs with unusual values; the text is a fixed point of write∘parse.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <limits>

#include "scene/scene_parser.h"
#include "scene/scene_writer.h"

using namespace tomato;
namespace fs = std::filesystem;

namespace {

const std::string kRoot = TOMATO_SOURCE_DIR;

// Statements this build cannot honour yet (png, maps, ...) are kept, as the studio
// keeps them: the writer must write them back.
SceneParseOptions keepUnavailable() {
    SceneParseOptions o;
    o.accept_unavailable = true;
    return o;
}

// Round trip through text, the written text parsed as if it stood where `file` does
// (so relative mesh paths still resolve).
SceneDesc roundTrip(const SceneDesc& s, const std::string& file = "<string>") {
    const std::string text = writeScene(s);
    try {
        return parseSceneString(text, file, keepUnavailable());
    } catch (const InputError& e) {
        ADD_FAILURE() << "written scene does not parse:\n" << e.what() << "\n" << text;
        return {};
    }
}

std::vector<std::string> sampleScenes() {
    std::vector<std::string> files;
    for (const std::string& dir : {kRoot + "/scenes", kRoot + "/tests/data/scenes"}) {
        if (!fs::is_directory(dir)) continue;
        for (const auto& e : fs::directory_iterator(dir))
            if (e.path().extension() == ".tomato") files.push_back(e.path().string());
    }
    return files;
}

}  // namespace

TEST(SceneWriter, RoundTripsEverySampleScene) {
    const auto files = sampleScenes();
    ASSERT_GE(files.size(), 3u);
    for (const auto& f : files) {
        SCOPED_TRACE(f);
        const SceneDesc s = parseSceneFile(f, keepUnavailable());
        const SceneDesc back = roundTrip(s, f);
        EXPECT_TRUE(back == s) << writeScene(s) << "\n---\n" << writeScene(back);
        // The text is a fixed point.
        EXPECT_EQ(writeScene(back), writeScene(s));
    }
}

TEST(SceneWriter, RoundTripsUnusualValues) {
    SceneDesc s;
    s.name = std::string("a \"quoted\" \\ name\twith\nnewlines ") + std::string(300, 'x');
    s.duration = 1e-300;
    s.fps = 1.7976931348623157e308 / 1e10;
    s.gravity = Vec3(-0.0, 0.1 + 0.2, 5e-324);
    ClothDesc c;
    c.name = "c\"1";
    c.grid_nx = 2;
    c.grid_ny = 100000;
    c.size_x = 1.0 / 3.0;
    c.center = Vec3(-1e-17, 123456789.123456789, -0.0);
    c.material.damping_model = cloth::DampingModel::Point;
    c.material.damping = 0;
    c.pin_mode = PinMode::Indices;
    c.pins = {0, 1, 199999};
    c.integrator.kind = cloth::IntegratorKind::Verlet;
    c.integrator.dt = std::nextafter(1e-4, 1.0);
    c.integrator.solver = cloth::LinearSolverKind::Cholmod;
    c.integrator.cg_max_iterations = 2147483647;
    s.cloths.push_back(c);
    ClothDesc m;
    m.name = "mesh";
    m.shape = ClothShape::Mesh;
    m.mesh = kRoot + "/tests/data/scenes/meshes/quad.obj";
    m.scale = 2.5;
    m.pin_mode = PinMode::None;
    m.maps = {kRoot + "/tests/data/scenes/maps/friction.png", 0.1 + 0.2};
    s.cloths.push_back(m);
    FluidDesc f;
    f.name = "f";
    // Every fluid setting the language has, none at its default (settings.name is left
    // at its default: it is derived from the fluid's name).
    fluid::FluidSettings& fs = f.settings;
    fs.solver = fluid::SolverKind::SPH;
    fs.rest_density = 998.25;
    fs.stiffness = 1.0 / 3.0;
    fs.near_stiffness = 2e-7;
    fs.viscosity = 0;
    fs.surface_tension = 0.0725;
    fs.radius = 0.3;
    fs.dt = std::nextafter(1e-3, 0.0);
    fs.cfl = 0.45;
    fs.min_dt = 1e-9;
    fs.xsph = 1;
    fs.wall_friction = 17.5;
    fs.density_tolerance = 1e-5;
    fs.divergence_tolerance = 3e-3;
    fs.max_density_tolerance = 0.02;
    fs.max_iterations = 2147483647;
    fs.reorder_interval = 0;
    EmitterDesc e;
    e.settings.kind = EmitterKind::Nozzle;
    e.settings.center = Vec3(0, 1, 0);
    e.settings.radius = 0.25;
    e.settings.speed = 3;
    e.settings.from = 0;
    e.settings.to = 1e300;
    e.settings.spacing = 0.1;
    f.emitters.push_back(e);
    EmitterDesc b;
    b.settings.kind = EmitterKind::Block;
    b.settings.min = Vec3(-1, -1, -1);
    b.settings.max = Vec3(1, 1, 1);
    b.settings.spacing = 0.1;
    f.emitters.push_back(b);
    s.fluids.push_back(f);
    for (auto shape : {ObstacleShape::Box, ObstacleShape::Plane, ObstacleShape::Sphere}) {
        ObstacleDesc o;
        o.name = "o" + std::to_string(static_cast<int>(shape));
        o.shape = shape;
        // Only the fields of the shape: the writer writes no others.
        if (shape == ObstacleShape::Box) {
            o.max = Vec3(1, 2, 3);
            o.inside = true;
        }
        if (shape == ObstacleShape::Plane) o.normal = Vec3(0, 0, -1);
        if (shape == ObstacleShape::Sphere) o.radius = 1e-5;
        o.static_friction = 0.5;
        o.dynamic_friction = 0.25;
        s.obstacles.push_back(o);
    }
    s.camera = CameraDesc{};
    s.camera->fov = 179.99999999999997;
    s.lights.push_back(LightDesc{});
    s.lights.push_back(LightDesc{});
    s.lights[1].color = Vec3(0, 0, 0);
    s.output.obj = false;
    s.output.ply = true;
    s.output.png = true;
    s.output.png_width = 1;
    s.output.png_height = 16384;
    s.cloths[0].texture = kRoot + "/tests/data/scenes/maps/friction.png";
    s.cloths[0].static_friction = 0.3;
    s.cloths[0].dynamic_friction = 0.125;
    s.obstacles[0].texture = kRoot + "/tests/data/scenes/maps/friction.png";
    s.output.cloth_color = ClothColor::Velocity;
    s.output.particle_color = ParticleColor::Pressure;
    s.output.visibility = false;

    const SceneDesc back = roundTrip(s);
    EXPECT_TRUE(back == s) << writeScene(s) << "\n---\n" << writeScene(back);
    EXPECT_EQ(back.name, s.name);
    EXPECT_TRUE(std::signbit(back.gravity.x()));  // -0 survives
    EXPECT_EQ(back.gravity.z(), 5e-324);
    EXPECT_EQ(back.cloths[0].integrator.dt, c.integrator.dt);
    // Field by field for the fluid, so a setting the writer forgot shows by name.
    ASSERT_EQ(back.fluids.size(), 1u);
    const fluid::FluidSettings& bs = back.fluids[0].settings;
    EXPECT_EQ(bs.name, "f");  // derived from the fluid's name by the parser
    EXPECT_EQ(bs.solver, fs.solver);
    EXPECT_EQ(bs.rest_density, fs.rest_density);
    EXPECT_EQ(bs.stiffness, fs.stiffness);
    EXPECT_EQ(bs.near_stiffness, fs.near_stiffness);
    EXPECT_EQ(bs.viscosity, fs.viscosity);
    EXPECT_EQ(bs.surface_tension, fs.surface_tension);
    EXPECT_EQ(bs.radius, fs.radius);
    EXPECT_EQ(bs.dt, fs.dt);
    EXPECT_EQ(bs.cfl, fs.cfl);
    EXPECT_EQ(bs.min_dt, fs.min_dt);
    EXPECT_EQ(bs.xsph, fs.xsph);
    EXPECT_EQ(bs.wall_friction, fs.wall_friction);
    EXPECT_EQ(bs.density_tolerance, fs.density_tolerance);
    EXPECT_EQ(bs.divergence_tolerance, fs.divergence_tolerance);
    EXPECT_EQ(bs.max_density_tolerance, fs.max_density_tolerance);
    EXPECT_EQ(bs.max_iterations, fs.max_iterations);
    EXPECT_EQ(bs.reorder_interval, fs.reorder_interval);
}

// Every solver the writer can print parses back to the same solver.
TEST(SceneWriter, RoundTripsEveryFluidSolver) {
    for (const auto kind :
         {fluid::SolverKind::SPH, fluid::SolverKind::Clavet, fluid::SolverKind::DFSPH}) {
        SceneDesc s =
            parseSceneString("scene \"k\" { fluid \"w\" { block min 0 0 0 max 0.1 0.1 0.1 } }");
        s.fluids[0].settings.solver = kind;
        const SceneDesc back = roundTrip(s);
        ASSERT_EQ(back.fluids.size(), 1u);
        EXPECT_EQ(back.fluids[0].settings.solver, kind);
    }
}

// A scene that uses nothing this build lacks is written without those statements, so
// the written text passes `tomato check` (strict parsing) as it stands.
TEST(SceneWriter, WritesNoUnavailableStatementsUnlessSet) {
    const SceneDesc s = parseSceneString(
        "scene \"w\" { fluid \"w\" { block min 0 0 0 max 0.1 0.1 0.1 }\n"
        "  obstacle \"floor\" { plane } output { ply } }");
    const std::string text = writeScene(s);
    for (const char* kw :
         {"friction", "maps", "height", "png", "rib", "surface", "resolution", "visibility"})
        EXPECT_EQ(text.find(std::string(" ") + kw + " "), std::string::npos) << kw << " written:\n"
                                                                             << text;
    EXPECT_TRUE(parseSceneString(text) == s) << text;
}

// Every colour mode of PNG frames survives the writer.
TEST(SceneWriter, RoundTripsEveryColourMode) {
    for (ClothColor c : {ClothColor::Plain, ClothColor::Velocity})
        for (ParticleColor p :
             {ParticleColor::Speed, ParticleColor::Density, ParticleColor::Pressure}) {
            SceneDesc s = parseSceneString("scene \"c\" { output { png 64 48 } }");
            s.output.cloth_color = c;
            s.output.particle_color = p;
            const SceneDesc back = parseSceneString(writeScene(s));
            EXPECT_TRUE(back == s) << writeScene(s);
            EXPECT_EQ(back.output.cloth_color, c);
            EXPECT_EQ(back.output.particle_color, p);
        }
}

// The fluid surface's settings survive the writer, each field and visibility setting.
TEST(SceneWriter, RoundTripsTheSurfaceOutput) {
    for (SurfaceField f : {SurfaceField::ZhuBridson, SurfaceField::Thesis})
        for (bool visibility : {true, false})
            for (bool on : {true, false}) {
                SceneDesc s = parseSceneString("scene \"s\" { output { obj } }");
                s.output.surface = on;
                s.output.surface_field = f;
                s.output.visibility = visibility;
                s.output.surface_resolution = 0.0037;
                const SceneDesc back = parseSceneString(writeScene(s));
                EXPECT_TRUE(back == s) << writeScene(s);
                EXPECT_EQ(back.output.surface_field, f);
            }
    const SceneDesc t = parseSceneString("scene \"s\" { output { surface field thesis } }");
    EXPECT_EQ(t.output.surface_field, SurfaceField::Thesis);
    EXPECT_TRUE(t.output.surface);
}

TEST(SceneWriter, FormatsNumbersShortestAndExact) {
    EXPECT_EQ(formatReal(0.1), "0.1");
    EXPECT_EQ(formatReal(-0.0), "-0");
    EXPECT_EQ(formatReal(30), "30");
    EXPECT_EQ(formatReal(1e-300), "1e-300");
    EXPECT_EQ(quoteString("a\"b\\c\n"), "\"a\\\"b\\\\c\\n\"");
}

TEST(SceneWriter, AnEmptyOutputBlockStaysEmpty) {
    SceneDesc s = parseSceneString("scene \"o\" { output { } }");
    EXPECT_TRUE(roundTrip(s) == s);
    EXPECT_FALSE(roundTrip(s).output.obj);
}

// Every linear-solver keyword the writer can print must parse back to the same solver
// (a value the writer prints but the parser rejects would lose the user's scene).
TEST(SceneWriter, RoundTripsEveryLinearSolver) {
    for (const auto kind : {cloth::LinearSolverKind::CG, cloth::LinearSolverKind::Cholmod,
                            cloth::LinearSolverKind::Multigrid}) {
        SceneDesc s =
            parseSceneString("scene \"k\" { cloth \"c\" { grid 4 4 integrator backward_euler } }");
        s.cloths[0].integrator.solver = kind;
        const SceneDesc back = roundTrip(s);
        ASSERT_EQ(back.cloths.size(), 1u);
        EXPECT_EQ(back.cloths[0].integrator.solver, kind);
    }
}

// Both filter forms survive write -> parse; `filter L` alone is the consistent form.
TEST(SceneWriter, FilterFormRoundTrips) {
    for (const char* form : {"", " consistent", " thesis"}) {
        const std::string text =
            std::string(
                "scene \"f\" { cloth \"c\" { grid 4 4 integrator symplectic_euler filter 1.5") +
            form + " } }";
        const SceneDesc s = parseSceneString(text);
        EXPECT_EQ(s.cloths[0].integrator.filter_form, std::string(form) == " thesis"
                                                          ? cloth::FilterForm::Thesis
                                                          : cloth::FilterForm::Consistent);
        const SceneDesc back = parseSceneString(writeScene(s));
        EXPECT_EQ(back.cloths[0].integrator, s.cloths[0].integrator) << form;
    }
}
