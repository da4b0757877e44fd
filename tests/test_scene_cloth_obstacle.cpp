// The World's cloth-obstacle contact stage (scene/cloth_contact_stage.h, docs/contact.md
// "Cloth against obstacles"): a cloth hitting a box at 10 m/s at its dt and at 4x it with
// no vertex inside the box (box and mesh obstacle), spheres and planes, a cloth coming to
// rest on a table without jitter or creep, a sheet on a slope that slides exactly when
// tan(angle) exceeds the friction coefficient, 1 and 2 threads agreeing, and a cloth far
// from every obstacle keeping its own sub-steps.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <sstream>

#include "scene/scene_parser.h"
#include "scene/world.h"

#ifdef _OPENMP
#include <omp.h>
#endif

namespace tomato {
namespace {

const std::string kBoxMesh = std::string(TOMATO_SOURCE_DIR) + "/scenes/meshes/tank_box.obj";

// A square cloth of n x n vertices, `size` wide, centred at `center`, falling under
// `gravity` (m/s^2, along -y) onto the obstacle text.
std::string dropScene(int n, Real size, const Vec3& center, Real gravity, Real duration, Real fps,
                      const std::string& integrator, Real dt, const std::string& obstacles,
                      Real thickness = 0.002) {
    std::ostringstream s;
    s.precision(17);
    s << "scene \"drop\" {\n  duration " << duration << " fps " << fps << " gravity 0 " << -gravity
      << " 0\n"
      << "  cloth \"c\" { grid " << n << " " << n << " size " << size << " " << size << " center "
      << center.x() << " " << center.y() << " " << center.z()
      << " mass 0.1 stretch 300 shear 30 bend 1 damping projected 0.05 thickness " << thickness
      << " integrator " << integrator << " dt " << dt << " }\n"
      << obstacles << "}\n";
    return s.str();
}

bool insideBox(const Vec3& x, const Vec3& lo, const Vec3& hi) {
    return (x.array() > lo.array()).all() && (x.array() < hi.array()).all();
}

// A cloth dropped from 0.5 m under 100 m/s^2 meets the box top at 10 m/s.
void dropOnBox(const std::string& obstacle, Real dt) {
    const Vec3 lo(0, 0, 0), hi(0.4, 0.4, 0.4);
    World w(parseSceneString(
        dropScene(12, 0.6, Vec3(0.2, 0.9, 0.2), 100, 0.25, 40, "backward_euler", dt, obstacle)));
    ASSERT_NE(w.clothContactStage(), nullptr);
    long long contacts = 0;
    Real fastest = 0;
    for (int f = 0; f < 10; ++f) {
        const FrameRecord r = w.advanceFrame();
        ASSERT_TRUE(r.cloths[0].contacts.has_value());
        contacts += *r.cloths[0].contacts;
        const auto& x = w.cloths()[0].cloth().positions();
        for (std::size_t i = 0; i < x.size(); ++i)
            ASSERT_FALSE(insideBox(x[i], lo, hi))
                << "frame " << r.index << " vertex " << i << " at " << x[i].transpose();
        for (const Vec3& v : w.cloths()[0].cloth().velocities())
            fastest = std::max(fastest, v.norm());
    }
    EXPECT_GT(fastest, 9.5);  // it did come in at about 10 m/s
    EXPECT_GT(contacts, 0);
    // The middle of the cloth lies on the top, the thickness above it.
    const auto& x = w.cloths()[0].cloth().positions();
    EXPECT_NEAR(x[6 * 12 + 6].y(), 0.402, 1e-3);
}

TEST(ClothOnObstacles, ClothAt10MetresPerSecondNeverEndsInsideABox) {
    const std::string box = "  obstacle \"b\" { box min 0 0 0 max 0.4 0.4 0.4 }\n";
    dropOnBox(box, 0.001);
    dropOnBox(box, 0.004);
}

TEST(ClothOnObstacles, ClothAt10MetresPerSecondNeverEndsInsideAMeshBox) {
    const std::string mesh = "  obstacle \"b\" { mesh \"" + kBoxMesh + "\" }\n";
    dropOnBox(mesh, 0.001);
    dropOnBox(mesh, 0.004);
}

TEST(ClothOnObstacles, ClothOnASphereAndAPlaneStaysOutsideBoth) {
    World w(
        parseSceneString(dropScene(12, 0.8, Vec3(0, 0.6, 0), 100, 0.25, 40, "backward_euler", 0.002,
                                   "  obstacle \"s\" { sphere center 0 0.2 0 radius 0.2 }\n"
                                   "  obstacle \"floor\" { plane point 0 0 0 normal 0 1 0 }\n")));
    long long contacts = 0;
    for (int f = 0; f < 10; ++f) {
        contacts += *w.advanceFrame().cloths[0].contacts;
        for (const Vec3& x : w.cloths()[0].cloth().positions()) {
            ASSERT_GE((x - Vec3(0, 0.2, 0)).norm(), 0.2);
            ASSERT_GE(x.y(), 0);
        }
    }
    EXPECT_GT(contacts, 0);
    // The middle sits on the sphere, the thickness off it; the corners hang down past its
    // equator.
    const auto& x = w.cloths()[0].cloth().positions();
    EXPECT_NEAR((x[6 * 12 + 6] - Vec3(0, 0.2, 0)).norm(), 0.202, 1e-3);
    EXPECT_LT(x[0].y(), 0.2);
}

TEST(ClothOnObstacles, ClothOnATableComesToRestAndStaysThere) {
    // The cloth overhangs the table by 5 cm on every side; friction holds it.
    World w(parseSceneString(
        dropScene(13, 0.6, Vec3(0, 0.45, 0), 9.81, 3.0, 30, "symplectic_euler", 0.0005,
                  "  obstacle \"table\" { box min -0.25 0 -0.25 max 0.25 0.4 0.25 "
                  "friction 0.8 0.6 }\n")));
    std::vector<Real> energy;
    Vec3Array before;
    for (int f = 0; f < 90; ++f) {
        if (f == 60) before = w.cloths()[0].cloth().positions();
        energy.push_back(w.advanceFrame().kinetic_energy);
    }
    EXPECT_GT(*std::max_element(energy.begin(), energy.begin() + 10), 1e-3);  // it fell
    // At rest for the last second: no jitter...
    for (int f = 60; f < 90; ++f) EXPECT_LT(energy[std::size_t(f)], 1e-9) << "frame " << f + 1;
    // ... and no creep.
    const auto& after = w.cloths()[0].cloth().positions();
    Real moved = 0;
    for (std::size_t i = 0; i < after.size(); ++i)
        moved = std::max(moved, (after[i] - before[i]).norm());
    EXPECT_LT(moved, 1e-7);
    EXPECT_NEAR(after[6 * 13 + 6].y(), 0.402, 1e-4);
}

// The mean x of a cloth lying on the floor after `seconds` under gravity tilted by `angle`
// about z (the floor's slope seen from the cloth), with friction `mu`.
Real slideOnSlope(Real angle, Real mu, Real seconds) {
    const Real g = 9.81;
    std::ostringstream s;
    s.precision(17);
    s << "scene \"slope\" {\n  duration " << seconds << " fps 20 gravity " << g * std::sin(angle)
      << " " << -g * std::cos(angle) << " 0\n"
      << "  cloth \"c\" { grid 8 8 size 0.2 0.2 center 0 0.002 0 mass 0.05 stretch 300 "
         "shear 30 bend 1 damping projected 0.05 thickness 0.002 integrator symplectic_euler "
         "dt 0.0005 }\n"
      << "  obstacle \"floor\" { plane point 0 0 0 normal 0 1 0 friction " << mu << " " << mu
      << " }\n}\n";
    World w(parseSceneString(s.str()));
    const int frames = int(std::lround(seconds * 20));
    for (int f = 0; f < frames; ++f) w.advanceFrame();
    Real mean = 0;
    for (const Vec3& x : w.cloths()[0].cloth().positions()) {
        EXPECT_NEAR(x.y(), 0.002, 1e-6);  // stays on the floor
        mean += x.x();
    }
    return mean / Real(w.cloths()[0].cloth().vertexCount());
}

TEST(ClothOnObstacles, ASheetOnASlopeSlidesExactlyWhenTheSlopeExceedsFriction) {
    const Real angle = std::atan(0.5), t = 0.5, g = 9.81;
    // tan(angle) = 0.5 below the coefficient: it stays.
    EXPECT_LT(std::abs(slideOnSlope(angle, 0.55, t)), 1e-9);
    // Above it: it slides with the acceleration g (sin - mu cos) of Coulomb's dynamic
    // friction.
    const Real mu = 0.3;
    const Real expected = 0.5 * g * (std::sin(angle) - mu * std::cos(angle)) * t * t;
    EXPECT_NEAR(slideOnSlope(angle, mu, t), expected, 0.02 * expected);
    // Frictionless: free fall along the slope.
    const Real free = 0.5 * g * std::sin(angle) * t * t;
    EXPECT_NEAR(slideOnSlope(angle, 0, t), free, 0.02 * free);
}

#ifdef _OPENMP
TEST(ClothOnObstacles, OneAndTwoThreadsGiveTheSameCloth) {
    // 70 x 70 vertices (enough for the parallel queries and response, 4096 points)
    // starting just above a table mesh and within its thickness of a box as wide as it.
    std::ostringstream text;
    text << "scene \"threads\" {\n  duration 0.02 fps 100 gravity 0 -9.81 0\n"
         << "  cloth \"c\" { grid 70 70 size 1.2 1.2 center 0 0.765 0 mass 1 stretch 30 shear 3 "
            "bend 0.1 damping projected 0.01 thickness 0.004 integrator symplectic_euler dt "
            "0.001 }\n"
         << "  obstacle \"table\" { mesh \"" << TOMATO_SOURCE_DIR
         << "/scenes/meshes/table.obj\" friction 0.5 0.4 }\n"
         << "  obstacle \"b\" { box min -0.7 0 -0.7 max 0.7 0.762 0.7 friction 0.3 0.2 }\n"
         << "  obstacle \"s\" { sphere center -0.3 0.76 0 radius 0.05 }\n"
         << "  obstacle \"floor\" { plane point 0 0 0 normal 0 1 0 }\n}\n";
    const std::string scene = text.str();
    const int saved = omp_get_max_threads();
    Vec3Array x[2];
    long long contacts[2] = {0, 0};
    for (int k = 0; k < 2; ++k) {
        omp_set_num_threads(k + 1);
        World w(parseSceneString(scene));
        for (int f = 0; f < 2; ++f) contacts[k] += *w.advanceFrame().cloths[0].contacts;
        x[k] = w.cloths()[0].cloth().positions();
    }
    omp_set_num_threads(saved);
    EXPECT_GT(contacts[0], 0);
    EXPECT_EQ(contacts[0], contacts[1]);
    ASSERT_EQ(x[0].size(), x[1].size());
    for (std::size_t i = 0; i < x[0].size(); ++i) ASSERT_EQ(x[0][i], x[1][i]) << i;
}
#endif

TEST(ClothOnObstacles, AClothFarFromEveryObstacleKeepsItsOwnSubSteps) {
    // The floor is 10 m below: no contact, one coupling step per frame, as with no obstacle.
    World w(
        parseSceneString(dropScene(6, 0.3, Vec3(0, 10, 0), 9.81, 0.1, 10, "symplectic_euler", 0.001,
                                   "  obstacle \"floor\" { plane point 0 0 0 normal 0 1 0 }\n")));
    const FrameRecord r = w.advanceFrame();
    EXPECT_EQ(r.coupling_steps, 1);
    EXPECT_EQ(r.cloths[0].steps, 100);
    EXPECT_EQ(*r.cloths[0].contacts, 0);
}

}  // namespace
}  // namespace tomato
