// The studio's views under Xvfb: the display modes change the picture (wireframe is
// not the shaded picture; the fluid surface is extracted on demand and drawn), the live
// plots get a point per frame while playing, and an export writes the frames `tomato
// run` would write, in the background, and stops early on cancel with no partial file.
#include <QDir>
#include <QFile>
#include <QProgressDialog>
#include <QPushButton>
#include <QTemporaryDir>
#include <fstream>

#include "io/obj_writer.h"
#include "scene/world.h"
#include "studio_fixture.h"
#ifdef TOMATO_STUDIO_CHARTS
#include "plot_panel.h"
#endif

namespace {

// Pixels where two pictures of the same size differ.
long long differing(const QImage& a, const QImage& b) {
    long long n = 0;
    for (int y = 0; y < a.height(); ++y)
        for (int x = 0; x < a.width(); ++x)
            if (a.pixel(x, y) != b.pixel(x, y)) ++n;
    return n;
}

QImage grabIn(ViewportWidget* v, DisplayMode mode) {
    v->setDisplayMode(mode);
    return v->grabFramebuffer();
}

TEST_F(StudioTest, DisplayModesChangeThePicture) {
    stepFrames(2);
    ViewportWidget* v = window_->viewport();
    const QImage shaded = grabIn(v, DisplayMode::Shaded);
    const QImage again = grabIn(v, DisplayMode::Shaded);
    ASSERT_EQ(differing(shaded, again), 0) << "the same frame drawn twice differs";
    const long long area = static_cast<long long>(shaded.width()) * shaded.height();
    const QImage wire = grabIn(v, DisplayMode::Wireframe);
    const QImage velocity = grabIn(v, DisplayMode::Velocity);
    const QImage particles = grabIn(v, DisplayMode::Particles);
    std::printf(
        "pixels differing from shaded: wireframe %lld, velocity %lld, particles %lld of %lld\n",
        differing(shaded, wire), differing(shaded, velocity), differing(shaded, particles), area);
    // The cloth covers a good part of the picture: its filled triangles become lines
    // with the background between them.
    EXPECT_GT(differing(shaded, wire), area / 100);
    EXPECT_GT(differing(shaded, velocity), area / 100);
    EXPECT_GT(differing(shaded, particles), area / 100);
    EXPECT_GT(differing(wire, particles), area / 100);
    // Wireframe lets the background through the cloth: more light grey pixels.
    auto grey = [](const QImage& img) {
        long long n = 0;
        for (int y = 0; y < img.height(); ++y)
            for (int x = 0; x < img.width(); ++x) {
                const QColor c = img.pixelColor(x, y);
                if (std::abs(c.red() - c.green()) < 12 && std::abs(c.green() - c.blue()) < 12 &&
                    c.red() > 150)
                    ++n;
            }
        return n;
    };
    EXPECT_GT(grey(wire), grey(shaded) + area / 200);
    EXPECT_EQ(differing(shaded, grabIn(v, DisplayMode::Shaded)), 0) << "shaded again";
}

class FluidStudioTest : public StudioTest {
  protected:
    QString sceneFile() const override { return TOMATO_SOURCE_DIR "/scenes/hydrostatic.tomato"; }
};

TEST_F(FluidStudioTest, FluidSurfaceIsExtractedOnDemandAndDrawn) {
    stepFrames(1);
    ViewportWidget* v = window_->viewport();
    const QImage particles = grabIn(v, DisplayMode::Shaded);
    v->setDisplayMode(DisplayMode::Surface);
    ASSERT_TRUE(QTest::qWaitFor(
        [&] {
            auto access = sim()->lockWorld();
            return access && access.surface && !access.surface->triangles.empty();
        },
        kTimeoutMs));
    {
        auto access = sim()->lockWorld();
        EXPECT_EQ(access.world->surfaceMesh(), nullptr) << "the scene itself extracts none";
        // The liquid of the box (0.2 x 0.16 x 0.2 m of particles): the surface spans it.
        AABB box;
        for (const Vec3& p : access.surface->positions) box.expand(p);
        EXPECT_NEAR(box.size().x(), 0.2, 0.04);
        EXPECT_NEAR(box.size().z(), 0.2, 0.04);
    }
    const QImage surface = v->grabFramebuffer();
    EXPECT_GT(differing(particles, surface), particles.width() * particles.height() / 100);
    // The surface follows the frames while shown.
    stepFrames(1);
    auto access = sim()->lockWorld();
    ASSERT_TRUE(access.surface);
    v->setDisplayMode(DisplayMode::Shaded);
}

#ifdef TOMATO_STUDIO_CHARTS
TEST_F(StudioTest, PlotsReceiveAPointPerFrameWhilePlaying) {
    PlotPanel* plots = window_->plotPanel();
    ASSERT_NE(plots, nullptr);
    EXPECT_LE(plots->pointCount("kinetic energy"), 0);
    const long long start = sim()->framesDone();
    sim()->play();
    ASSERT_TRUE(QTest::qWaitFor([&] { return sim()->framesDone() - start >= 10; }, kTimeoutMs));
    sim()->pause();
    waitIdle();
    const int frames = sim()->frame();
    EXPECT_GE(frames, 10);
    EXPECT_EQ(plots->pointCount("kinetic energy"), frames);
    EXPECT_EQ(plots->pointCount("potential energy"), frames);
    EXPECT_EQ(plots->pointCount("error estimate"), frames);
    EXPECT_EQ(plots->pointCount("cloth"), frames) << "the cloth stage's time";
    EXPECT_EQ(plots->pointCount("density error"), -1) << "the scene has no fluid";
    // A reset starts them again.
    sim()->reset();
    waitIdle();
    EXPECT_EQ(plots->pointCount("kinetic energy"), 0);
}
#else
TEST(StudioPlots, BuiltWithoutQtCharts) {
    GTEST_SKIP() << "Qt6 Charts was not found: the studio has no live plots";
}
#endif

// Every file name in `dir`, sorted.
QStringList filesIn(const QString& dir) { return QDir(dir).entryList(QDir::Files, QDir::Name); }

TEST_F(StudioTest, ExportWritesTheFramesOfTomatoRun) {
    window_->select(ObjectRef{ObjectKind::Output, 0});
    click("PNG frames");
    type(edit("PNG width"), "160");
    type(edit("PNG height"), "120");
    click("RIB frames");
    QTemporaryDir dir;
    ASSERT_TRUE(dir.isValid());
    const QString out = dir.filePath("frames");
    bool finished = false, ok = false;
    QObject::connect(window_->frameExport(), &FrameExport::finished,
                     [&](bool o, bool, const QString&) { finished = true, ok = o; });
    ASSERT_TRUE(window_->exportFrames(out, 3));
    ASSERT_TRUE(window_->exportProgress()->isVisible());
    ASSERT_TRUE(QTest::qWaitFor([&] { return finished; }, kTimeoutMs));
    EXPECT_TRUE(ok) << window_->messageText().toStdString();
    EXPECT_EQ(filesIn(out),
              (QStringList{"cloth_hanky_0001.obj", "cloth_hanky_0002.obj", "cloth_hanky_0003.obj",
                           "frame_0001.png", "frame_0001.rib", "frame_0002.png", "frame_0002.rib",
                           "frame_0003.png", "frame_0003.rib"}));
    // The same bytes as the OBJ writer gives for the scene's own third frame.
    World reference(window_->document()->scene());
    for (int f = 0; f < 3; ++f) reference.advanceFrame();
    const QString expected = dir.filePath("expected.obj");
    const auto& c = reference.cloths()[0];
    io::writeObj(expected.toStdString(), c.cloth().positions(), c.cloth().triangles(), true,
                 c.name());
    QFile a(out + "/cloth_hanky_0003.obj"), b(expected);
    ASSERT_TRUE(a.open(QIODevice::ReadOnly) && b.open(QIODevice::ReadOnly));
    EXPECT_EQ(a.readAll(), b.readAll());
    QImage png(out + "/frame_0002.png");
    EXPECT_EQ(png.size(), QSize(160, 120));
    QFile rib(out + "/frame_0003.rib");
    ASSERT_TRUE(rib.open(QIODevice::ReadOnly));
    const QByteArray text = rib.readAll();
    EXPECT_TRUE(text.contains("Format 160 120")) << "the output's PNG size";
    EXPECT_TRUE(text.contains("frame_0003_rib.png"));
    EXPECT_FALSE(window_->exportProgress()->isVisible());
}

TEST_F(StudioTest, CancelledExportStopsEarlyWithWholeFramesOnly) {
    QTemporaryDir dir;
    ASSERT_TRUE(dir.isValid());
    const QString out = dir.path();
    const int total = window_->document()->scene().frameCount();  // 150
    int done = 0;
    bool finished = false, cancelled = false;
    QObject::connect(window_->frameExport(), &FrameExport::progress, [&](int d, int) { done = d; });
    QObject::connect(window_->frameExport(), &FrameExport::finished,
                     [&](bool, bool c, const QString&) { finished = true, cancelled = c; });
    ASSERT_TRUE(window_->exportFrames(out, total));
    ASSERT_TRUE(QTest::qWaitFor([&] { return done >= 2; }, kTimeoutMs));
    // The dialog's Cancel button.
    auto* button = window_->exportProgress()->findChild<QPushButton*>();
    ASSERT_NE(button, nullptr);
    QTest::mouseClick(button, Qt::LeftButton);
    ASSERT_TRUE(QTest::qWaitFor([&] { return finished; }, kTimeoutMs));
    EXPECT_TRUE(cancelled);
    const QStringList files = filesIn(out);
    std::printf("cancelled after %d of %d frames\n", int(files.size()), total);
    EXPECT_LT(files.size(), total / 2);
    EXPECT_GE(files.size(), 2);
    const int vertices = 32 * 32;
    for (int f = 1; f <= int(files.size()); ++f) {
        const QString name = QString("cloth_hanky_%1.obj").arg(f, 4, 10, QChar('0'));
        ASSERT_TRUE(files.contains(name)) << name.toStdString() << " is missing";
        // Whole: every vertex and every face.
        std::ifstream in((out + "/" + name).toStdString());
        int v = 0, faces = 0;
        for (std::string line; std::getline(in, line);) {
            if (line.rfind("v ", 0) == 0) ++v;
            if (line.rfind("f ", 0) == 0) ++faces;
        }
        EXPECT_EQ(v, vertices) << name.toStdString();
        EXPECT_EQ(faces, 2 * 31 * 31) << name.toStdString();
    }
    for (const QString& f : files) EXPECT_FALSE(f.endsWith(".tmp")) << f.toStdString();
}

}  // namespace
