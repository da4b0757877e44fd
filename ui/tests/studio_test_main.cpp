// main() of the studio's tests: a QApplication on a display (ctest starts them under
// xvfb-run), or exit status 77, which ctest reports as skipped, when there is none.
#include <gtest/gtest.h>

#include <QApplication>
#include <QStandardPaths>
#include <QSurfaceFormat>
#include <cstdio>
#include <cstdlib>

int main(int argc, char** argv) {
    auto set = [](const char* name) {
        const char* v = std::getenv(name);
        return v && *v;
    };
    if (!set("DISPLAY") && !set("WAYLAND_DISPLAY")) {
        std::printf(
            "SKIPPED: no display for the studio's QOpenGLWidget (Qt's offscreen platform "
            "cannot host one); install xvfb (scripts/install-deps.sh) so ctest runs this "
            "test under xvfb-run\n");
        return 77;
    }
    QSurfaceFormat format;
    format.setVersion(3, 3);
    format.setProfile(QSurfaceFormat::CoreProfile);
    format.setDepthBufferSize(24);
    QSurfaceFormat::setDefaultFormat(format);
    QStandardPaths::setTestModeEnabled(true);  // QSettings (recent files) out of the user's
    QApplication app(argc, argv);
    QApplication::setOrganizationName("TomatoTests");
    QApplication::setApplicationName("tomato-studio-tests");
    ::testing::InitGoogleTest(&argc, argv);
    return RUN_ALL_TESTS();
}
