// The World's coupled step (docs/architecture.md "The pipeline"): coupling steps that land on the
// frame times, cloths sub-stepping inside them, fluids predicting and committing, the
// one failure policy, the shared hash and the World-level obstacles.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

#include "core/error.h"
#include "scene/fluid_builder.h"
#include "scene/scene_parser.h"
#include "scene/world.h"

namespace tomato {
namespace {

// A small cloth beside a small fluid block in a tank. The cloth does not touch the fluid
// (no contact stage yet); both must advance over the same coupling steps.
std::string coupledScene(const std::string& cloth_integrator, const std::string& fluid_step,
                         const std::string& cloth_material =
                             "mass 0.1 stretch 500 shear 50 bend 5 damping projected 0.01",
                         const std::string& policy = "stop") {
    return "scene \"coupled\" {\n"
           "  duration 0.1 fps 50\n"
           "  cloth \"sheet\" {\n"
           "    grid 6 6 size 0.3 0.3 center 1 1 0\n"
           "    " +
           cloth_material +
           "\n"
           "    pin corners\n"
           "    integrator " +
           cloth_integrator +
           "\n"
           "    on_instability " +
           policy +
           "\n"
           "  }\n"
           "  fluid \"water\" {\n"
           "    block min 0 0 0 max 0.08 0.08 0.08 spacing 0.02\n"
           "    solver sph rest_density 1000 stiffness 1000 viscosity 0.05 radius 0.04\n"
           "    " +
           fluid_step +
           "\n"
           "  }\n"
           "  obstacle \"tank\" { box min 0 0 0 max 0.2 0.3 0.2 inside }\n"
           "}\n";
}

TEST(WorldCoupling, ClothSubStepsInsideEachFluidStepAndLandsOnFrames) {
    // Fluid fixed dt 1e-3, cloth dt 1e-4: ten cloth sub-steps per coupling step, twenty
    // coupling steps per 1/50 s frame.
    World w(parseSceneString(coupledScene("symplectic_euler dt 0.0001", "dt 0.001")));
    ASSERT_NE(w.hash(), nullptr);
    long long cloth_steps = 0;
    for (int k = 1; k <= 3; ++k) {
        const FrameRecord r = w.advanceFrame();
        EXPECT_EQ(r.coupling_steps, 20);
        ASSERT_EQ(r.cloths.size(), 1u);
        EXPECT_EQ(r.cloths[0].steps, 200);
        EXPECT_NEAR(r.cloths[0].dt_max, 1e-4, 1e-12);
        ASSERT_EQ(r.fluids.size(), 1u);
        EXPECT_EQ(r.fluids[0].steps, 20);
        EXPECT_NEAR(r.fluids[0].dt_max, 1e-3, 1e-12);
        // Every object lands exactly on the frame time.
        EXPECT_EQ(w.cloths()[0].time(), k * w.frameDt());
        EXPECT_EQ(r.time, k * w.frameDt());
        cloth_steps += r.cloths[0].steps;
    }
    EXPECT_EQ(w.couplingSteps(), 60);
    EXPECT_EQ(w.cloths()[0].steps(), cloth_steps);
    EXPECT_EQ(w.fluids()[0].steps, 60);
    // Cloth and fluid both moved: the cloth sags, the fluid block settles.
    EXPECT_GT(w.cloths()[0].cloth().kineticEnergy(), 0);
    EXPECT_GT(w.fluids()[0].fluid->kineticEnergy(), 0);
}

TEST(WorldCoupling, CflFluidSetsTheCouplingStep) {
    World w(parseSceneString(coupledScene("symplectic_euler dt 0.0001", "cfl 0.4 dt 0.002")));
    for (int k = 1; k <= 2; ++k) {
        const FrameRecord r = w.advanceFrame();
        ASSERT_EQ(r.fluids.size(), 1u);
        EXPECT_EQ(r.coupling_steps, r.fluids[0].steps);
        // The cloth takes at least ceil(h / dt) sub-steps of each coupling step h.
        EXPECT_GE(r.cloths[0].steps, int(std::floor(w.frameDt() / 1e-4 + 1e-6)));
        EXPECT_LE(r.cloths[0].dt_max, 1e-4 * (1 + 1e-9));
        EXPECT_EQ(w.cloths()[0].time(), k * w.frameDt());
    }
}

TEST(WorldCoupling, ImplicitClothTakesOneStepPerCouplingStep) {
    // An implicit cloth whose dt exceeds the fluid's step takes steps of h.
    World w(
        parseSceneString(coupledScene("backward_euler dt 0.01 solver cg tol 1e-8", "dt 0.001")));
    const FrameRecord r = w.advanceFrame();
    EXPECT_EQ(r.coupling_steps, 20);
    EXPECT_EQ(r.cloths[0].steps, 20);
    EXPECT_NEAR(r.cloths[0].dt_max, 1e-3, 1e-12);
}

TEST(WorldCoupling, FluidAloneMatchesItsOwnFrameStepping) {
    // The World's coupling steps for a fluid-only scene are the fluid's own steps: the
    // same frames as Fluid::advance, bit for bit.
    const std::string text =
        "scene \"f\" {\n  duration 0.1 fps 30\n  fluid \"water\" {\n"
        "    block min 0 0 0 max 0.08 0.1 0.08 spacing 0.02\n"
        "    solver dfsph rest_density 1000 viscosity 0.05 radius 0.04 xsph 0.1\n    cfl 0.3 dt "
        "0.004\n  }\n"
        "  obstacle \"tank\" { box min 0 0 0 max 0.2 0.3 0.2 inside }\n}\n";
    const SceneDesc scene = parseSceneString(text);
    World w(scene);
    const std::vector<Obstacle> obstacles = buildObstacles(scene);
    std::unique_ptr<fluid::Fluid> alone = buildFluid(scene.fluids[0], obstacles, nullptr);
    for (int k = 0; k < 3; ++k) {
        const FrameRecord r = w.advanceFrame();
        const fluid::FrameStats st =
            alone->advance(w.frameDt(), scene.gravity, (k + 1) * w.frameDt() - w.frameDt());
        EXPECT_EQ(r.fluids[0].steps, st.steps);
        EXPECT_EQ(r.coupling_steps, st.steps);
    }
    const auto& a = w.fluids()[0].fluid->positions();
    const auto& b = alone->positions();
    ASSERT_EQ(a.size(), b.size());
    for (std::size_t i = 0; i < a.size(); ++i) ASSERT_EQ(a[i], b[i]) << i;
}

TEST(WorldPolicy, HalveDtRescuesAClothInsideACoupledStep) {
    World w(parseSceneString(coupledScene(
        "symplectic_euler dt 0.001", "dt 0.001",
        "mass 0.01 stretch 5e4 shear 5e3 bend 50 damping projected 0.01", "halve_dt")));
    for (int k = 1; k <= 2; ++k) {
        EXPECT_NO_THROW(w.advanceFrame());
        EXPECT_EQ(w.cloths()[0].time(), k * w.frameDt());
    }
    ASSERT_FALSE(w.events().empty());
    EXPECT_THAT(w.events()[0], ::testing::HasSubstr("cloth \"sheet\""));
    EXPECT_THAT(w.events()[0], ::testing::HasSubstr("halved"));
    EXPECT_LT(w.cloths()[0].dt(), 1e-3);
    for (const Vec3& x : w.cloths()[0].cloth().positions()) ASSERT_TRUE(x.allFinite());
}

TEST(WorldPolicy, ImplicitRescuesAClothInsideACoupledStep) {
    World w(parseSceneString(coupledScene(
        "symplectic_euler dt 0.001", "dt 0.001",
        "mass 0.01 stretch 5e4 shear 5e3 bend 50 damping projected 0.01", "implicit")));
    EXPECT_NO_THROW(w.advanceFrame());
    ASSERT_FALSE(w.events().empty());
    EXPECT_THAT(w.events()[0], ::testing::HasSubstr("backward_euler"));
    EXPECT_TRUE(cloth::isImplicit(w.cloths()[0].cloth().settings().kind));
    EXPECT_EQ(w.cloths()[0].time(), w.frameDt());
}

TEST(WorldPolicy, StopNamesTheObjectStepTimeAndDt) {
    World w(parseSceneString(
        coupledScene("symplectic_euler dt 0.001", "dt 0.001",
                     "mass 0.01 stretch 5e4 shear 5e3 bend 50 damping projected 0.01", "stop")));
    try {
        w.advanceFrame();
        FAIL() << "no instability reported";
    } catch (const InstabilityError& e) {
        EXPECT_THAT(e.what(), ::testing::HasSubstr("cloth \"sheet\""));
        EXPECT_THAT(e.what(), ::testing::ContainsRegex("at step [0-9]+ \\(t = "));
        EXPECT_THAT(e.what(), ::testing::HasSubstr("dt = 0.001 s"));
        EXPECT_THAT(e.what(), ::testing::HasSubstr("predicted largest stable dt"));
    }
}

TEST(WorldPolicy, BlownUpFluidStopsTheCoupledStep) {
    // WCSPH at 4 h / c, far past its step limit (~1.2 h / c), beside a cloth.
    World w(
        parseSceneString("scene \"boom\" {\n  duration 1 fps 50\n"
                         "  cloth \"sheet\" { grid 4 4 size 0.3 0.3 center 1 1 0 pin corners "
                         "integrator symplectic_euler dt 0.001 }\n"
                         "  fluid \"water\" {\n    block min 0 0 0 max 0.1 0.2 0.1 spacing 0.02\n"
                         "    solver sph rest_density 1000 stiffness 1000 viscosity 0 radius "
                         "0.04\n    dt 0.005\n  }\n"
                         "  obstacle \"tank\" { box min 0 0 0 max 0.3 0.3 0.1 inside }\n}\n"));
    try {
        for (int k = 0; k < 50; ++k) w.advanceFrame();
        FAIL() << "no instability reported";
    } catch (const InstabilityError& e) {
        EXPECT_THAT(e.what(), ::testing::HasSubstr("fluid \"water\" (sph)"));
        EXPECT_THAT(e.what(), ::testing::ContainsRegex("at step [0-9]+ \\(t = "));
        EXPECT_THAT(e.what(), ::testing::HasSubstr("dt = 0.005 s"));
    }
}

TEST(WorldStages, ClothOnlySceneBuildsNoHashAndNoFluidStage) {
    World w(parseSceneString(
        "scene \"c\" {\n  duration 0.1 fps 30\n  cloth \"c\" { grid 4 4 size 1 1 center 0 1 0 "
        "integrator symplectic_euler dt 0.001 }\n"
        "  obstacle \"floor\" { plane point 0 0 0 normal 0 1 0 }\n}\n"));
    EXPECT_EQ(w.hash(), nullptr);
    const FrameRecord r = w.advanceFrame();
    EXPECT_EQ(r.coupling_steps, 1);
    EXPECT_TRUE(w.stages().has("cloth"));
    for (const char* absent : {"fluid", "neighbours", "broad_phase", "contact", "surface"})
        EXPECT_FALSE(w.stages().has(absent)) << absent;
    // The obstacle is still World geometry, there for the contact stage.
    ASSERT_EQ(w.obstacles().size(), 1u);
    EXPECT_EQ(w.obstacles()[0].name, "floor");
}

TEST(WorldStages, FluidSceneTimesItsNeighbourSearch) {
    World w(parseSceneString(coupledScene("symplectic_euler dt 0.0001", "dt 0.001")));
    w.advanceFrame();
    for (const char* present : {"cloth", "fluid", "neighbours"})
        EXPECT_TRUE(w.stages().has(present)) << present;
}

TEST(WorldObstacles, AnalyticShapesAndStaticTriangles) {
    const SceneDesc scene = parseSceneString(
        "scene \"o\" {\n  fluid \"water\" {\n    block min 0.3 0.3 0.3 max 0.4 0.4 0.4 spacing "
        "0.02\n"
        "    solver sph radius 0.04\n  }\n"
        "  obstacle \"tank\" { box min 0 0 0 max 1 1 1 inside }\n"
        "  obstacle \"floor\" { plane point 0 0 0 normal 0 1 0 }\n"
        "  obstacle \"ball\" { sphere center 0.7 0.7 0.7 radius 0.1 }\n}\n");
    World w(scene);
    ASSERT_EQ(w.obstacles().size(), 3u);
    const Obstacle& box = w.obstacles()[0];
    EXPECT_EQ(box.shape, ObstacleShape::Box);
    EXPECT_EQ(box.triangles.size(), 12u);
    // Each face's triangles point out of the box: their normals leave through the face.
    const Vec3 centre = 0.5 * (box.min + box.max);
    for (const auto& t : box.triangles) {
        const Vec3 a = box.vertices[t[0]], b = box.vertices[t[1]], c = box.vertices[t[2]];
        const Vec3 n = (b - a).cross(c - a);
        EXPECT_GT(n.dot((a + b + c) / 3 - centre), 0);
    }
    EXPECT_TRUE(w.obstacles()[1].triangles.empty());  // a plane is unbounded: analytic only
    const Obstacle& ball = w.obstacles()[2];
    EXPECT_EQ(ball.triangles.size(), 2u * 48 * 23);
    for (const Vec3& x : ball.vertices) EXPECT_NEAR((x - ball.center).norm(), ball.radius, 1e-12);
    // The sphere's triangles are in the World's hash as static triangles, for the contact
    // stage; the box is the fluid's analytic wall and stays out.
    ASSERT_NE(w.hash(), nullptr);
    EXPECT_EQ(w.hash()->triangles().staticCount(), Index(ball.triangles.size()));
}

}  // namespace
}  // namespace tomato
