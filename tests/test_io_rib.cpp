// RIB export (io/rib_writer.h): the strict checker (tests/rib_checker.h) accepts what the
// writer writes for every sample scene and rejects each kind of broken RIB; a golden
// file pins the exact text for a tiny scene; the default view frames the scene; and,
// where Pixie is built (scripts/test.sh builds it into build/pixie), every sample scene's
// RIB renders with no error or warning, into an image that covers the objects'
// projected vertices, with +x on the right and +y up.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <png.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "io/rib_writer.h"
#include "rib_checker.h"
#include "scene/scene_parser.h"
#include "scene/world.h"

namespace fs = std::filesystem;
using namespace tomato;
using ::testing::HasSubstr;

namespace {

std::string source(const std::string& rel) { return std::string(TOMATO_SOURCE_DIR) + "/" + rel; }

std::string readFile(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
}

std::vector<fs::path> sampleScenes() {
    std::vector<fs::path> v;
    for (const auto& e : fs::directory_iterator(source("scenes")))
        if (e.path().extension() == ".tomato") v.push_back(e.path());
    std::sort(v.begin(), v.end());
    return v;
}

// The settings `tomato run` uses: the scene's camera, or the view of its bounds.
io::RibSettings settingsFor(const World& w, int width, int height, const std::string& image) {
    io::RibSettings s;
    s.width = width;
    s.height = height;
    s.image = image;
    s.camera = io::ribCamera(w.scene(), io::sceneBounds(w), width, height);
    return s;
}

std::string rib(const World& w, int frame, const io::RibSettings& s) {
    std::ostringstream out;
    io::writeRib(out, w, frame, s);
    return out.str();
}

// Every point the image should show: cloth vertices, particles, bounded obstacles' vertices.
Vec3Array visiblePoints(const World& w) {
    Vec3Array v;
    for (const auto& c : w.cloths())
        v.insert(v.end(), c.cloth().positions().begin(), c.cloth().positions().end());
    for (const auto& f : w.fluids())
        v.insert(v.end(), f.fluid->positions().begin(), f.fluid->positions().end());
    for (const auto& o : w.obstacles()) v.insert(v.end(), o.vertices.begin(), o.vertices.end());
    return v;
}

const char* kTiny = R"(scene "tiny" {
  duration 0.1  fps 10
  cloth "flag" { grid 3 3 size 0.4 0.4 center 0 0.5 0  mass 0.1  pin 0 2 }
  fluid "drop" {
    block min 0.3 0.1 0 max 0.32 0.12 0.02 spacing 0.01
    solver sph  rest_density 1000  stiffness 10  viscosity 0.3  radius 0.02  dt 0.001
  }
  obstacle "floor" { plane point 0 0 0 normal 0 1 0 }
  obstacle "block" { box min -0.5 0 -0.5 max -0.3 0.2 -0.3 }
  camera { eye 0 0.6 1.5  target 0 0.3 0  fov 40 }
  light { position 1 2 1  intensity 0.8  color 1 0.9 0.8 }
  output { obj rib }
}
)";

// ---- the checker ------------------------------------------------------------------------

const char* kValid = R"(##RenderMan RIB
version 3.04
FrameBegin 1
  Display "a.png" "file" "rgba"
  Format 64 48 1
  Projection "perspective" "fov" [40]
  Scale 1 1 -1
  Translate 0 0 -3
  WorldBegin
    LightSource "pointlight" 1 "from" [0 1 1] "intensity" [1]
    AttributeBegin
      Color [1 0 0]
      Surface "plastic"
      TransformBegin
      PointsPolygons [3 3] [0 1 2 0 2 3] "P" [0 0 0 1 0 0 1 1 0 0 1 0] "N" [0 0 1 0 0 1 0 0 1 0 0 1] "st" [0 0 1 0 1 1 0 1]
      TransformEnd
    AttributeEnd
    AttributeBegin
      Points "P" [0 0 0 1 1 1] "constantwidth" [0.1]
    AttributeEnd
  WorldEnd
FrameEnd
)";

TEST(RibChecker, AcceptsAValidFile) {
    const rib::Report r = rib::check(kValid);
    EXPECT_TRUE(r.ok()) << r.str();
    EXPECT_EQ(r.requests.at("PointsPolygons"), 1);
    EXPECT_EQ(r.width, 64);
}

std::string replaced(const std::string& from, const std::string& to) {
    std::string s = kValid;
    const auto at = s.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    if (at != std::string::npos) s.replace(at, from.size(), to);
    return s;
}

// st per polygon corner (6 corners of two triangles) instead of per vertex.
TEST(RibChecker, AcceptsFacevaryingSt) {
    const rib::Report r = rib::check(replaced(
        "\"st\" [0 0 1 0 1 1 0 1]", "\"facevarying float[2] st\" [0 0 1 0 1 1 0 0 1 1 0 1]"));
    EXPECT_TRUE(r.ok()) << r.str();
}

TEST(RibChecker, RejectsEachKindOfBrokenFile) {
    struct Case {
        const char* rule;
        std::string text;
        const char* message;
    };
    const std::vector<Case> cases = {
        {"token: stray character", replaced("Surface \"plastic\"", "Surface \"plastic\" @"),
         "unexpected character '@'"},
        {"token: unterminated string", replaced("\"a.png\"", "\"a.png"), "unterminated string"},
        {"token: malformed number", replaced("Format 64 48 1", "Format 64 4x8 1"),
         "malformed number"},
        {"token: nan is no number", replaced("\"fov\" [40]", "\"fov\" [nan]"),
         "unexpected 'n' in an array"},
        {"token: unterminated array", replaced("\"constantwidth\" [0.1]", "\"constantwidth\" [0.1"),
         "unterminated array"},
        {"token: nested array", replaced("\"fov\" [40]", "\"fov\" [[40]]"), "nested array"},
        {"request name", replaced("Surface \"plastic\"", "Surfase \"plastic\""),
         "unknown request 'Surfase'"},
        {"argument count", replaced("Format 64 48 1", "Format 64 48"),
         "Format takes 3 argument(s), got 2"},
        {"argument type", replaced("Format 64 48 1", "Format \"64\" 48 1"),
         "argument 1 has the wrong type"},
        {"array length of an argument", replaced("Color [1 0 0]", "Color [1 0]"),
         "takes an array of 3 numbers"},
        {"parameter without a value", replaced("\"constantwidth\" [0.1]", "\"constantwidth\""),
         "has no value"},
        {"undeclared parameter", replaced("\"st\" [", "\"uv\" ["), "undeclared parameter \"uv\""},
        {"parameter type", replaced("\"constantwidth\" [0.1]", "\"constantwidth\" \"wide\""),
         "has the wrong type"},
        {"P: 3 floats per vertex", replaced("1 1 0 0 1 0] \"N\"", "1 1 0 0 1] \"N\""),
         "\"P\" needs 3 floats per vertex"},
        {"P: indices inside P", replaced("[0 1 2 0 2 3]", "[0 1 2 0 2 4]"),
         "the vertices use 5 points but \"P\" holds 4"},
        {"N: one normal per vertex",
         replaced("\"N\" [0 0 1 0 0 1 0 0 1 0 0 1]", "\"N\" [0 0 1 0 0 1 0 0 1]"),
         "\"N\" needs 12 values"},
        {"st: two floats per vertex", replaced("\"st\" [0 0 1 0 1 1 0 1]", "\"st\" [0 0 1 0 1 1]"),
         "\"st\" needs 8 values"},
        {"facevarying st: two floats per polygon corner",
         replaced("\"st\" [0 0 1 0 1 1 0 1]", "\"facevarying float[2] st\" [0 0 1 0 1 1 0 1]"),
         "\"st\" needs 12 values (facevarying float[2])"},
        {"nverts against vertices", replaced("PointsPolygons [3 3]", "PointsPolygons [3 4]"),
         "nverts add up to 7 but vertices has 6"},
        {"polygons of 3 vertices or more",
         replaced("PointsPolygons [3 3] [0 1 2 0 2 3]", "PointsPolygons [2 4] [0 1 2 0 2 3]"),
         "whole number >= 3"},
        {"constant parameter length",
         replaced("\"constantwidth\" [0.1]", "\"constantwidth\" [0.1 0.2]"),
         "\"constantwidth\" needs 1 values"},
        {"uniform parameter length", replaced("\"fov\" [40]", "\"fov\" [40 41]"),
         "\"fov\" needs 1 value(s)"},
        {"geometry needs P", replaced("Points \"P\" [0 0 0 1 1 1]", "Points \"N\" [0 0 1]"),
         "Points without \"P\""},
        {"AttributeBegin/End balanced", replaced("    AttributeEnd\n  WorldEnd", "  WorldEnd"),
         "WorldEnd without a matching WorldBegin"},
        {"TransformEnd without TransformBegin", replaced("      TransformBegin\n", ""),
         "TransformEnd without a matching TransformBegin"},
        {"WorldBegin without WorldEnd", replaced("  WorldEnd\n", ""),
         "FrameEnd without a matching FrameBegin"},
        {"FrameBegin without FrameEnd", replaced("FrameEnd\n", ""),
         "end of file: FrameBegin without FrameEnd"},
        {"no world at all", "FrameBegin 1\nFrameEnd\n", "no WorldBegin"},
        {"options before WorldBegin", replaced("      Surface \"plastic\"", "      Format 10 10 1"),
         "Format inside WorldBegin/WorldEnd"},
        {"geometry inside the world",
         replaced("  WorldBegin\n", "  Points \"P\" [0 0 0]\n  WorldBegin\n"),
         "Points outside WorldBegin/WorldEnd"},
        {"a parameter list where none is taken",
         replaced("Format 64 48 1", "Format 64 48 1 \"x\" [1]"), "takes no parameter list"},
    };
    for (const Case& c : cases) {
        SCOPED_TRACE(c.rule);
        const rib::Report r = rib::check(c.text);
        ASSERT_FALSE(r.ok()) << c.text;
        EXPECT_THAT(r.str(), HasSubstr(c.message));
    }
}

// ---- the writer -------------------------------------------------------------------------

TEST(RibWriter, GoldenFileForATinyScene) {
    World w(parseSceneString(kTiny, "tiny.tomato"));
    io::RibSettings s = settingsFor(w, 320, 240, "frame_0000_rib.png");
    s.title = "tiny";
    const std::string text = rib(w, 0, s);
    const rib::Report r = rib::check(text);
    EXPECT_TRUE(r.ok()) << r.str();
    const fs::path golden = source("tests/data/rib/tiny.rib");
    if (std::getenv("TOMATO_UPDATE_GOLDEN")) {
        fs::create_directories(golden.parent_path());
        std::ofstream(golden, std::ios::binary) << text;
    }
    // Regenerate with TOMATO_UPDATE_GOLDEN=1 after a deliberate change of the format.
    EXPECT_EQ(text, readFile(golden)) << "differs from " << golden;
    EXPECT_EQ(r.requests.at("PointsPolygons"), 3);  // the flag, the floor, the block
    EXPECT_EQ(r.requests.at("Points"), 1);
    EXPECT_EQ(r.requests.at("LightSource"), 2);  // the ambient light and the scene's light
    EXPECT_THAT(text, HasSubstr("Projection \"perspective\" \"fov\" [40]"));
    EXPECT_THAT(text, HasSubstr("Format 320 240 1"));
    EXPECT_THAT(text, HasSubstr("Display \"frame_0000_rib.png\" \"file\" \"rgba\""));
    // Grid UVs: the last vertex of the 3 x 3 grid is at (1, 1).
    EXPECT_THAT(text, HasSubstr("\"st\" [0 0 0.5 0 1 0 0 0.5 0.5 0.5 1 0.5 0 1 0.5 1 1 1]"));
}

TEST(RibWriter, EveryRibOfEverySampleScenePassesTheChecker) {
    for (const fs::path& scene : sampleScenes()) {
        SCOPED_TRACE(scene.filename().string());
        World w(parseSceneFile(scene.string()));
        const io::RibSettings s = settingsFor(w, 640, 480, "x.png");
        for (int f = 1; f <= 2; ++f) {
            w.advanceFrame();
            const std::string text = rib(w, f, s);
            const rib::Report r = rib::check(text);
            EXPECT_TRUE(r.ok()) << r.str();
            const int objects =
                static_cast<int>(w.cloths().size() + w.fluids().size() + w.obstacles().size());
            EXPECT_EQ(r.count("PointsPolygons") + r.count("Points"), objects);
            EXPECT_EQ(r.count("FrameBegin"), 1);
            EXPECT_EQ(text.find("nan"), std::string::npos);
            EXPECT_EQ(text.find("inf"), std::string::npos);
        }
    }
}

// With output { surface } the liquid is written as its surface mesh, with normals, in
// place of the particles, and the file passes the checker.
TEST(RibWriter, TheFluidSurfaceIsWrittenInPlaceOfTheParticles) {
    World w(
        parseSceneString("scene \"s\" {\n"
                         "  fluid \"water\" { block min -0.05 0.1 -0.05 max 0.05 0.2 0.05 "
                         "spacing 0.02 solver sph radius 0.04 dt 0.002 }\n"
                         "  obstacle \"floor\" { plane point 0 0 0 normal 0 1 0 }\n"
                         "  output { surface resolution 0.01 }\n}\n",
                         "surface.tomato"));
    w.advanceFrame();
    ASSERT_NE(w.surfaceMesh(), nullptr);
    ASSERT_FALSE(w.surfaceMesh()->triangles.empty());
    const std::string text = rib(w, 1, settingsFor(w, 320, 240, "x.png"));
    const rib::Report r = rib::check(text);
    EXPECT_TRUE(r.ok()) << r.str();
    EXPECT_EQ(r.count("Points"), 0);          // no particles
    EXPECT_EQ(r.count("PointsPolygons"), 2);  // the plane and the surface
    EXPECT_NE(text.find("# fluid \"surface\""), std::string::npos);
    const std::size_t at = text.find("# fluid \"surface\"");
    EXPECT_NE(text.find("\"N\"", at), std::string::npos);
}

TEST(RibWriter, WithoutACameraTheViewFramesTheScene) {
    for (const fs::path& scene : sampleScenes()) {
        SCOPED_TRACE(scene.filename().string());
        // The framing without a camera, on every sample scene (a scene's own camera is
        // dropped).
        SceneDesc desc = parseSceneFile(scene.string());
        desc.camera.reset();
        World w(desc);
        w.advanceFrame();
        for (const auto& size : {std::pair{640, 480}, std::pair{200, 400}}) {
            const io::RibSettings s = settingsFor(w, size.first, size.second, "x.png");
            for (const Vec3& p : visiblePoints(w)) {
                const Vec3 px = io::ribProject(s.camera, size.first, size.second, p);
                EXPECT_GT(px.z(), 0);
                EXPECT_TRUE(px.x() >= 0 && px.x() <= size.first && px.y() >= 0 &&
                            px.y() <= size.second)
                    << p.transpose() << " -> " << px.transpose();
            }
        }
    }
}

TEST(RibWriter, TheSceneCameraIsUsedAsItIs) {
    World w(parseSceneString(kTiny, "tiny.tomato"));
    const CameraDesc c = io::ribCamera(w.scene(), io::sceneBounds(w), 640, 480);
    EXPECT_EQ(c.eye, Vec3(0, 0.6, 1.5));
    // The target is at the centre of the image; +x of the world is to the right, +y up.
    const Vec3 centre = io::ribProject(c, 640, 480, c.target);
    EXPECT_NEAR(centre.x(), 320, 1e-9);
    EXPECT_NEAR(centre.y(), 240, 1e-9);
    EXPECT_GT(io::ribProject(c, 640, 480, c.target + Vec3(0.1, 0, 0)).x(), 320);
    EXPECT_LT(io::ribProject(c, 640, 480, c.target + Vec3(0, 0.1, 0)).y(), 240);
}

TEST(RibWriter, ANanIsNeverWritten) {
    World w(parseSceneString(kTiny, "tiny.tomato"));
    cloth::Cloth::State st = w.cloths()[0].cloth().saveState();
    st.x[4].y() = std::nan("");
    w.cloths()[0].cloth().restoreState(st);
    const fs::path dir = fs::temp_directory_path() / "tomato_rib_nan";
    fs::remove_all(dir);
    fs::create_directories(dir);
    const io::RibSettings s = settingsFor(w, 64, 48, "x.png");
    EXPECT_THROW(io::writeRibFile((dir / "frame_0001.rib").string(), w, 1, s), std::runtime_error);
    EXPECT_TRUE(fs::is_empty(dir));  // nor any temporary
    fs::remove_all(dir);
}

// An imported mesh's own UVs reach the RIB as "facevarying" st, one pair per triangle
// corner in the order of the vertex indices, s = u and t = 1 - v (RenderMan's t = 0 is
// the texture's top row, OBJ's v = 0 its bottom row); the seam's two UVs at one vertex
// survive. A mesh without UVs keeps per-vertex planar st.
TEST(RibWriter, AnImportedMeshWritesItsUvsAsFacevaryingSt) {
    const std::string quad = source("tests/data/meshes/uv_seam_quad.obj");
    World w(parseSceneString("scene \"uv\" {\n  cloth \"c\" { mesh \"" + quad +
                             "\" }\n  obstacle \"o\" { mesh \"" + quad +
                             "\" translate 0 0 -1 }\n}\n"));
    const std::string text = rib(w, 1, settingsFor(w, 64, 48, "x.png"));
    const rib::Report r = rib::check(text);
    EXPECT_TRUE(r.ok()) << r.str();
    // The corners' (u, v) by the file: u = x on the left column, 1.5 - x on the right.
    std::vector<Real> want;
    const auto& x = w.cloths()[0].cloth().positions();
    for (const auto& t : w.cloths()[0].cloth().triangles()) {
        const Real cx = (x[t[0]].x() + x[t[1]].x() + x[t[2]].x()) / 3;
        for (Index i : t) {
            want.push_back(cx < 0.5 ? x[i].x() : 1.5 - x[i].x());
            want.push_back(1 - x[i].y());
        }
    }
    const std::string key = "\"facevarying float[2] st\" [";
    std::size_t at = text.find(key);
    for (const char* object : {"cloth", "obstacle"}) {
        SCOPED_TRACE(object);
        ASSERT_NE(at, std::string::npos) << text;
        const std::size_t from = at + key.size();
        std::istringstream values(text.substr(from, text.find(']', from) - from));
        std::vector<Real> got;
        for (Real v; values >> v;) got.push_back(v);
        ASSERT_EQ(got.size(), want.size());
        for (std::size_t k = 0; k < want.size(); ++k) EXPECT_NEAR(got[k], want[k], 1e-6) << k;
        at = text.find(key, from);
    }
    EXPECT_EQ(at, std::string::npos) << "more facevarying st than the two meshes";
}

// ---- rendering with Pixie ---------------------------------------------------------------

fs::path pixie() {
    if (const char* env = std::getenv("TOMATO_PIXIE")) return env;
    return TOMATO_PIXIE_DIR;
}

struct Image {
    int width = 0, height = 0;
    std::vector<unsigned char> rgba;  // 4 bytes per pixel, top row first
    unsigned char alpha(int x, int y) const {
        return rgba[4 * (static_cast<std::size_t>(y) * width + x) + 3];
    }
};

Image readPng(const fs::path& path) {
    Image img;
    png_image p{};
    p.version = PNG_IMAGE_VERSION;
    if (!png_image_begin_read_from_file(&p, path.c_str())) return img;
    p.format = PNG_FORMAT_RGBA;
    img.width = static_cast<int>(p.width);
    img.height = static_cast<int>(p.height);
    img.rgba.resize(PNG_IMAGE_SIZE(p));
    if (!png_image_finish_read(&p, nullptr, img.rgba.data(), 0, nullptr)) img = Image{};
    return img;
}

struct Render {
    int status = -1;
    std::string stdout_text, stderr_text;
};

Render rndr(const fs::path& dir, const std::string& rib_name) {
    const fs::path bin = pixie() / "bin" / "rndr";
    const std::string cmd =
        "cd '" + dir.string() + "' && '" + bin.string() + "' " + rib_name + " >rndr.out 2>rndr.err";
    Render r;
    const int raw = std::system(cmd.c_str());
    r.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
    r.stdout_text = readFile(dir / "rndr.out");
    r.stderr_text = readFile(dir / "rndr.err");
    return r;
}

class Pixie : public ::testing::Test {
  protected:
    void SetUp() override {
        if (!fs::exists(pixie() / "bin" / "rndr"))
            GTEST_SKIP() << "Pixie is not built in " << pixie()
                         << " (scripts/test.sh builds it there when ../shared/tools/pixie exists)";
        dir_ = fs::temp_directory_path() /
               ("tomato_pixie_" +
                std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
        fs::remove_all(dir_);
        fs::create_directories(dir_);
    }
    void TearDown() override {
        if (!dir_.empty() && !HasFailure()) fs::remove_all(dir_);
    }
    fs::path dir_;
};

// Fraction of the image covered (alpha > 0), and of the points in the image that land
// on a covered pixel.
struct Coverage {
    double image = 0, points = 0;
    int points_in_image = 0;
};

Coverage coverage(const Image& img, const CameraDesc& cam, const Vec3Array& points) {
    Coverage c;
    long covered = 0;
    for (int y = 0; y < img.height; ++y)
        for (int x = 0; x < img.width; ++x) covered += img.alpha(x, y) > 0;
    c.image = double(covered) / (img.width * img.height);
    long hit = 0;
    for (const Vec3& p : points) {
        const Vec3 px = io::ribProject(cam, img.width, img.height, p);
        const int x = static_cast<int>(std::floor(px.x())),
                  y = static_cast<int>(std::floor(px.y()));
        if (x < 0 || y < 0 || x >= img.width || y >= img.height || px.z() <= 0) continue;
        ++c.points_in_image;
        // A vertex on the silhouette may fall on a pixel the edge covers by less than a
        // sample: a covered pixel next to it counts.
        bool any = false;
        for (int dy = -1; dy <= 1 && !any; ++dy)
            for (int dx = -1; dx <= 1 && !any; ++dx) {
                const int xx = std::clamp(x + dx, 0, img.width - 1),
                          yy = std::clamp(y + dy, 0, img.height - 1);
                any = img.alpha(xx, yy) > 0;
            }
        hit += any;
    }
    c.points = c.points_in_image ? double(hit) / c.points_in_image : 0;
    return c;
}

TEST_F(Pixie, RendersEverySampleSceneWithoutAWarning) {
    const int width = 160, height = 120;
    for (const fs::path& scene : sampleScenes()) {
        const std::string name = scene.stem().string();
        SCOPED_TRACE(name);
        World w(parseSceneFile(scene.string()));
        std::optional<CameraDesc> cam;
        for (int f = 1; f <= 2; ++f) {
            w.advanceFrame();
            const std::string image = name + "_" + std::to_string(f) + ".png";
            io::RibSettings s = settingsFor(w, width, height, image);
            if (!cam) cam = s.camera;
            s.camera = *cam;
            const std::string rib_name = name + "_" + std::to_string(f) + ".rib";
            io::writeRibFile((dir_ / rib_name).string(), w, f, s);
            const Render r = rndr(dir_, rib_name);
            EXPECT_EQ(r.status, 0) << r.stderr_text;
            EXPECT_EQ(r.stderr_text, "") << "Pixie warned or failed on " << rib_name;
            const Image img = readPng(dir_ / image);
            ASSERT_EQ(img.width, width) << "no PNG from Pixie: " << dir_ / image;
            ASSERT_EQ(img.height, height);
            const Coverage c = coverage(img, *cam, visiblePoints(w));
            EXPECT_GT(c.image, 0.02) << "the image is (nearly) blank";
            EXPECT_GT(c.points_in_image, 0);
            EXPECT_GE(c.points, 0.98) << "projected vertices not covered";
            // Copies for a person to look at (TOMATO_RIB_IMAGES=folder).
            if (const char* keep = std::getenv("TOMATO_RIB_IMAGES")) {
                fs::create_directories(keep);
                fs::copy_file(dir_ / image, fs::path(keep) / image,
                              fs::copy_options::overwrite_existing);
                fs::copy_file(dir_ / rib_name, fs::path(keep) / rib_name,
                              fs::copy_options::overwrite_existing);
            }
        }
    }
}

// Handedness: a box up and to the right of the target, seen from +z, is in the image's
// top right quarter and nowhere else, as in a right-handed world with y up.
TEST_F(Pixie, TheWorldIsNotMirrored) {
    const char* text = R"(scene "corner" {
  duration 0.1  fps 10
  obstacle "cube" { box min 0.25 0.25 -0.1 max 0.6 0.6 0.1 }
  camera { eye 0 0 3  target 0 0 0  fov 40 }
  output { rib }
})";
    World w(parseSceneString(text, "corner.tomato"));
    const io::RibSettings s = settingsFor(w, 80, 60, "corner.png");
    io::writeRibFile((dir_ / "corner.rib").string(), w, 1, s);
    const Render r = rndr(dir_, "corner.rib");
    ASSERT_EQ(r.status, 0) << r.stderr_text;
    EXPECT_EQ(r.stderr_text, "");
    const Image img = readPng(dir_ / "corner.png");
    ASSERT_EQ(img.width, 80);
    long top_right = 0, elsewhere = 0;
    for (int y = 0; y < img.height; ++y)
        for (int x = 0; x < img.width; ++x)
            if (img.alpha(x, y) > 0)
                (x >= img.width / 2 && y < img.height / 2 ? top_right : elsewhere)++;
    EXPECT_GT(top_right, 50);
    EXPECT_EQ(elsewhere, 0);
}

// The thesis' two-pass caustics: the photon pass writes the caustic map, the beauty pass
// reads it through the causticlight shader; the water's caustics brighten the tank.
TEST_F(Pixie, TwoPassCausticsRender) {
    { std::ofstream(dir_ / "causticlight.sl") << io::causticlightShader(); }
    const std::string sdrc = "cd '" + dir_.string() + "' && '" +
                             (pixie() / "bin" / "sdrc").string() +
                             "' causticlight.sl >sdrc.out 2>&1";
    ASSERT_EQ(std::system(sdrc.c_str()), 0) << readFile(dir_ / "sdrc.out");
    World w(parseSceneFile(source("scenes/dam_break.tomato")));
    w.advanceFrame();
    io::RibSettings s = settingsFor(w, 160, 120, "plain.png");
    const rib::Report plain_check = rib::check(rib(w, 1, s));
    io::writeRibFile((dir_ / "plain.rib").string(), w, 1, s);
    s.image = "caustics.png";
    s.caustics = true;
    s.photons = 200000;
    s.caustic_map = "caustics.cpm";
    const std::string text = rib(w, 1, s);
    const rib::Report r = rib::check(text);
    EXPECT_TRUE(r.ok()) << r.str();
    EXPECT_EQ(r.count("FrameBegin"), 2);  // the photon pass, then the beauty pass
    EXPECT_EQ(r.count("Hider"), 1);
    EXPECT_EQ(r.count("LightSource"), plain_check.count("LightSource") * 2);  // + caustic light
    io::writeRibFile((dir_ / "caustics.rib").string(), w, 1, s);
    for (const char* name : {"plain", "caustics"}) {
        SCOPED_TRACE(name);
        const Render out = rndr(dir_, std::string(name) + ".rib");
        EXPECT_EQ(out.status, 0) << out.stderr_text;
        EXPECT_EQ(out.stderr_text, "");
    }
    EXPECT_TRUE(fs::exists(dir_ / "caustics.cpm"));
    const Image plain = readPng(dir_ / "plain.png"), caustics = readPng(dir_ / "caustics.png");
    ASSERT_EQ(plain.width, 160);
    ASSERT_EQ(caustics.width, 160);
    // The same coverage (up to a few edge pixels); lighter where photons landed.
    long lighter = 0, darker = 0, coverage_differs = 0;
    for (std::size_t k = 0; k < plain.rgba.size(); k += 4) {
        coverage_differs += (plain.rgba[k + 3] > 0) != (caustics.rgba[k + 3] > 0);
        const int a = plain.rgba[k] + plain.rgba[k + 1] + plain.rgba[k + 2];
        const int b = caustics.rgba[k] + caustics.rgba[k + 1] + caustics.rgba[k + 2];
        lighter += b > a + 6;
        darker += b + 6 < a;
    }
    EXPECT_LE(coverage_differs, long(plain.rgba.size() / 4 / 500));  // edge samples: < 0.2%
    EXPECT_GT(lighter, 100) << "no caustics";
    // The photons are random from run to run, and a few pixels at the particles' edges
    // come out a shade darker; the caustics are light added, overall.
    EXPECT_LT(10 * darker, lighter);
    if (const char* keep = std::getenv("TOMATO_RIB_IMAGES")) {
        fs::create_directories(keep);
        for (const char* f : {"plain.png", "caustics.png", "caustics.rib"})
            fs::copy_file(dir_ / f, fs::path(keep) / f, fs::copy_options::overwrite_existing);
    }
}

}  // namespace
