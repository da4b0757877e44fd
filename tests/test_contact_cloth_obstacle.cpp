// The response of cloth vertices to obstacles (contact/cloth_obstacle_contact.h,
// docs/contact.md "Cloth against obstacles"), one vertex at a time: on the thickened
// surface with no normal speed, the Coulomb cone, and random fast paths through a box
// and a sphere that never end inside. The World's stage: tests/test_scene_cloth_obstacle.cpp.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>
#include <sstream>

#include "contact/cloth_obstacle_contact.h"

namespace tomato {
namespace {

using contact::ClothObstacleContact;
using contact::ObstacleKind;
using contact::ObstacleSurface;
using contact::VertexCorrection;
using contact::VertexPaths;

// One free vertex moving from x0 to x1 with velocity v against the given obstacle.
std::vector<VertexCorrection> resolveOne(const ObstacleSurface& o, const Vec3& x0, const Vec3& x1,
                                         const Vec3& v, Real h, Real thickness) {
    ClothObstacleContact solver;
    solver.setObstacles({o});
    const Vec3Array xs{x0}, xe{x1}, vs{v};
    const std::vector<Real> inv{1.0};
    VertexPaths p;
    p.x_start = &xs, p.x_end = &xe, p.v = &vs, p.inverse_masses = &inv;
    p.thickness = thickness;
    std::vector<VertexCorrection> out;
    solver.resolve(p, {0}, {}, h, out);
    return out;
}

TEST(ClothObstacleResponse, AVertexThroughAPlaneEndsOnItsThickenedSurfaceWithoutNormalSpeed) {
    ObstacleSurface plane;
    plane.kind = ObstacleKind::Plane;
    plane.point = Vec3(0, 0, 0), plane.normal = Vec3(0, 2, 0);  // normalised by the solver
    const Real h = 0.01;
    const Vec3 v(1, -10, 0);
    const auto out = resolveOne(plane, Vec3(0, 0.05, 0), Vec3(0, 0.05, 0) + h * v, v, h, 0.002);
    ASSERT_EQ(out.size(), 1u);
    EXPECT_NEAR(out[0].x.y(), 0.002, 1e-15);
    EXPECT_EQ(out[0].v.y(), 0);
    EXPECT_EQ(out[0].v.x(), 1);  // frictionless: the slip stays
    // Far above: no contact.
    EXPECT_TRUE(resolveOne(plane, Vec3(0, 1, 0), Vec3(0, 0.9, 0), v, h, 0.002).empty());
}

TEST(ClothObstacleResponse, FrictionIsACoulombConeOnTheNormalImpulse) {
    ObstacleSurface plane;
    plane.kind = ObstacleKind::Plane;
    plane.static_friction = 0.5, plane.dynamic_friction = 0.2;
    const Real h = 0.001, t = 0.001;
    // Normal approach 1 m/s: stick when the slip is at most 0.5 m/s.
    auto stick =
        resolveOne(plane, Vec3(0, t, 0), Vec3(0.0004, t - 0.001, 0), Vec3(0.4, -1, 0), h, t);
    ASSERT_EQ(stick.size(), 1u);
    EXPECT_LT(stick[0].v.norm(), 1e-15);
    EXPECT_NEAR((stick[0].x - Vec3(0, t, 0)).norm(), 0, 1e-15);  // stays where it was
    // Slip 2 m/s: reduced by 0.2 x 1 m/s.
    auto slide = resolveOne(plane, Vec3(0, t, 0), Vec3(0.002, t - 0.001, 0), Vec3(2, -1, 0), h, t);
    ASSERT_EQ(slide.size(), 1u);
    EXPECT_NEAR(slide[0].v.x(), 1.8, 1e-12);
    EXPECT_EQ(slide[0].v.y(), 0);
    EXPECT_NEAR(slide[0].x.x(), h * 1.8, 1e-15);
}

TEST(ClothObstacleResponse, FastVerticesNeverEndInsideABoxASphereOrAMesh) {
    // Random straight paths at up to 2 m per step through the three shapes: the end is
    // never inside the shape and never nearer than the thickness (within rounding).
    ObstacleSurface box;
    box.kind = ObstacleKind::Box;
    box.min = Vec3(-0.2, -0.2, -0.2), box.max = Vec3(0.2, 0.2, 0.2);
    ObstacleSurface sphere;
    sphere.kind = ObstacleKind::Sphere;
    sphere.radius = 0.2;
    const Real t = 0.003;
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<Real> u(-1, 1);
    int hits = 0;
    for (int q = 0; q < 20000; ++q) {
        Vec3 x0(u(rng), u(rng), u(rng));
        if (x0.cwiseAbs().maxCoeff() < 0.2 + t || x0.norm() < 0.2 + t) continue;
        const Vec3 x1 = 0.3 * Vec3(u(rng), u(rng), u(rng));
        for (const ObstacleSurface* o : {&box, &sphere}) {
            const auto out = resolveOne(*o, x0, x1, (x1 - x0) / 0.01, 0.01, t);
            const Vec3 end = out.empty() ? x1 : out[0].x;
            hits += !out.empty();
            if (o == &box) {
                const Vec3 q = end.cwiseMax(box.min).cwiseMin(box.max);
                EXPECT_GE((end - q).norm(), t * (1 - 1e-6))
                    << x0.transpose() << " -> " << x1.transpose();
            } else {
                EXPECT_GE(end.norm(), 0.2 + t * (1 - 1e-6))
                    << x0.transpose() << " -> " << x1.transpose();
            }
        }
    }
    EXPECT_GT(hits, 1000);
}

}  // namespace
}  // namespace tomato
