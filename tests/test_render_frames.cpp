// The off-screen renderer (src/render, docs/rendering.md): images that show the scene
// where its geometry projects, identical from run to run and between backends, the
// velocity colour mode (thesis fig. 4.4), the default view, and the error when no
// OpenGL backend is available. Small images and few frames: cheap on two cores.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <set>
#include <sstream>

#include "render/renderer.h"
#include "scene/scene_parser.h"
#include "scene/world.h"

using namespace tomato;
using namespace tomato::render;
using ::testing::HasSubstr;

namespace {

const std::string kRoot = TOMATO_SOURCE_DIR;
constexpr int kW = 160, kH = 120;

// The background is the colour of the corner pixel of a frame whose corner is empty.
bool isBackground(const Image& img, int x, int y, const std::uint8_t* bg) {
    const std::uint8_t* p = img.pixel(x, y);
    return p[0] == bg[0] && p[1] == bg[1] && p[2] == bg[2];
}

std::unique_ptr<World> handkerchief(int frames) {
    auto w = std::make_unique<World>(parseSceneFile(kRoot + "/scenes/handkerchief.tomato"));
    for (int f = 0; f < frames; ++f) w->advanceFrame();
    return w;
}

RenderSettings small(ClothColor c = ClothColor::Plain) {
    RenderSettings s;
    s.width = kW;
    s.height = kH;
    s.cloth_color = c;
    return s;
}

// TOMATO_TEST_IMAGES=folder keeps the images a test looked at, to view them.
void keep(const Image& img, const std::string& name) {
    if (const char* dir = std::getenv("TOMATO_TEST_IMAGES")) {
        const auto png = encodePng(img);
        std::ofstream(std::string(dir) + "/" + name + ".png", std::ios::binary)
            .write(reinterpret_cast<const char*>(png.data()),
                   static_cast<std::streamsize>(png.size()));
    }
}

int covered(const Image& img) {
    const std::uint8_t* bg = img.pixel(0, 0);
    int n = 0;
    for (int y = 0; y < img.height; ++y)
        for (int x = 0; x < img.width; ++x) n += !isBackground(img, x, y, bg);
    return n;
}

}  // namespace

TEST(RenderFrames, HandkerchiefOffScreenIsNotBlank) {
    auto w = handkerchief(3);
    Renderer fresh;  // a view of its own: the shared renderer remembers bounds
    const Image img = fresh.render(*w, small());
    ASSERT_EQ(img.width, kW);
    ASSERT_EQ(img.height, kH);
    ASSERT_EQ(img.rgb.size(), std::size_t(kW * kH * 3));
    const int n = covered(img);
    EXPECT_GT(n, kW * kH / 20) << "the cloth covers almost nothing";
    EXPECT_LT(n, kW * kH * 9 / 10)
        << "the cloth fills the frame: the default view does not frame it";
    EXPECT_FALSE(fresh.rendererName().empty());
}

TEST(RenderFrames, ClothCoversThePixelsItsVerticesProjectTo) {
    auto w = handkerchief(5);
    Renderer fresh;
    const Image img = fresh.render(*w, small());
    keep(img, "cover");
    const View& v = fresh.lastView();
    const std::uint8_t* bg = img.pixel(0, 0);
    int inside = 0, missed = 0;
    double xmin = kW, xmax = 0, ymin = kH, ymax = 0;
    for (const Vec3& p : w->cloths()[0].cloth().positions()) {
        double px = 0, py = 0;
        ASSERT_TRUE(v.project(p, kW, kH, px, py));
        const int x = static_cast<int>(px), y = static_cast<int>(py);
        ASSERT_TRUE(x >= 0 && x < kW && y >= 0 && y < kH) << px << " " << py;
        ++inside;
        // The vertex's pixel or one next to it: a vertex on the border may fall on a
        // pixel whose samples the edge just misses.
        bool any = false;
        for (int dy = -1; dy <= 1; ++dy)
            for (int dx = -1; dx <= 1; ++dx) {
                const int xx = std::clamp(x + dx, 0, kW - 1), yy = std::clamp(y + dy, 0, kH - 1);
                any = any || !isBackground(img, xx, yy, bg);
            }
        missed += !any;
        xmin = std::min(xmin, px);
        xmax = std::max(xmax, px);
        ymin = std::min(ymin, py);
        ymax = std::max(ymax, py);
    }
    EXPECT_EQ(missed, 0) << missed << " of " << inside << " vertices land on background";
    // And nothing is drawn far from the projected cloth (pins reach a few pixels out).
    const int margin = 6;
    for (int y = 0; y < kH; ++y)
        for (int x = 0; x < kW; ++x)
            if (x < xmin - margin || x > xmax + margin || y < ymin - margin || y > ymax + margin) {
                ASSERT_TRUE(isBackground(img, x, y, bg)) << "drawn at " << x << "," << y;
            }
}

TEST(RenderFrames, TwoRunsGiveIdenticalImages) {
    auto a = handkerchief(4);
    auto b = handkerchief(4);
    Renderer ra, rb;
    const Image ia = ra.render(*a, small(ClothColor::Velocity));
    const Image ib = rb.render(*b, small(ClothColor::Velocity));
    EXPECT_TRUE(ia == ib);
    EXPECT_EQ(encodePng(ia), encodePng(ib));
    // PNG bytes start with the signature and hold the size asked for.
    const auto png = encodePng(ia);
    ASSERT_GT(png.size(), 24u);
    EXPECT_EQ(png[1], 'P');
    EXPECT_EQ((png[16] << 24) | (png[17] << 16) | (png[18] << 8) | png[19], kW);
    EXPECT_EQ((png[20] << 24) | (png[21] << 16) | (png[22] << 8) | png[23], kH);
}

TEST(RenderFrames, OsMesaGivesTheSameImageAsEgl) {
    auto w = handkerchief(2);
    Image egl, osmesa;
    {
        Renderer r(GlBackend::Egl);
        EXPECT_EQ(r.backend(), GlBackend::Egl);
        egl = r.render(*w, small());
    }
    {
        Renderer r(GlBackend::OsMesa);
        EXPECT_EQ(r.backend(), GlBackend::OsMesa);
        osmesa = r.render(*w, small());
    }
    // Both are Mesa's llvmpipe here; another driver may differ by rounding, so compare
    // coverage first and the exact bytes only on the same renderer.
    EXPECT_NEAR(covered(egl), covered(osmesa), kW * kH / 200);
    EXPECT_TRUE(egl == osmesa);
}

TEST(RenderFrames, VelocityModeDiffersFromPlainWhereTheClothMoves) {
    auto w = handkerchief(6);
    Renderer fresh;
    const Image plain = fresh.render(*w, small(ClothColor::Plain));
    const Image vel = fresh.render(*w, small(ClothColor::Velocity));
    keep(plain, "plain");
    keep(vel, "velocity");
    const View& v = fresh.lastView();
    const auto& c = w->cloths()[0].cloth();
    Real vmax = 0;
    for (const auto& u : c.velocities()) vmax = std::max(vmax, u.norm());
    ASSERT_GT(vmax, 0.1);
    int moving = 0, differ = 0;
    for (std::size_t i = 0; i < c.positions().size(); ++i) {
        if (c.velocities()[i].norm() < 0.5 * vmax) continue;
        double px = 0, py = 0;
        v.project(c.positions()[i], kW, kH, px, py);
        const std::uint8_t* a = plain.pixel(int(px), int(py));
        const std::uint8_t* b = vel.pixel(int(px), int(py));
        ++moving;
        differ += (std::abs(a[0] - b[0]) + std::abs(a[1] - b[1]) + std::abs(a[2] - b[2])) > 30;
    }
    ASSERT_GT(moving, 10);
    EXPECT_GE(differ, moving * 9 / 10) << differ << " of " << moving;
}

TEST(RenderFrames, WireframeAndClothVerticesLetTheBackgroundThrough) {
    // The studio's display modes: the cloth's triangles as their edges, or its vertices
    // as spheres, cover less of the picture than the filled cloth, and still cover it
    // where the cloth is (not a blank frame).
    auto w = handkerchief(10);
    Renderer r;
    RenderSettings s = small();
    s.width = 480;
    s.height = 360;
    const Image shaded = r.render(*w, s);
    s.wireframe = true;
    const Image wire = r.render(*w, s);
    s.wireframe = false;
    s.cloth_vertices = true;
    const Image vertices = r.render(*w, s);
    keep(wire, "wireframe");
    keep(vertices, "cloth_vertices");
    // Pixels of the cloth's own colour; multisampling blends the edges' pixels with the
    // background between them, so they count as cloth only where a line covers them.
    const auto red = [](const Image& img) {
        int n = 0;
        for (int y = 0; y < img.height; ++y)
            for (int x = 0; x < img.width; ++x) {
                const std::uint8_t* p = img.pixel(x, y);
                n += p[0] > p[1] + 80 && p[0] > p[2] + 80;
            }
        return n;
    };
    const int full = red(shaded), edges = red(wire), points = red(vertices);
    EXPECT_GT(full, 480 * 360 / 20);
    EXPECT_LT(edges, full * 3 / 4) << edges << " of " << full;
    EXPECT_GT(edges, full / 10) << edges << " of " << full;
    EXPECT_LT(points, full * 3 / 4) << points << " of " << full;
    EXPECT_GT(points, full / 10) << points << " of " << full;
    s.cloth_vertices = false;
    EXPECT_EQ(r.render(*w, s), shaded) << "the filled mode is back as it was";
}

TEST(RenderFrames, AnUnavailableBackendGivesTheClearError) {
    setenv("TOMATO_GL_DISABLE", "egl", 1);
    try {
        Renderer r(GlBackend::Egl);
        ADD_FAILURE() << "no error";
    } catch (const GlUnavailableError& e) {
        EXPECT_THAT(e.what(), HasSubstr("no off-screen OpenGL 3.3 context for --gl egl"));
        EXPECT_THAT(e.what(), HasSubstr("egl: disabled"));
        EXPECT_THAT(e.what(), HasSubstr("try another --gl"));
    }
    // auto falls back to OSMesa.
    {
        Renderer r(GlBackend::Auto);
        EXPECT_EQ(r.backend(), GlBackend::OsMesa);
    }
    setenv("TOMATO_GL_DISABLE", "all", 1);
    try {
        Renderer r(GlBackend::Auto);
        ADD_FAILURE() << "no error";
    } catch (const GlUnavailableError& e) {
        EXPECT_THAT(e.what(), HasSubstr("egl: disabled"));
        EXPECT_THAT(e.what(), HasSubstr("osmesa: disabled"));
    }
    unsetenv("TOMATO_GL_DISABLE");
    GlBackend b;
    EXPECT_FALSE(glBackendByName("glx", b));
}

// A scene without a camera block: every vertex and particle of every object projects
// inside the image, and the image's border is background (nothing is cut).
TEST(RenderFrames, WithoutACameraTheViewFramesTheBounds) {
    const SceneDesc s = parseSceneString(
        "scene \"frame\" { duration 0.1 fps 30\n"
        "  cloth \"c\" { grid 8 8 size 0.5 0.5 center 0.6 0.9 0 integrator symplectic_euler dt "
        "0.0005 }\n"
        "  fluid \"f\" { block min -0.5 0.3 -0.05 max -0.4 0.4 0.05 spacing 0.02 radius 0.04 dt "
        "0.002 }\n"
        "  obstacle \"ball\" { sphere center 0 0.2 0.3 radius 0.15 }\n"
        "  obstacle \"crate\" { box min 0.2 -0.1 -0.6 max 0.4 0.1 -0.4 }\n"
        "  output { png 160 120 }\n}\n");
    ASSERT_FALSE(s.camera);
    World w(s);
    w.advanceFrame();
    Renderer fresh;
    for (int aspect = 0; aspect < 2; ++aspect) {
        RenderSettings rs = small();
        if (aspect)
            std::swap(rs.width, rs.height);  // portrait: the horizontal field is the smaller
        rs.legend = false;
        const Image img = fresh.render(w, rs);
        keep(img, aspect ? "frame_portrait" : "frame_landscape");
        const View& v = fresh.lastView();
        auto inside = [&](const Vec3& p) {
            double px = 0, py = 0;
            return v.project(p, rs.width, rs.height, px, py) && px >= 0 && px < rs.width &&
                   py >= 0 && py < rs.height;
        };
        for (const auto& p : w.cloths()[0].cloth().positions()) EXPECT_TRUE(inside(p));
        for (const auto& p : w.fluids()[0].fluid->positions()) EXPECT_TRUE(inside(p));
        for (const auto& o : w.obstacles())
            for (const auto& p : o.vertices) EXPECT_TRUE(inside(p)) << o.name;
        const std::uint8_t* bg = img.pixel(0, 0);
        for (int x = 0; x < rs.width; ++x) {
            EXPECT_TRUE(isBackground(img, x, 0, bg));
            EXPECT_TRUE(isBackground(img, x, rs.height - 1, bg));
        }
        for (int y = 0; y < rs.height; ++y) {
            EXPECT_TRUE(isBackground(img, 0, y, bg));
            EXPECT_TRUE(isBackground(img, rs.width - 1, y, bg));
        }
        EXPECT_GT(covered(img), rs.width * rs.height / 50);
    }
}

// A scene camera is used as written.
TEST(RenderFrames, TheSceneCameraIsUsed) {
    SceneDesc s = parseSceneFile(kRoot + "/scenes/handkerchief.tomato");
    s.camera = CameraDesc{};
    s.camera->eye = Vec3(0, 1, 3);
    s.camera->target = Vec3(0, 1, 0);
    World w(s);
    Renderer fresh;
    fresh.render(w, small());
    double px = 0, py = 0;
    ASSERT_TRUE(fresh.lastView().project(Vec3(0, 1, 0), kW, kH, px, py));
    EXPECT_NEAR(px, kW / 2.0, 1e-3);
    EXPECT_NEAR(py, kH / 2.0, 1e-3);
    EXPECT_EQ(fresh.lastView().eye, Vec3(0, 1, 3));
}

// `texture "file.png"` on a grid cloth: the image is drawn over the grid, so a checker
// gives many more colours than the plain cloth, and a texture libpng cannot read is an
// InputError.
TEST(RenderFrames, ATextureIsDrawnOnTheCloth) {
    const std::string dir = ::testing::TempDir();
    Image checker;
    checker.width = checker.height = 8;
    checker.rgb.resize(8 * 8 * 3);
    for (int y = 0; y < 8; ++y)
        for (int x = 0; x < 8; ++x)
            for (int k = 0; k < 3; ++k)
                checker.rgb[3 * (y * 8 + x) + k] = ((x + y) % 2) ? 240 : (k == 2 ? 200 : 20);
    const std::string tex = dir + "/tomato_checker.png";
    {
        const auto png = encodePng(checker);
        std::ofstream(tex, std::ios::binary)
            .write(reinterpret_cast<const char*>(png.data()),
                   static_cast<std::streamsize>(png.size()));
    }
    const std::string text =
        "scene \"t\" { camera { eye 0 1 2 target 0 1 0 }\n"
        "  cloth \"c\" { grid 8 8 size 0.8 0.8 center 0 1 0 TEX }\n}\n";
    auto sceneWith = [&](const std::string& tex_stmt) {
        std::string t = text;
        t.replace(t.find("TEX"), 3, tex_stmt);
        return parseSceneString(t);
    };
    // Face the camera: the grid lies in XZ, the camera looks along -z.
    SceneDesc plain_desc = sceneWith(""), tex_desc = sceneWith("texture \"" + tex + "\"");
    plain_desc.camera->eye = tex_desc.camera->eye = Vec3(0, 2.5, 0.001);
    World plain(plain_desc), textured(tex_desc);
    Renderer r;
    const Image a = r.render(plain, small());
    const Image b = r.render(textured, small());
    keep(b, "texture");
    auto colours = [](const Image& img) {
        std::set<int> c;
        for (int i = 0; i < img.width * img.height; ++i)
            c.insert((img.rgb[3 * i] / 32) * 64 + (img.rgb[3 * i + 1] / 32) * 8 +
                     img.rgb[3 * i + 2] / 32);
        return c.size();
    };
    EXPECT_FALSE(a == b);
    EXPECT_GT(colours(b), colours(a) + 2);
    // The blue-ish dark squares show: some pixel is much bluer than red.
    bool blue = false;
    for (int i = 0; i < b.width * b.height; ++i)
        blue = blue || (b.rgb[3 * i + 2] > b.rgb[3 * i] + 60);
    EXPECT_TRUE(blue);

    std::ofstream(dir + "/tomato_not_a.png") << "not a png";
    const SceneDesc bad = sceneWith("texture \"" + dir + "/tomato_not_a.png\"");
    Renderer r2;
    EXPECT_THROW(r2.loadTextures(bad), InputError);
}

// An imported mesh shows its texture where its own UVs put it. The square of
// tests/data/meshes/uv_seam_quad.obj maps a four-colour image upright (red top left,
// green top right, blue bottom left, yellow bottom right; the right column mirrored
// across a UV seam keeps its quadrants); the same square without UVs gets the planar
// mapping, which puts the image's top row at y = 0: the picture upside down.
TEST(RenderFrames, AnImportedMeshIsTexturedByItsOwnUvs) {
    const std::string dir = ::testing::TempDir();
    Image quadrants;
    quadrants.width = quadrants.height = 16;
    quadrants.rgb.resize(16 * 16 * 3);
    const std::uint8_t colours[4][3] = {
        {230, 30, 30}, {30, 200, 40}, {30, 40, 230}, {230, 210, 30}};
    for (int y = 0; y < 16; ++y)
        for (int x = 0; x < 16; ++x)
            for (int k = 0; k < 3; ++k)
                quadrants.rgb[3 * (y * 16 + x) + k] = colours[(y >= 8) * 2 + (x >= 8)][k];
    const std::string tex = dir + "/tomato_quadrants.png";
    {
        const auto png = encodePng(quadrants);
        std::ofstream(tex, std::ios::binary)
            .write(reinterpret_cast<const char*>(png.data()),
                   static_cast<std::streamsize>(png.size()));
    }
    const std::string with_uvs = kRoot + "/tests/data/meshes/uv_seam_quad.obj";
    const std::string without_uvs = dir + "/tomato_quad_no_uvs.obj";
    {
        std::ifstream in(with_uvs);
        std::ofstream out(without_uvs);
        for (std::string line; std::getline(in, line);) {
            if (line.rfind("vt", 0) == 0) continue;
            std::istringstream words(line);  // "f 1/1 2/2 5/4" -> "f 1 2 5"
            for (std::string w; words >> w;) out << w.substr(0, w.find('/')) << ' ';
            out << "\n";
        }
    }
    enum class Quadrant { Red, Green, Blue, Yellow, Other };
    auto quadrant = [](const std::uint8_t* p) {
        const int r = p[0], g = p[1], b = p[2];
        if (r > g + 60 && r > b + 60) return Quadrant::Red;
        if (g > r + 60 && g > b + 60) return Quadrant::Green;
        if (b > r + 60 && b > g + 60) return Quadrant::Blue;
        if (r > b + 60 && g > b + 60) return Quadrant::Yellow;
        return Quadrant::Other;
    };
    // What the picture shows at the centres of the square's four quarters, as
    // top left, top right, bottom left, bottom right.
    auto look = [&](const std::string& object, const std::string& mesh, const std::string& name) {
        const std::string text =
            "scene \"t\" { camera { eye 0.5 0.5 2 target 0.5 0.5 0 fov 40 }\n  " + object +
            " \"q\" { mesh \"" + mesh + "\" texture \"" + tex + "\" }\n}\n";
        World w(parseSceneString(text));
        Renderer r;
        const Image img = r.render(w, small());
        keep(img, name);
        std::vector<Quadrant> seen;
        for (const Vec3& p :
             {Vec3(0.25, 0.75, 0), Vec3(0.75, 0.75, 0), Vec3(0.25, 0.25, 0), Vec3(0.75, 0.25, 0)}) {
            double px = 0, py = 0;
            EXPECT_TRUE(r.lastView().project(p, kW, kH, px, py));
            seen.push_back(quadrant(img.pixel(int(px), int(py))));
        }
        return seen;
    };
    using Q = Quadrant;
    const std::vector<Q> upright = {Q::Red, Q::Green, Q::Blue, Q::Yellow};
    const std::vector<Q> flipped = {Q::Blue, Q::Yellow, Q::Red, Q::Green};
    EXPECT_EQ(look("obstacle", with_uvs, "mesh_uvs_obstacle"), upright);
    EXPECT_EQ(look("cloth", with_uvs, "mesh_uvs_cloth"), upright);
    EXPECT_EQ(look("obstacle", without_uvs, "mesh_planar_obstacle"), flipped);
    EXPECT_EQ(look("cloth", without_uvs, "mesh_planar_cloth"), flipped);
}

// The fluid surface is see-through: a cloth under the liquid shows through it. Drawn
// opaque, the pixels over the cloth would be the same with and without the cloth.
TEST(RenderFrames, TheFluidSurfaceIsSeeThrough) {
    const std::string liquid =
        "  fluid \"w\" { block min -0.1 1.06 -0.1 max 0.1 1.14 0.1 spacing 0.02 solver sph "
        "radius 0.04 dt 0.002 }\n  output { surface resolution 0.01 }\n";
    const std::string camera = "  camera { eye 0 2.5 0.001 target 0 1 0 }\n";
    World with_cloth(parseSceneString("scene \"s\" {\n  gravity 0 0 0\n" + camera +
                                      "  cloth \"c\" { grid 8 8 size 0.8 0.8 center 0 1 0 }\n" +
                                      liquid + "}\n"));
    World alone(parseSceneString("scene \"s\" {\n  gravity 0 0 0\n" + camera + liquid + "}\n"));
    with_cloth.advanceFrame(), alone.advanceFrame();
    ASSERT_NE(alone.surfaceMesh(), nullptr);
    ASSERT_FALSE(alone.surfaceMesh()->triangles.empty());
    Renderer r;
    const Image a = r.render(with_cloth, small()), b = r.render(alone, small());
    keep(a, "surface_over_cloth"), keep(b, "surface_alone");
    const std::uint8_t* bg = b.pixel(0, 0);
    EXPECT_FALSE(isBackground(b, kW / 2, kH / 2, bg)) << "no surface at the centre";
    const std::uint8_t *pa = a.pixel(kW / 2, kH / 2), *pb = b.pixel(kW / 2, kH / 2);
    EXPECT_GT(std::abs(int(pa[0]) - int(pb[0])) + std::abs(int(pa[1]) - int(pb[1])) +
                  std::abs(int(pa[2]) - int(pb[2])),
              30)
        << "the cloth does not show through the surface";
}
