// The thesis' collision rig (fig. 6.4): a frictionless particle bouncing inside a
// closed box and inside a closed "diamond" (octahedron), both single layers of
// triangles, with a random step of up to one crossing of the shape, for 1e6 steps;
// a winding-number test, written here, checks that it never escapes. And a particle
// aimed exactly at an edge and at a vertex shared by several triangles (fig. 6.3).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "contact/contact_mesh.h"
#include "contact/static_response.h"

namespace tomato::contact {
namespace {

// The cube [-1, 1]^3, two triangles a face, wound outwards.
ContactMesh box() {
    Vec3Array v;
    for (int i = 0; i < 8; ++i) v.emplace_back(i & 1 ? 1 : -1, i & 2 ? 1 : -1, i & 4 ? 1 : -1);
    // Each face as a quad (counter-clockwise seen from outside), split on a diagonal.
    const int quads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                             {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
    std::vector<Triangle> t;
    for (const auto& q : quads) {
        t.push_back({q[0], q[1], q[2]});
        t.push_back({q[0], q[2], q[3]});
    }
    return ContactMesh(std::move(v), std::move(t));
}

// The octahedron with vertices +-e_i, wound outwards.
ContactMesh diamond() {
    Vec3Array v = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
    std::vector<Triangle> t;
    for (Index x : {0, 1})
        for (Index y : {2, 3})
            for (Index z : {4, 5}) {
                // Outward when (x, y, z) is right-handed for the octant's signs.
                const int sign = (x == 0 ? 1 : -1) * (y == 2 ? 1 : -1) * (z == 4 ? 1 : -1);
                if (sign > 0)
                    t.push_back({x, y, z});
                else
                    t.push_back({x, z, y});
            }
    return ContactMesh(std::move(v), std::move(t));
}

// Generalised winding number of the closed mesh around x: the triangles' solid angles
// (Van Oosterom and Strackee) over 4 pi; 1 inside, 0 outside.
double windingNumber(const ContactMesh& mesh, const Vec3& x) {
    double total = 0;
    for (const Triangle& t : mesh.triangles()) {
        const Vec3 a = mesh.vertices()[t[0]] - x, b = mesh.vertices()[t[1]] - x,
                   c = mesh.vertices()[t[2]] - x;
        const double la = a.norm(), lb = b.norm(), lc = c.norm();
        const double num = a.dot(b.cross(c));
        const double den = la * lb * lc + a.dot(b) * lc + b.dot(c) * la + c.dot(a) * lb;
        total += 2 * std::atan2(num, den);
    }
    return total / (4 * std::numbers::pi);
}

TEST(ContactRig, MeshesAreClosedAndOutward) {
    for (const ContactMesh& m : {box(), diamond()}) {
        EXPECT_NEAR(windingNumber(m, Vec3(0.1, -0.2, 0.3)), 1.0, 1e-12);
        EXPECT_NEAR(windingNumber(m, Vec3(3, 0.5, -2)), 0.0, 1e-12);
        for (Index t = 0; t < static_cast<Index>(m.triangles().size()); ++t) {
            const Vec3 centre =
                (m.vertices()[m.triangles()[t][0]] + m.vertices()[m.triangles()[t][1]] +
                 m.vertices()[m.triangles()[t][2]]) /
                3;
            EXPECT_GT(m.faceNormal(t).dot(centre), 0) << "triangle " << t << " winds inwards";
        }
    }
}

void bounce(const ContactMesh& mesh, double diameter, std::uint64_t seed) {
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> unit(0, 1), sym(-1, 1);
    auto direction = [&] {
        Vec3 d;
        do d = Vec3(sym(rng), sym(rng), sym(rng));
        while (d.squaredNorm() > 1 || d.squaredNorm() < 1e-4);
        return Vec3(d.normalized());
    };
    StaticResponseSettings settings;
    Vec3 x(0.05, -0.1, 0.15);
    Vec3 v = direction();
    const double speed = 1;
    long escapes = 0, impacts = 0, stops = 0;
    const long steps = 1000000;
    for (long s = 0; s < steps; ++s) {
        // A step of up to one crossing of the shape.
        const double dt = diameter / speed * unit(rng);
        const ParticleMotion m = moveParticleAmongStaticTriangles(mesh, {}, x, v, dt, settings);
        x = m.position;
        v = m.velocity;
        impacts += m.impacts;
        stops += m.stopped;
        if (windingNumber(mesh, x) < 0.5) {
            if (++escapes <= 3) ADD_FAILURE() << "escaped at step " << s << ": " << x.transpose();
            x = Vec3(0.05, -0.1, 0.15);  // put it back, to count further escapes
        }
        // Reflection keeps the speed (frictionless, elastic).
        ASSERT_NEAR(v.norm(), speed, 1e-9) << "step " << s;
        // A new direction now and then, so that the particle sees every part of the shape.
        if (s % 1000 == 999) v = speed * direction();
    }
    std::printf("%ld steps, %ld impacts, %ld steps stopped at max impacts, %ld escapes\n", steps,
                impacts, stops, escapes);
    EXPECT_EQ(escapes, 0);
    EXPECT_GT(impacts, steps / 4);  // the steps are long: it bounces all the time
}

TEST(ContactRig, ParticleNeverEscapesTheBox) { bounce(box(), 2 * std::sqrt(3.0), 64); }

TEST(ContactRig, ParticleNeverEscapesTheDiamond) { bounce(diamond(), 2, 65); }

// Aimed exactly at an edge between two faces of the box (from the centre towards the
// middle of an edge): the mean normal of the two faces sends it straight back.
TEST(ContactRig, ParticleAimedAtAnEdgeComesStraightBack) {
    const ContactMesh mesh = box();
    StaticResponseSettings settings;
    const Vec3 v(1, 1, 0);
    const ParticleMotion m =
        moveParticleAmongStaticTriangles(mesh, {}, Vec3::Zero(), v, 1.5, settings);
    EXPECT_EQ(m.impacts, 1);
    EXPECT_NEAR((m.velocity + v).norm(), 0, 1e-9) << m.velocity.transpose();
    // Hit at t = 1 (the edge at (1, 1, 0)), then half a second back towards the centre.
    EXPECT_NEAR((m.position - Vec3(0.5, 0.5, 0)).norm(), 0, 1e-5) << m.position.transpose();
    EXPECT_GT(windingNumber(mesh, m.position), 0.5);
}

// Aimed at a corner of the box, shared by three faces (and five or six triangles, as
// the diagonals fall), and at the top vertex of the diamond, shared by four triangles.
TEST(ContactRig, ParticleAimedAtAVertexComesStraightBack) {
    StaticResponseSettings settings;
    {
        const ContactMesh mesh = box();
        const Vec3 v(1, 1, 1);
        const ParticleMotion m =
            moveParticleAmongStaticTriangles(mesh, {}, Vec3::Zero(), v, 1.5, settings);
        EXPECT_EQ(m.impacts, 1);
        EXPECT_NEAR((m.velocity + v).norm(), 0, 1e-9) << m.velocity.transpose();
        EXPECT_NEAR((m.position - Vec3(0.5, 0.5, 0.5)).norm(), 0, 1e-5);
    }
    {
        const ContactMesh mesh = diamond();
        const Vec3 v(0, 0, 2);
        const ParticleMotion m =
            moveParticleAmongStaticTriangles(mesh, {}, Vec3(0, 0, -0.5), v, 1, settings);
        EXPECT_EQ(m.impacts, 1);
        EXPECT_NEAR((m.velocity + v).norm(), 0, 1e-9) << m.velocity.transpose();
        EXPECT_NEAR((m.position - Vec3(0, 0, 0.5)).norm(), 0, 1e-5) << m.position.transpose();
        EXPECT_GT(windingNumber(mesh, m.position), 0.5);
    }
}

// The contact normal by itself: face, edge (two triangles) and vertex (angle weights).
TEST(ContactNormal, AveragesTheTrianglesAtTheFeature) {
    const ContactMesh mesh = box();
    // Find a triangle of the +x face and its barycentric coordinates at a point.
    for (Index t = 0; t < static_cast<Index>(mesh.triangles().size()); ++t) {
        if (mesh.faceNormal(t).x() < 0.5) continue;
        const Triangle& tri = mesh.triangles()[t];
        const Vec3 a = mesh.vertices()[tri[0]], b = mesh.vertices()[tri[1]],
                   c = mesh.vertices()[tri[2]];
        EXPECT_NEAR((mesh.contactNormal(t, 0.3, 0.3, 0.4, 1e-6) - Vec3(1, 0, 0)).norm(), 0, 1e-12);
        for (int k = 0; k < 3; ++k) {
            const Vec3 corner = k == 0 ? a : (k == 1 ? b : c);
            const Real w[3] = {k == 0 ? 1.0 : 0.0, k == 1 ? 1.0 : 0.0, k == 2 ? 1.0 : 0.0};
            EXPECT_NEAR(
                (mesh.contactNormal(t, w[0], w[1], w[2], 1e-6) - corner / std::sqrt(3.0)).norm(), 0,
                1e-12);
            // The middle of the edge opposite corner k: on the cube's edge when both its
            // ends are there (normal between two faces), or the face's diagonal.
            const Vec3 p = k == 0 ? b : (k == 1 ? c : a), q = k == 0 ? c : (k == 1 ? a : b);
            const Vec3 mid = (p + q) / 2;
            Real e[3] = {0.5, 0.5, 0.5};
            e[k] = 0;
            const Vec3 expect =
                mid.cwiseAbs().minCoeff() == 0 ? Vec3(mid.normalized()) : Vec3(1, 0, 0);
            EXPECT_NEAR((mesh.contactNormal(t, e[0], e[1], e[2], 1e-6) - expect).norm(), 0, 1e-12)
                << "triangle " << t << " edge " << k;
        }
    }
}

}  // namespace
}  // namespace tomato::contact
