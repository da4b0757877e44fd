// The OpenGL frame and Pixie's render of the RIB file of the same frame cover the same
// pixels: both exports see one camera, one projection and the same geometry (cloth,
// obstacle triangles, particles one spacing wide). Skipped where Pixie is not built.
#include <gtest/gtest.h>
#include <png.h>
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace fs = std::filesystem;

namespace {

struct Image {
    int width = 0, height = 0;
    std::vector<unsigned char> rgba;  // top row first
    const unsigned char* at(int x, int y) const { return &rgba[4 * (std::size_t(y) * width + x)]; }
};

Image readPng(const fs::path& path) {
    Image img;
    png_image p{};
    p.version = PNG_IMAGE_VERSION;
    if (!png_image_begin_read_from_file(&p, path.c_str())) return img;
    p.format = PNG_FORMAT_RGBA;
    img.width = int(p.width), img.height = int(p.height);
    img.rgba.resize(PNG_IMAGE_SIZE(p));
    if (!png_image_finish_read(&p, nullptr, img.rgba.data(), 0, nullptr)) img = Image{};
    return img;
}

int run(const std::string& cmd) {
    const int raw = std::system(cmd.c_str());
    return WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
}

fs::path pixie() {
    if (const char* env = std::getenv("TOMATO_PIXIE")) return env;
    return TOMATO_PIXIE_DIR;
}

}  // namespace

TEST(FramesAgree, OpenGlAndPixieCoverTheSamePixels) {
    const fs::path rndr = pixie() / "bin" / "rndr";
    if (!fs::exists(rndr))
        GTEST_SKIP() << "Pixie is not built in " << pixie()
                     << " (scripts/test.sh builds it there when ../shared/tools/pixie exists)";
    const fs::path dir = fs::temp_directory_path() / "tomato_frames_agree";
    fs::remove_all(dir);
    fs::create_directories(dir);
    const fs::path scene = dir / "agree.tomato";
    std::ofstream(scene)
        << "scene \"agree\" {\n  duration 0.1 fps 30\n"
           "  cloth \"sheet\" { grid 12 12 size 0.8 0.8 center -0.3 1 0 pin corners\n"
           "    integrator symplectic_euler dt 0.0005 }\n"
           "  fluid \"water\" { block min 0.2 0.6 -0.1 max 0.4 0.8 0.1 spacing 0.025\n"
           "    solver sph radius 0.05 dt 0.001 }\n"
           "  obstacle \"ball\" { sphere center 0.4 0.35 0 radius 0.2 }\n"
           "  camera { eye 0 2.2 1.8 target 0 0.6 0 fov 45 }\n"
           "  output { png 320 240 rib }\n}\n";
    const fs::path out = dir / "out";
    ASSERT_EQ(run(std::string(TOMATO_BINARY) + " run " + scene.string() + " --out " + out.string() +
                  " --frames 1 --quiet"),
              0);
    ASSERT_EQ(
        run("cd '" + out.string() + "' && '" + rndr.string() + "' frame_0001.rib >rndr.log 2>&1"),
        0);
    const Image gl = readPng(out / "frame_0001.png"), rib = readPng(out / "frame_0001_rib.png");
    ASSERT_EQ(gl.width, 320);
    ASSERT_EQ(rib.width, gl.width);
    ASSERT_EQ(rib.height, gl.height);
    // OpenGL: a pixel is covered when it differs from the background (the corner's
    // colour, which no object reaches with this camera); Pixie: when its alpha is not 0.
    const unsigned char* bg = gl.at(0, 0);
    long gl_covered = 0, rib_covered = 0, differ = 0;
    for (int y = 0; y < gl.height; ++y)
        for (int x = 0; x < gl.width; ++x) {
            const unsigned char* p = gl.at(x, y);
            const bool a =
                std::abs(p[0] - bg[0]) + std::abs(p[1] - bg[1]) + std::abs(p[2] - bg[2]) > 24;
            const bool b = rib.at(x, y)[3] > 127;
            gl_covered += a, rib_covered += b, differ += a != b;
        }
    const double n = double(gl.width) * gl.height;
    EXPECT_GT(gl_covered / n, 0.05);
    EXPECT_GT(rib_covered / n, 0.05);
    // Edges are sampled differently (4x MSAA against Pixie's filter): a few per cent.
    EXPECT_LT(differ / n, 0.03) << "OpenGL covers " << gl_covered / n << ", Pixie "
                                << rib_covered / n;
    if (!::testing::Test::HasFailure()) fs::remove_all(dir);
}
