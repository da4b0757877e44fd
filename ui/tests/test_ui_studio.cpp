// The studio end to end, under Xvfb: the property editor's edits reach the core and
// undo, save/reload round trips, a broken file keeps the open scene, the viewport
// draws, and a vertex grabbed at its screen position is pulled toward the cursor.
// Every wait is on a condition with a generous timeout (2-core machines under load).
#include <gtest/gtest.h>

#include <QComboBox>
#include <QElapsedTimer>
#include <QLineEdit>
#include <QTemporaryDir>
#include <QTest>
#include <QTimer>
#include <cstdio>
#include <fstream>

#include "scene/scene_parser.h"
#include "scene/world.h"
#include "studio_fixture.h"

namespace {

TEST_F(StudioTest, PropertyEditorEditReachesTheCoreAndUndoRestoresIt) {
    window_->select(ObjectRef{ObjectKind::Cloth, 0});
    QLineEdit* mass = edit("mass (kg)");
    ASSERT_NE(mass, nullptr);
    EXPECT_EQ(mass->text(), "0.2");
    type(mass, "0.45");
    EXPECT_EQ(window_->document()->scene().cloths[0].material.mass, 0.45);
    EXPECT_TRUE(window_->document()->isModified());
    waitIdle();
    stepFrames(1);
    {
        auto access = sim()->lockWorld();
        ASSERT_TRUE(access);
        EXPECT_EQ(access.world->cloths()[0].cloth().material().mass, 0.45);
        EXPECT_EQ(access.world->frame(), 1);
    }
    // The integrator too: a choice field.
    auto* integrator = qobject_cast<QComboBox*>(window_->propertyEditor()->field("integrator"));
    ASSERT_NE(integrator, nullptr);
    const int rk4 = integrator->findText("rk4");
    ASSERT_GE(rk4, 0);
    integrator->setCurrentIndex(rk4);
    Q_EMIT integrator->activated(rk4);
    waitIdle();
    stepFrames(1);
    {
        auto access = sim()->lockWorld();
        ASSERT_TRUE(access);
        EXPECT_EQ(access.world->cloths()[0].cloth().settings().kind, cloth::IntegratorKind::RK4);
    }

    QUndoStack* undo = window_->document()->undoStack();
    ASSERT_EQ(undo->count(), 2);
    undo->undo();
    undo->undo();
    EXPECT_EQ(window_->document()->scene().cloths[0].material.mass, 0.2);
    EXPECT_EQ(mass->text(), "0.2");
    EXPECT_FALSE(window_->document()->isModified());
    waitIdle();
    stepFrames(1);
    {
        auto access = sim()->lockWorld();
        ASSERT_TRUE(access);
        EXPECT_EQ(access.world->cloths()[0].cloth().material().mass, 0.2);
        EXPECT_EQ(access.world->cloths()[0].cloth().settings().kind,
                  cloth::IntegratorKind::SymplecticEuler);
    }
    undo->redo();
    EXPECT_EQ(window_->document()->scene().cloths[0].material.mass, 0.45);
}

TEST_F(StudioTest, InvalidValueIsShownNextToItsFieldAndNotTaken) {
    window_->select(ObjectRef{ObjectKind::Cloth, 0});
    QLineEdit* dt = edit("dt (s)");
    ASSERT_NE(dt, nullptr);
    type(dt, "-0.001");
    const QString error = window_->propertyEditor()->errorText("dt (s)");
    EXPECT_TRUE(error.contains("dt must be > 0")) << error.toStdString();
    EXPECT_EQ(window_->document()->scene().cloths[0].integrator.dt, 0.00015);
    EXPECT_EQ(window_->document()->undoStack()->count(), 0);
    type(dt, "abc");
    EXPECT_EQ(window_->propertyEditor()->errorText("dt (s)"), "not a number");
    type(dt, "0.0001");
    EXPECT_TRUE(window_->propertyEditor()->errorText("dt (s)").isEmpty());
    EXPECT_EQ(window_->document()->scene().cloths[0].integrator.dt, 0.0001);
}

TEST_F(StudioTest, SaveAndReloadGiveAnEqualScene) {
    window_->select(ObjectRef{ObjectKind::Cloth, 0});
    type(edit("stretch (N/m)"), "3100");
    type(edit("filter lambda"), "0.25");
    ASSERT_EQ(window_->document()->undoStack()->count(), 2);
    QTemporaryDir dir;
    ASSERT_TRUE(dir.isValid());
    const QString path = dir.filePath("saved.tomato");
    ASSERT_TRUE(window_->saveAs(path)) << window_->messageText().toStdString();
    EXPECT_FALSE(window_->document()->isModified());
    const SceneDesc edited = window_->document()->scene();
    EXPECT_EQ(parseSceneFile(path.toStdString()), edited);
    EXPECT_EQ(edited.cloths[0].material.stretch, 3100);

    ASSERT_TRUE(window_->openFile(kScene));
    EXPECT_NE(window_->document()->scene(), edited);
    ASSERT_TRUE(window_->openFile(path));
    EXPECT_EQ(window_->document()->scene(), edited);
    EXPECT_EQ(window_->document()->path(), path);
    waitIdle();
}

TEST_F(StudioTest, BrokenFileShowsTheErrorAndKeepsTheOpenScene) {
    const SceneDesc before = window_->document()->scene();
    QTemporaryDir dir;
    ASSERT_TRUE(dir.isValid());
    const QString broken = dir.filePath("broken.tomato");
    std::ofstream(broken.toStdString())
        << "scene \"broken\" {\n  cloth \"c\" { grid 4 4 size 1 1 mass -2 }\n}\n";
    EXPECT_FALSE(window_->openFile(broken));
    const QString msg = window_->messageText();
    EXPECT_TRUE(msg.contains("broken.tomato:2:")) << msg.toStdString();
    EXPECT_TRUE(msg.contains("mass must be > 0")) << msg.toStdString();
    EXPECT_EQ(window_->document()->scene(), before);
    EXPECT_EQ(window_->document()->path(), kScene);
    auto access = sim()->lockWorld();
    ASSERT_TRUE(access);
    ASSERT_EQ(access.world->cloths().size(), 1u);
    EXPECT_EQ(access.world->cloths()[0].name(), "hanky");
}

TEST_F(StudioTest, ViewportDrawsTheCloth) {
    stepFrames(1);
    ViewportWidget* v = window_->viewport();
    ASSERT_TRUE(v->glError().isEmpty()) << v->glError().toStdString();
    const QImage img = v->grabFramebuffer();
    ASSERT_FALSE(img.isNull());
    // The cloth is tomato red on a light grey background: count reddish pixels.
    long long red = 0;
    for (int y = 0; y < img.height(); ++y)
        for (int x = 0; x < img.width(); ++x) {
            const QColor c = img.pixelColor(x, y);
            if (c.red() > c.green() + 40 && c.red() > c.blue() + 40) ++red;
        }
    EXPECT_GT(red, img.width() * img.height() / 200) << "the cloth is not in the picture";
    EXPECT_GT(v->framesDrawn(), 0);
}

TEST_F(StudioTest, DraggedVertexIsPulledTowardTheCursorAndItsNeighboursFollow) {
    ViewportWidget* v = window_->viewport();
    const int nx = window_->document()->scene().cloths[0].grid_nx;
    const Index grabbed = nx * (nx / 2) + nx / 2;  // near the middle, away from the pins
    Vec3 anchor;
    {
        auto access = sim()->lockWorld();
        ASSERT_TRUE(access);
        anchor = access.world->cloths()[0].cloth().positions()[grabbed];
    }
    double px = 0, py = 0;
    ASSERT_TRUE(v->currentView().project(anchor, v->width(), v->height(), px, py));
    const QPoint at(static_cast<int>(std::lround(px)), static_cast<int>(std::lround(py)));
    ASSERT_TRUE(v->rect().contains(at));
    QTest::mousePress(v, Qt::LeftButton, {}, at);
    ASSERT_TRUE(v->grabbed().has_value()) << "no vertex under the cursor";
    EXPECT_EQ(v->grabbed()->cloth, 0);
    EXPECT_EQ(v->grabbed()->vertex, grabbed);
    const QPoint to = at + QPoint(60, -40);
    QTest::mouseMove(v, to);
    const Vec3 target =
        pointUnderCursor(v->currentView(), v->width(), v->height(), to.x(), to.y(), anchor);
    ASSERT_GT((target - anchor).norm(), 0.02);

    const int frames = 4;
    stepFrames(frames);
    // The same scene run without the drag: what gravity alone does.
    World reference(window_->document()->scene());
    for (int f = 0; f < frames; ++f) reference.advanceFrame();
    const Vec3Array& free = reference.cloths()[0].cloth().positions();
    Vec3Array pulled;
    {
        auto access = sim()->lockWorld();
        ASSERT_TRUE(access);
        pulled = access.world->cloths()[0].cloth().positions();
        ASSERT_EQ(access.world->cloths()[0].cloth().forceModel().drags().size(), 1u);
    }
    const Vec3 dir = (target - anchor).normalized();
    EXPECT_LT((pulled[grabbed] - target).norm(), 0.5 * (free[grabbed] - target).norm());
    for (Index n : {grabbed - 1, grabbed + 1, grabbed - nx, grabbed + nx})
        EXPECT_GT((pulled[n] - free[n]).dot(dir), 0.3 * (target - anchor).norm())
            << "neighbour " << n << " did not follow";

    QTest::mouseRelease(v, Qt::LeftButton, {}, to);
    EXPECT_FALSE(v->grabbed().has_value());
    stepFrames(1);
    auto access = sim()->lockWorld();
    ASSERT_TRUE(access);
    EXPECT_TRUE(access.world->cloths()[0].cloth().forceModel().drags().empty());
}

TEST_F(StudioTest, RightClickPinsAVertexAndUndoUnpinsIt) {
    ViewportWidget* v = window_->viewport();
    const int nx = window_->document()->scene().cloths[0].grid_nx;
    const int vertex = nx * (nx / 2) + nx / 2;
    Vec3 start;
    {
        auto access = sim()->lockWorld();
        ASSERT_TRUE(access);
        start = access.world->cloths()[0].cloth().positions()[vertex];
    }
    double px = 0, py = 0;
    ASSERT_TRUE(v->currentView().project(start, v->width(), v->height(), px, py));
    QTest::mouseClick(v, Qt::RightButton, {},
                      QPoint(static_cast<int>(std::lround(px)), static_cast<int>(std::lround(py))));
    const ClothDesc& c = window_->document()->scene().cloths[0];
    EXPECT_EQ(c.pin_mode, PinMode::Indices);
    EXPECT_EQ(c.pins, (std::vector<int>{0, 31, vertex}));
    waitIdle();
    stepFrames(3);
    {
        auto access = sim()->lockWorld();
        ASSERT_TRUE(access);
        const auto& cloth = access.world->cloths()[0].cloth();
        EXPECT_EQ(cloth.pinned().size(), 3u);
        EXPECT_EQ(cloth.positions()[vertex], start) << "a pinned vertex does not move";
        EXPECT_LT(cloth.positions()[vertex + 3].y(), start.y() - 1e-3) << "its neighbours fall";
    }
    window_->document()->undoStack()->undo();
    EXPECT_EQ(c.pins, (std::vector<int>{0, 31}));
    waitIdle();
    stepFrames(3);
    auto access = sim()->lockWorld();
    ASSERT_TRUE(access);
    EXPECT_LT(access.world->cloths()[0].cloth().positions()[vertex].y(), start.y() - 1e-3);
}

TEST_F(StudioTest, InstabilityIsAMessageAndResetRunsAgain) {
    // Symplectic Euler at 100x the scene's dt is far past the stretch springs' limit
    // (k/m ~ 1e7 per vertex): the first frame blows up.
    window_->select(ObjectRef{ObjectKind::Cloth, 0});
    type(edit("dt (s)"), "0.015");
    waitIdle();
    const long long before = sim()->framesDone();
    sim()->step();
    ASSERT_TRUE(
        QTest::qWaitFor([&] { return window_->messageText().contains("unstable"); }, kTimeoutMs))
        << window_->messageText().toStdString();
    EXPECT_EQ(sim()->framesDone(), before);
    EXPECT_FALSE(sim()->isPlaying());
    window_->document()->undoStack()->undo();  // back to the stable dt; reloads
    waitIdle();
    stepFrames(1);
    EXPECT_EQ(sim()->frame(), 1);
    EXPECT_FALSE(window_->messageText().contains("unstable")) << "the message outlived the reset";
}

TEST_F(StudioTest, EventLoopRunsWhilePlaying) {
    // While the worker computes frames the GUI thread keeps serving its event loop: a
    // zero-interval timer ticks during frames under way (counted, not timed, so a
    // loaded machine slows it but cannot fail it).
    long long ticks = 0, ticks_while_busy = 0;
    QTimer timer;
    QObject::connect(&timer, &QTimer::timeout, [&] {
        ++ticks;
        if (sim()->isBusy()) ++ticks_while_busy;
    });
    timer.start(0);
    QElapsedTimer clock;
    clock.start();
    const long long start = sim()->framesDone();
    const long long drawn = window_->viewport()->framesDrawn();
    sim()->play();
    ASSERT_TRUE(QTest::qWaitFor([&] { return sim()->framesDone() - start >= 100; }, kTimeoutMs))
        << window_->messageText().toStdString();
    sim()->pause();
    timer.stop();
    waitIdle();
    const double seconds = clock.elapsed() / 1e3;
    // The rate is printed, not asserted: on a machine shared with builds it measures
    // the machine's load more than the studio.
    std::printf(
        "event loop: %lld ticks in %.2f s, %.1f per second (%lld while a frame was under "
        "way)\n",
        ticks, seconds, ticks / seconds, ticks_while_busy);
    EXPECT_GE(ticks_while_busy, 50);
    EXPECT_GE(sim()->frame(), 100);
    // And the viewport kept showing new frames. Qt folds the updates that arrive while a
    // paint is under way into one, so on a loaded machine (llvmpipe paints on the CPU
    // the worker shares) a paint can cover several frames: the count is bounded well
    // below 100 (measured 49 to 100).
    EXPECT_GE(window_->viewport()->framesDrawn() - drawn, 10);
}

}  // namespace
