// Surface maps in the World (scene/surface_maps.h, docs/contact.md "Maps"; thesis sec. 6.4,
// fig. 6.7): the strainer scene lets water through its holes only (and a mapped grid cloth
// too, by its grid coordinates), and every particle that crossed the sheet did so over a hole
// (checked here from the positions, frame by frame, independently of the leak check, which must
// count none); the letters scene holds water on its high-friction letters only; a mapped mesh
// without UVs and a map that is no PNG are input errors naming the file.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>

#include "contact/point_triangle.h"
#include "core/error.h"
#include "scene/scene_parser.h"
#include "scene/world.h"

namespace tomato {
namespace {

const std::string kRoot = TOMATO_SOURCE_DIR;

// The map coordinate of the point of obstacle o's triangles closest to p.
contact::TexCoord texCoordOn(const Obstacle& o, const Vec3& p) {
    Real best = 1e300;
    contact::TexCoord st{0, 0};
    const auto corners = contact::fileTexCoords(o.corner_uvs);
    for (std::size_t k = 0; k < o.triangles.size(); ++k) {
        const auto& t = o.triangles[k];
        const contact::TrianglePoint q = contact::closestPointOnTriangle(
            p, o.vertices[t[0]], o.vertices[t[1]], o.vertices[t[2]]);
        const Real d = (q.point - p).squaredNorm();
        if (d < best) best = d, st = contact::texCoordAt(corners[k], q.u, q.v, q.w);
    }
    return st;
}

TEST(SceneMaps, TheStrainerLetsWaterThroughItsHolesOnly) {
    SceneDesc scene = parseSceneFile(kRoot + "/scenes/strainer.tomato");
    scene.fps = 240;  // short frames: a particle moves about a centimetre in one
    scene.duration = 0.5;
    scene.fluids.front().settings.reorder_interval = 0;  // particle i stays particle i
    World w(scene);
    const Obstacle* sheet = nullptr;
    for (const Obstacle& o : w.obstacles())
        if (o.name == "strainer") sheet = &o;
    ASSERT_NE(sheet, nullptr);
    ASSERT_TRUE(sheet->map);
    const Real y_sheet = sheet->vertices[0].y();
    const fluid::Fluid& water = *w.fluids().front().fluid;
    Vec3Array before = water.positions();
    long long crossed = 0, leaks = 0;
    const int frames = int(std::lround(scene.duration * scene.fps));
    for (int f = 0; f < frames; ++f) {
        const FrameRecord r = w.advanceFrame();
        ASSERT_TRUE(r.leaks.has_value());
        leaks += *r.leaks;
        const Vec3Array& now = water.positions();
        for (std::size_t i = 0; i < now.size(); ++i) {
            if (!(before[i].y() > y_sheet && now[i].y() <= y_sheet)) continue;
            ++crossed;
            // Where the frame's straight path meets the sheet's plane, give or take what
            // it moved sideways in the frame (in map units: the sheet is 0.6 m wide).
            const Real a = (before[i].y() - y_sheet) / (before[i].y() - now[i].y());
            const Vec3 at = before[i] + a * (now[i] - before[i]);
            const Real sideways = Vec3(now[i] - before[i]).cwiseProduct(Vec3(1, 0, 1)).norm();
            const Real tolerance = sideways / 0.6 + 1.0 / 64;
            EXPECT_TRUE(sheet->map->isHoleNear(texCoordOn(*sheet, at), tolerance))
                << "particle " << i << " crossed at " << at.transpose() << " in frame " << f + 1;
        }
        before = now;
    }
    EXPECT_EQ(leaks, 0);
    long long below = 0, above = 0;
    for (const Vec3& p : water.positions()) (p.y() < y_sheet ? below : above) += 1;
    EXPECT_EQ(crossed, below);  // none came back up
    // Both: the holes let water through, the solid texels hold the rest.
    EXPECT_GT(below, water.particleCount() / 10) << below << " of " << water.particleCount();
    EXPECT_GT(above, water.particleCount() / 10) << above << " of " << water.particleCount();
}

TEST(SceneMaps, TheLettersHoldWaterWhereTheyAreDrawnOnly) {
    SceneDesc scene = parseSceneFile(kRoot + "/scenes/letters.tomato");
    scene.duration = 1.0;
    World w(scene);
    const int frames = int(std::lround(scene.duration * scene.fps));
    for (int f = 0; f < frames; ++f) w.advanceFrame();
    const Obstacle* slope = nullptr;
    for (const Obstacle& o : w.obstacles())
        if (o.name == "slope") slope = &o;
    ASSERT_NE(slope, nullptr);
    // Particles held on the slope (within 3 cm of it, slower than 0.2 m/s) sit on letter
    // texels (blue > 0), give or take one font texel; most of the water has run off.
    const fluid::Fluid& water = *w.fluids().front().fluid;
    long long on_slope = 0, on_letters = 0;
    for (Index i = 0; i < water.particleCount(); ++i) {
        const Vec3& p = water.positions()[std::size_t(i)];
        if (water.velocities()[std::size_t(i)].norm() > 0.2) continue;
        Real d = 1e300;
        for (const auto& t : slope->triangles)
            d = std::min(
                d, std::sqrt(contact::squaredDistanceToTriangle(
                       p, slope->vertices[t[0]], slope->vertices[t[1]], slope->vertices[t[2]])));
        if (d > 0.03) continue;
        ++on_slope;
        const contact::TexCoord st = texCoordOn(*slope, p);
        bool near_letter = false;
        for (int dy = -3; dy <= 3 && !near_letter; ++dy)
            for (int dx = -3; dx <= 3 && !near_letter; ++dx)
                near_letter = slope->map
                                  ->sample({st[0] + dx / Real(slope->map->width()),
                                            st[1] + dy / Real(slope->map->height())})
                                  .tangential_scale > 0.5;
        on_letters += near_letter;
    }
    EXPECT_GT(on_slope, 100);
    EXPECT_LT(on_slope, water.particleCount() / 2);
    EXPECT_GT(on_letters, on_slope * 9 / 10) << on_letters << " of " << on_slope;
}

TEST(SceneMaps, AClothsMapLetsWaterThroughItsHolesOnly) {
    // A pinned 0.4 m grid cloth with the strainer's map laid by its grid coordinates
    // (i / (NX - 1), j / (NY - 1)): hole centres at x, z = +-0.05, +-0.15 (radius 3 cm),
    // solid at the centre. One small block of water falls over the hole at (0.05, 0.05),
    // one over the solid centre.
    const std::string map = kRoot + "/scenes/maps/strainer.png";
    World w(parseSceneString(
        "scene \"sieve\" {\n  duration 0.2 fps 30 gravity 0 -9.81 0\n"
        "  cloth \"sieve\" { grid 17 17 size 0.4 0.4 center 0 0.5 0 mass 0.2 stretch 2000 "
        "shear 200 bend 20 damping projected 0.05 pin corners integrator symplectic_euler dt "
        "0.0002 maps \"" +
        map +
        "\" }\n"
        "  fluid \"hole\" { block min 0.04 0.55 0.04 max 0.06 0.57 0.06 spacing 0.01 "
        "solver dfsph radius 0.02 cfl 0.3 dt 0.004 }\n"
        "  fluid \"solid\" { block min -0.01 0.55 -0.01 max 0.01 0.57 0.01 spacing 0.01 "
        "solver dfsph radius 0.02 cfl 0.3 dt 0.004 }\n}\n"));
    ASSERT_NE(w.contactStage(), nullptr);
    ASSERT_NE(w.contactStage()->clothSurface(0), nullptr);
    long long leaks = 0;
    for (int f = 0; f < 6; ++f) leaks += *w.advanceFrame().leaks;
    EXPECT_EQ(leaks, 0);
    Real cloth_low = 1e300;
    for (const Vec3& x : w.cloths().front().cloth().positions())
        cloth_low = std::min(cloth_low, x.y());
    for (const auto& f : w.fluids()) {
        SCOPED_TRACE(f.name);
        ASSERT_GT(f.fluid->particleCount(), 0);
        for (const Vec3& p : f.fluid->positions()) {
            if (f.name == "hole") {
                EXPECT_LT(p.y(), cloth_low) << p.transpose();  // fell through
            } else {
                EXPECT_GT(p.y(), 0.45) << p.transpose();  // held on the cloth
            }
        }
    }
}

void expectInputError(const std::string& text, const std::string& part) {
    try {
        World w(parseSceneString(text));
        ADD_FAILURE() << "no error for\n" << text;
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
    }
}

TEST(SceneMaps, AMappedMeshWithoutUvsOrAMapThatIsNoPngIsAnInputError) {
    const std::string quad = kRoot + "/tests/data/scenes/meshes/quad.obj";  // no UVs
    const std::string png = kRoot + "/scenes/maps/strainer.png";
    expectInputError(
        "scene \"u\" { obstacle \"o\" { mesh \"" + quad + "\" maps \"" + png + "\" } }",
        "quad.obj' has no texture coordinates");
    expectInputError("scene \"u\" { cloth \"c\" { mesh \"" + quad + "\" maps \"" + png + "\" } }",
                     "quad.obj' has no texture coordinates");
    const std::string text = ::testing::TempDir() + "/tomato_not_a_map.png";
    std::ofstream(text) << "text\n";
    const std::string sheet = kRoot + "/scenes/meshes/strainer_sheet.obj";
    expectInputError(
        "scene \"u\" { obstacle \"o\" { mesh \"" + sheet + "\" maps \"" + text + "\" } }",
        "tomato_not_a_map.png' is not a PNG");
    expectInputError("scene \"u\" { cloth \"c\" { grid 4 4 maps \"" + text + "\" } }",
                     "tomato_not_a_map.png' is not a PNG");
    std::remove(text.c_str());
}

}  // namespace
}  // namespace tomato
