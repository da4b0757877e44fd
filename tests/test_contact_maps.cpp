// Surface maps (contact/surface_map.h, mapped_surface.h, mapped_ccd.h; thesis sec. 6.4,
// fig. 6.6, 6.7): bilinear sampling between texel centres, holes decided per texel, the
// precomputed normal map of a known height field against its analytic normal, texture
// coordinates from barycentric weights, reading PNG files (errors name the file); and the
// particle response on a mapped obstacle: holes let particles through (and the leak check
// does not count them), friction texels scale the Coulomb cone (the tangential speed
// against the analytic v0 - f_t mu g t), green scales the restitution, the height lifts
// the surface a particle rests on, and a neutral map changes no bit.
#include <gtest/gtest.h>
#include <png.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <memory>
#include <string>

#include "contact/contact_solver.h"
#include "contact/leak_check.h"
#include "contact/mapped_surface.h"
#include "contact/surface_map.h"
#include "core/error.h"

namespace tomato::contact {
namespace {

std::vector<std::uint8_t> uniform(int w, int h, std::uint8_t r, std::uint8_t g, std::uint8_t b) {
    std::vector<std::uint8_t> px(std::size_t(w * h) * 3);
    for (std::size_t i = 0; i < px.size(); i += 3) px[i] = r, px[i + 1] = g, px[i + 2] = b;
    return px;
}

// Texels from a function of (column, row) -> {r, g, b}.
template <class F>
std::vector<std::uint8_t> texels(int w, int h, F&& rgb) {
    std::vector<std::uint8_t> px(std::size_t(w * h) * 3);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const std::array<std::uint8_t, 3> c = rgb(x, y);
            for (int k = 0; k < 3; ++k)
                px[(std::size_t(y * w + x)) * 3 + std::size_t(k)] = c[std::size_t(k)];
        }
    return px;
}

TEST(SurfaceMap, BilinearBetweenTexelCentres) {
    // 2 x 1 texels: red 0 and 255 at s = 0.25 and 0.75; height scale 0.02 m.
    SurfaceMap map(2, 1, {0, 10, 20, 255, 110, 220}, 0.02);
    EXPECT_NEAR(map.sample({0.25, 0.5}).height, 0, 1e-15);
    EXPECT_NEAR(map.sample({0.75, 0.5}).height, 0.02, 1e-15);
    EXPECT_NEAR(map.sample({0.5, 0.5}).height, 0.01, 1e-15);
    EXPECT_NEAR(map.sample({0.375, 0.1}).height, 0.005, 1e-15);
    // Clamped beyond the outer centres.
    EXPECT_NEAR(map.sample({0.0, 0.5}).height, 0, 1e-15);
    EXPECT_NEAR(map.sample({1.0, 0.5}).height, 0.02, 1e-15);
    const MapSample mid = map.sample({0.5, 0.9});
    EXPECT_NEAR(mid.normal_scale, 60.0 / 255, 1e-12);
    EXPECT_NEAR(mid.tangential_scale, 120.0 / 255, 1e-12);
    EXPECT_FALSE(mid.hole);
}

TEST(SurfaceMap, HolesArePerTexel) {
    // 4 x 4, one hole texel at column 2, row 1 (green 0).
    std::vector<std::uint8_t> px = uniform(4, 4, 0, 255, 255);
    px[(1 * 4 + 2) * 3 + 1] = 0;
    SurfaceMap map(4, 4, px, 0);
    int holes = 0;
    for (int y = 0; y < 40; ++y)
        for (int x = 0; x < 40; ++x) {
            const TexCoord st{(x + 0.5) / 40, (y + 0.5) / 40};
            const bool inside = st[0] > 0.5 && st[0] < 0.75 && st[1] > 0.25 && st[1] < 0.5;
            EXPECT_EQ(map.isHole(st), inside) << st[0] << " " << st[1];
            EXPECT_EQ(map.sample(st).hole, inside);
            holes += inside;
        }
    EXPECT_EQ(holes, 100);  // a sixteenth of the samples
    EXPECT_FALSE(map.isHole({0.49, 0.3}));
    EXPECT_TRUE(map.isHoleNear({0.49, 0.3}, 0.02));
    EXPECT_FALSE(map.isHoleNear({0.45, 0.3}, 0.02));
}

TEST(SurfaceMap, NormalMapOfARampIsTheAnalyticNormal) {
    // Red = column index on a 256-wide map: h(s) = scale (s W - 1/2) / 255 between the
    // outer centres, a ramp of slope scale W / 255 per unit of s.
    const int W = 256, H = 8;
    const Real scale = 0.05;
    SurfaceMap map(W, H,
                   texels(W, H,
                          [](int x, int) {
                              return std::array<std::uint8_t, 3>{std::uint8_t(x), 200, 200};
                          }),
                   scale);
    const Real slope = scale * W / 255;
    for (Real s : {0.0, 0.1, 0.37, 0.5, 0.93, 1.0}) {
        const MapSample m = map.sample({s, 0.4});
        EXPECT_NEAR(m.dh_ds, slope, 1e-12) << s;
        EXPECT_NEAR(m.dh_dt, 0, 1e-12) << s;
    }
    EXPECT_NEAR(map.maxHeight({0, 0}, {1, 1}), scale, 1e-15);
    EXPECT_NEAR(map.maxHeight({0, 0}, {0.1, 1}), scale * 26 / 255, 1e-15);  // texels 0..26

    // The map on a square of side L in the plane y = 0: s along x, t along z. The lifted
    // surface is y = h(x / L), whose upward normal is (-slope / L, 1, 0) normalised.
    const Real L = 2;
    const Vec3 a(0, 0, 0), b(0, 0, L), c(L, 0, 0);  // normal (b - a) x (c - a) = +y
    const std::array<TexCoord, 3> st{TexCoord{0, 0}, TexCoord{0, 1}, TexCoord{1, 0}};
    const MapSample m = map.sample({0.3, 0.3});
    const Vec3 up = mappedNormal(Vec3(0, 1, 0), a, b, c, st, m.dh_ds, m.dh_dt);
    const Vec3 expected = Vec3(-slope / L, 1, 0).normalized();
    EXPECT_NEAR((up - expected).norm(), 0, 1e-12);
    // From below, the surface is y = -h: its downward normal is (-slope / L, -1, 0).
    const Vec3 down = mappedNormal(Vec3(0, -1, 0), a, b, c, st, m.dh_ds, m.dh_dt);
    EXPECT_NEAR((down - Vec3(-slope / L, -1, 0).normalized()).norm(), 0, 1e-12);
    // A ramp along t on a triangle whose t runs along a tilted edge.
    const Vec3 a2(0, 0, 0), b2(0, 1, 1), c2(1, 0, 0);
    const Vec3 n2 = (b2 - a2).cross(c2 - a2).normalized();
    const Vec3 g = 0.3 * (b2 - a2) / (b2 - a2).squaredNorm();  // dh/dt = 0.3 along b2 - a2
    const Vec3 n2m = mappedNormal(n2, a2, b2, c2, st, 0, 0.3);
    EXPECT_NEAR((n2m - (n2 - g).normalized()).norm(), 0, 1e-12);
}

TEST(SurfaceMap, TextureCoordinateFromBarycentricWeights) {
    const std::array<TexCoord, 3> st{TexCoord{0.1, 0.2}, TexCoord{0.9, 0.2}, TexCoord{0.1, 0.8}};
    const TexCoord p = texCoordAt(st, 0.5, 0.25, 0.25);
    EXPECT_NEAR(p[0], 0.5 * 0.1 + 0.25 * 0.9 + 0.25 * 0.1, 1e-15);
    EXPECT_NEAR(p[1], 0.5 * 0.2 + 0.25 * 0.2 + 0.25 * 0.8, 1e-15);
}

void writePng(const std::string& path, int w, int h, const std::vector<std::uint8_t>& rgb) {
    png_image img{};
    img.version = PNG_IMAGE_VERSION;
    img.width = png_uint_32(w), img.height = png_uint_32(h);
    img.format = PNG_FORMAT_RGB;
    ASSERT_TRUE(png_image_write_to_file(&img, path.c_str(), 0, rgb.data(), 0, nullptr));
}

TEST(SurfaceMap, ReadsAPngAndNamesABadFile) {
    const std::string dir = ::testing::TempDir();
    const std::string good = dir + "/tomato_map_good.png";
    std::vector<std::uint8_t> px = uniform(3, 2, 0, 255, 255);
    px[(1 * 3 + 2) * 3 + 0] = 255;  // bottom-right texel: full height
    px[(0 * 3 + 0) * 3 + 1] = 0;    // top-left: a hole
    writePng(good, 3, 2, px);
    const SurfaceMap map = SurfaceMap::load(good, 0.01);
    EXPECT_EQ(map.width(), 3);
    EXPECT_EQ(map.height(), 2);
    EXPECT_TRUE(map.isHole({0.1, 0.1}));  // t = 0 is the top row
    EXPECT_FALSE(map.isHole({0.1, 0.9}));
    EXPECT_NEAR(map.sample({5.0 / 6, 0.75}).height, 0.01, 1e-15);

    const std::string text = dir + "/tomato_map_text.png";
    std::ofstream(text) << "not a png\n";
    for (const std::string& bad : {text, dir + "/tomato_map_missing.png"}) {
        try {
            SurfaceMap::load(bad, 0);
            ADD_FAILURE() << bad << " was read";
        } catch (const InputError& e) {
            EXPECT_NE(std::string(e.what()).find(bad), std::string::npos) << e.what();
        }
    }
    std::remove(good.c_str());
    std::remove(text.c_str());
}

// ---- the particle response on a mapped obstacle ------------------------------------------

// The unit square y = 0 (x, z in [0, 1]), two triangles facing +y, static, its map laid
// with s = x and t = z.
struct MappedFloor {
    Vec3Array x{Vec3(0, 0, 0), Vec3(0, 0, 1), Vec3(1, 0, 0), Vec3(1, 0, 1)};
    std::vector<std::array<Index, 3>> tris{{0, 1, 2}, {2, 1, 3}};
    std::unique_ptr<MappedSurface> surface;
    Real mu_s = 0, mu_d = 0;
    explicit MappedFloor(std::shared_ptr<const SurfaceMap> map) {
        const TexCoord p00{0, 0}, p01{0, 1}, p10{1, 0}, p11{1, 1};
        surface = std::make_unique<MappedSurface>(
            std::move(map), std::vector<std::array<TexCoord, 3>>{{p00, p01, p10}, {p10, p01, p11}});
    }
    Membrane membrane(bool mapped = true) const {
        Membrane m;
        m.x_start = m.x_end = &x;
        m.triangles = &tris;
        m.static_friction = mu_s, m.dynamic_friction = mu_d;
        if (mapped) m.surface = surface.get();
        return m;
    }
};

std::shared_ptr<const SurfaceMap> mapOf(int w, int h, std::vector<std::uint8_t> px, Real height) {
    return std::make_shared<const SurfaceMap>(w, h, std::move(px), height);
}

const std::vector<spatial::CandidatePair> kBoth{{0, 0}, {0, 1}};

// One particle under gravity for `seconds` in steps of h; returns its final position and
// velocity. Every step: v += g h, predicted x = x + v h, the contact response, commit.
void fall(ContactSolver& solver, Vec3& x, Vec3& v, Real seconds, Real h = 1e-3) {
    const int steps = int(std::lround(seconds / h));
    for (int k = 0; k < steps; ++k) {
        v += h * Vec3(0, -9.81, 0);
        Vec3Array x0{x}, x1{x + h * v}, vel{v};
        ParticlePaths p{&x0, &x1, &vel, 0.01};
        solver.resolve(p, kBoth, h);
        x = x1[0], v = vel[0];
    }
}

TEST(MappedContact, HolePixelsLetParticlesThroughAndAreNoLeak) {
    // 4 x 4 texels, texel (column 1, row 2) a hole: x in (0.25, 0.5), z in (0.5, 0.75).
    std::vector<std::uint8_t> px = uniform(4, 4, 0, 255, 255);
    px[(2 * 4 + 1) * 3 + 1] = 0;
    MappedFloor floor(mapOf(4, 4, px, 0));
    ContactSolver solver;
    solver.setMembranes({floor.membrane()});
    LeakCheck leaks;
    const Real h = 0.01;
    for (const Vec3& start : {Vec3(0.375, 0.05, 0.625), Vec3(0.3, 0.05, 0.55), Vec3(0.7, 0.05, 0.3),
                              Vec3(0.375, 0.05, 0.4)}) {
        SCOPED_TRACE(start.transpose());
        const bool in_hole =
            start.x() > 0.25 && start.x() < 0.5 && start.z() > 0.5 && start.z() < 0.75;
        const Vec3 v0(0, -10, 0);
        Vec3Array x0{start}, x1{start + h * v0}, v{v0};
        ParticlePaths p{&x0, &x1, &v, 0.01};
        EXPECT_EQ(solver.resolve(p, kBoth, h), in_hole ? 0 : 1);
        if (in_hole) {
            EXPECT_EQ(x1[0], start + h * v0);  // through, untouched
            EXPECT_LT(x1[0].y(), 0);
        } else {
            EXPECT_GT(x1[0].y(), 0);
        }
        EXPECT_EQ(leaks.count(x0, x1, {floor.membrane()}), 0);
        // The leak check is not blind: the same path through solid texels is a leak.
        Vec3Array straight{start + h * v0};
        EXPECT_EQ(leaks.count(x0, straight, {floor.membrane()}), in_hole ? 0 : 1);
    }
}

TEST(MappedContact, FrictionPixelsScaleTheCoulombCone) {
    // A particle sliding at 1 m/s on the floor with friction 0.3: after t it has lost
    // f_t mu g t of its speed (Coulomb, the normal impulse totals m g t), where f_t is
    // the map's blue / 255; blue 0 is frictionless.
    const Real mu = 0.3, t = 0.2;
    for (int blue : {0, 128, 255}) {
        SCOPED_TRACE(blue);
        MappedFloor floor(mapOf(2, 2, uniform(2, 2, 0, 255, std::uint8_t(blue)), 0));
        floor.mu_s = floor.mu_d = mu;
        ContactSolver solver;
        solver.setMembranes({floor.membrane()});
        Vec3 x(0.1, 1e-5, 0.5), v(1, 0, 0);
        fall(solver, x, v, t);
        const Real expected = 1 - Real(blue) / 255 * mu * 9.81 * t;
        EXPECT_NEAR(v.x(), expected, 0.01);
        if (blue == 0) {
            EXPECT_EQ(v.x(), 1);
        }
        EXPECT_GT(x.y(), 0);
    }
}

TEST(MappedContact, GreenScalesTheRestitution) {
    for (int green : {255, 128, 1}) {
        SCOPED_TRACE(green);
        MappedFloor floor(mapOf(2, 2, uniform(2, 2, 0, std::uint8_t(green), 255), 0));
        ContactSettings s;
        s.restitution = 1;
        ContactSolver solver(s);
        solver.setMembranes({floor.membrane()});
        const Real h = 0.01;
        Vec3Array x0{Vec3(0.4, 0.01, 0.3)}, x1{Vec3(0.4, -0.01, 0.3)}, v{Vec3(0, -2, 0)};
        ParticlePaths p{&x0, &x1, &v, 0.01};
        ASSERT_EQ(solver.resolve(p, kBoth, h), 1);
        EXPECT_NEAR(v[0].y(), 2 * Real(green) / 255, 1e-12);
    }
}

TEST(MappedContact, TheHeightLiftsTheSurfaceAParticleRestsOn) {
    // Left half of the map (x < 0.5) red 0, right half red 204: 0.8 of 0.025 m = 0.02 m.
    const std::vector<std::uint8_t> px = texels(8, 8, [](int x, int) {
        return std::array<std::uint8_t, 3>{std::uint8_t(x < 4 ? 0 : 204), 255, 255};
    });
    MappedFloor floor(mapOf(8, 8, px, 0.025));
    ContactSettings settings;
    const Real offset = settings.offset;
    for (const auto& [x_start, height] : {std::pair{0.1, 0.0}, std::pair{0.9, 0.02}}) {
        SCOPED_TRACE(x_start);
        ContactSolver solver(settings);
        solver.setMembranes({floor.membrane()});
        Vec3 x(x_start, 0.1, 0.5), v(0, 0, 0);
        fall(solver, x, v, 0.5);
        // At rest on the lifted surface: within the offset kept and one step's fall.
        EXPECT_GE(x.y(), height);
        EXPECT_LE(x.y(), height + offset + 9.81 * 1e-6 + 1e-9);
        EXPECT_LT(std::abs(v.y()), 0.05);
        EXPECT_NEAR(x.x(), x_start, 1e-12);  // flat on either half: no sideways push
    }
    // Between the halves the height ramps over one texel (the bilinear step): a particle
    // resting there rests on the ramp, at the height the map gives under it.
    ContactSolver solver(settings);
    solver.setMembranes({floor.membrane()});
    MappedFloor sticky(mapOf(8, 8, px, 0.025));
    sticky.mu_s = sticky.mu_d = 10;  // held in place on the ramp
    solver.setMembranes({sticky.membrane()});
    Vec3 x(0.5, 0.1, 0.5), v(0, 0, 0);
    fall(solver, x, v, 0.5);
    const Real under = sticky.surface->map().sample({x.x(), x.z()}).height;
    EXPECT_GT(under, 0.001);
    EXPECT_LT(under, 0.019);
    EXPECT_GE(x.y(), under - 1e-6);
    EXPECT_LE(x.y(), under + 2 * offset + 1e-4);
}

TEST(MappedContact, ANeutralMapChangesNoBit) {
    // (0, 255, 255) everywhere: no height, the surface's own restitution and friction.
    MappedFloor floor(mapOf(3, 3, uniform(3, 3, 0, 255, 255), 0.05));
    floor.mu_s = 0.4, floor.mu_d = 0.2;
    ContactSettings s;
    s.restitution = 0.3;
    ContactSolver mapped(s), plain(s);
    mapped.setMembranes({floor.membrane(true)});
    plain.setMembranes({floor.membrane(false)});
    for (int k = 0; k < 20; ++k) {
        const Vec3 a(0.05 + 0.045 * k, 0.02, 0.9 - 0.04 * k), vel(0.3 - 0.03 * k, -3, 0.1 * k);
        Vec3Array x0{a}, x1a{a + 0.01 * vel}, x1b = x1a, va{vel}, vb{vel};
        ParticlePaths pa{&x0, &x1a, &va, 0.01}, pb{&x0, &x1b, &vb, 0.01};
        EXPECT_EQ(mapped.resolve(pa, kBoth, 0.01), plain.resolve(pb, kBoth, 0.01));
        EXPECT_EQ(x1a[0], x1b[0]);
        EXPECT_EQ(va[0], vb[0]);
    }
}

}  // namespace
}  // namespace tomato::contact
