// Surface maps on cloth vertices (docs/contact.md "Maps"; thesis sec. 6.4): a cloth dropped
// on a mapped mesh plane falls through its hole texels and rests on its solid ones; the blue
// channel scales the friction so that a sheet on a slope sticks on a high one and slides on
// a low one as Coulomb predicts; the red channel lifts the resting cloth by the encoded
// height; and a mapped cloth's fluid boundary samples leave its holes empty.
#include <gtest/gtest.h>
#include <png.h>

#include <cmath>
#include <fstream>
#include <memory>
#include <sstream>

#include "contact/mapped_surface.h"
#include "scene/membrane_samples.h"
#include "scene/scene_parser.h"
#include "scene/world.h"

namespace tomato {
namespace {

// Per test: ctest runs the tests of this file in parallel processes, which must not
// rewrite each other's files.
std::string tempPath(const std::string& name) {
    const testing::TestInfo* test = testing::UnitTest::GetInstance()->current_test_info();
    return testing::TempDir() + "/" + (test ? std::string(test->name()) + "_" : "") + name;
}

// A 2 m square at y = 0 facing +y, two triangles, its UVs (x + 1, z + 1) / 2: on the map
// s = (x + 1) / 2 (a file's v is flipped to t = 1 - v).
std::string writeFloor() {
    const std::string path = tempPath("tomato_cloth_maps_floor.obj");
    std::ofstream(path) << "v -1 0 -1\nv -1 0 1\nv 1 0 -1\nv 1 0 1\n"
                           "vt 0 0\nvt 0 1\nvt 1 0\nvt 1 1\n"
                           "f 1/1 2/2 3/3\nf 3/3 2/2 4/4\n";
    return path;
}

// A w x 1 map, texel x coloured rgb(x).
template <class F>
std::string writeMap(const std::string& name, int w, F rgb) {
    std::vector<std::uint8_t> px;
    for (int x = 0; x < w; ++x)
        for (std::uint8_t c : rgb(x)) px.push_back(c);
    const std::string path = tempPath(name);
    png_image img{};
    img.version = PNG_IMAGE_VERSION;
    img.width = png_uint_32(w), img.height = 1;
    img.format = PNG_FORMAT_RGB;
    EXPECT_TRUE(png_image_write_to_file(&img, path.c_str(), 0, px.data(), 0, nullptr));
    return path;
}

using Rgb = std::array<std::uint8_t, 3>;

// A 9 x 9 cloth, 0.4 m wide, centred at (0, y0, 0), over the floor with `maps`.
std::string scene(Real y0, Real seconds, const std::string& map, Real height, Real friction,
                  const Vec3& gravity = Vec3(0, -9.81, 0)) {
    std::ostringstream s;
    s.precision(17);
    s << "scene \"maps\" {\n  duration " << seconds << " fps 20 gravity " << gravity.x() << " "
      << gravity.y() << " " << gravity.z() << "\n"
      << "  cloth \"c\" { grid 9 9 size 0.4 0.4 center 0 " << y0
      << " 0 mass 0.05 stretch 300 shear 30 bend 1 damping projected 0.05 thickness 0.002 "
         "integrator symplectic_euler dt 0.0005 }\n"
      << "  obstacle \"floor\" { mesh \"" << writeFloor() << "\" maps \"" << map << "\" height "
      << height << " friction " << friction << " " << friction << " }\n}\n";
    return s.str();
}

TEST(ClothMaps, VerticesFallThroughHoleTexelsAndRestOnSolidOnes) {
    // Texels 0-3 (s < 0.5, x < 0) are holes, 4-7 solid.
    const std::string map = writeMap("tomato_cloth_maps_hole.png", 8, [](int x) {
        return x < 4 ? Rgb{0, 0, 255} : Rgb{0, 255, 255};
    });
    World w(parseSceneString(scene(0.05, 0.3, map, 0, 0.8)));
    ASSERT_NE(w.clothContactStage(), nullptr);
    const Vec3Array start = w.cloths()[0].cloth().positions();
    long long contacts = 0;
    for (int f = 0; f < 6; ++f) {
        contacts += *w.advanceFrame().cloths[0].contacts;
        const Vec3Array& x = w.cloths()[0].cloth().positions();
        for (std::size_t i = 0; i < x.size(); ++i)
            if (start[i].x() > 0.1 && x[i].x() > 0.02) {  // over the solid half
                ASSERT_GT(x[i].y(), 0) << "frame " << f << " vertex " << i;
            }
    }
    EXPECT_GT(contacts, 0);
    // What started over the hole fell through (and hangs from the solid half's edge);
    // what started over the solid half is on or above it, its far edge lying flat.
    int through = 0, held = 0;
    const Vec3Array& x = w.cloths()[0].cloth().positions();
    for (std::size_t i = 0; i < x.size(); ++i) {
        if (start[i].x() < -0.075) {
            EXPECT_LT(x[i].y(), -0.01) << "vertex " << i << " over the hole";
            ++through;
        }
        if (start[i].x() > 0.075) {
            EXPECT_GE(x[i].y(), 0.002 - 1e-6) << "vertex " << i;
        }
        if (start[i].x() > 0.175) {
            EXPECT_NEAR(x[i].y(), 0.002, 2e-3) << "vertex " << i << " on the solid half";
            ++held;
        }
    }
    EXPECT_EQ(through, 27);
    EXPECT_EQ(held, 9);
}

// The mean x of the cloth after `seconds` lying on the floor under gravity tilted by
// `angle`, the floor's friction 0.8 scaled by the map's blue `blue`.
Real slide(Real angle, std::uint8_t blue, Real seconds) {
    const std::string map =
        writeMap("tomato_cloth_maps_blue" + std::to_string(blue) + ".png", 4, [&](int) {
            return Rgb{0, 255, blue};
        });
    const Real g = 9.81;
    World w(parseSceneString(
        scene(0.002, seconds, map, 0, 0.8, Vec3(g * std::sin(angle), -g * std::cos(angle), 0))));
    for (int f = 0; f < int(std::lround(seconds * 20)); ++f) w.advanceFrame();
    Real mean = 0;
    for (const Vec3& x : w.cloths()[0].cloth().positions()) {
        EXPECT_NEAR(x.y(), 0.002, 1e-6);
        mean += x.x();
    }
    return mean / Real(w.cloths()[0].cloth().vertexCount());
}

TEST(ClothMaps, BlueScalesTheFrictionAsCoulombPredicts) {
    const Real angle = std::atan(0.5), t = 0.5, g = 9.81;
    // Blue 255: mu 0.8 > tan(angle), it sticks.
    EXPECT_LT(std::abs(slide(angle, 255, t)), 1e-9);
    // Blue 64: mu 0.8 * 64 / 255 = 0.2 < tan(angle), it slides with g (sin - mu cos).
    const Real mu = 0.8 * 64 / 255;
    const Real expected = 0.5 * g * (std::sin(angle) - mu * std::cos(angle)) * t * t;
    EXPECT_NEAR(slide(angle, 64, t), expected, 0.02 * expected);
}

TEST(ClothMaps, RedLiftsTheRestingClothByTheEncodedHeight) {
    // Red 128 with `height 0.02`: 0.02 * 128 / 255 m above the floor, plus the thickness.
    const std::string map = writeMap("tomato_cloth_maps_red.png", 4, [](int) {
        return Rgb{128, 255, 255};
    });
    World w(parseSceneString(scene(0.03, 0.4, map, 0.02, 0.8)));
    for (int f = 0; f < 8; ++f) w.advanceFrame();
    const Real expected = 0.002 + 0.02 * 128.0 / 255.0;
    for (const Vec3& x : w.cloths()[0].cloth().positions()) EXPECT_NEAR(x.y(), expected, 2e-4);
}

TEST(ClothMaps, AMappedClothsFluidSamplesLeaveItsHolesEmpty) {
    // A unit grid cloth of 2 x 2 vertices (s = x, t = z on the map); the map's left texel
    // (s < 0.5) is a hole.
    const Vec3Array x = {{0, 0, 0}, {1, 0, 0}, {0, 0, 1}, {1, 0, 1}};
    const std::vector<std::array<Index, 3>> tris = {{0, 1, 3}, {0, 3, 2}};
    auto map = std::make_shared<const contact::SurfaceMap>(
        2, 1, std::vector<std::uint8_t>{0, 0, 255, 0, 255, 255}, 0);
    const contact::MappedSurface surface(map, contact::gridTexCoords(tris, 2, 2));
    const MembraneSamples all(x, tris, 0.1), mapped(x, tris, 0.1, &surface);
    Vec3Array p;
    mapped.appendPositions(x, p);
    ASSERT_EQ(Index(p.size()), mapped.size());
    for (const Vec3& q : p) {
        EXPECT_FALSE(map->sample({q.x(), q.z()}).hole) << q.transpose();
        EXPECT_GE(q.x(), 0.45) << q.transpose();
    }
    // About half of them: the solid half's.
    EXPECT_GT(mapped.size(), all.size() * 4 / 10);
    EXPECT_LT(mapped.size(), all.size() * 6 / 10);
}

TEST(ClothMaps, TheWorldLaysAMappedClothsSamplesOffItsHoles) {
    // The strainer's map on a grid cloth: 16 round holes of radius 5 texels on 64 x 64,
    // 31 % of the cloth; the samples over them are left out.
    auto samples = [](bool mapped) {
        const std::string map = std::string(TOMATO_SOURCE_DIR) + "/scenes/maps/strainer.png";
        World w(parseSceneString(
            std::string("scene \"s\" {\n  duration 0.1 fps 30\n"
                        "  cloth \"sieve\" { grid 17 17 size 0.4 0.4 center 0 0.5 0 mass 0.2 "
                        "pin corners") +
            (mapped ? " maps \"" + map + "\"" : std::string()) +
            " }\n"
            "  fluid \"w\" { block min -0.01 0.55 -0.01 max 0.01 0.57 0.01 spacing 0.01 "
            "solver dfsph radius 0.02 dt 0.004 }\n}\n"));
        EXPECT_NE(w.contactStage(), nullptr);
        return w.contactStage() ? w.contactStage()->sampleCount(0) : Index(0);
    };
    const Index all = samples(false), mapped = samples(true);
    EXPECT_GT(all, 1000);
    EXPECT_LT(Real(mapped), 0.75 * Real(all));
    EXPECT_GT(Real(mapped), 0.6 * Real(all));
}

}  // namespace
}  // namespace tomato
