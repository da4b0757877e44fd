// The studio's object editing under Xvfb: objects added and removed from the tree with
// undo; obstacle, light, output, emitter and linear-solver properties edited and seen
// by the World that runs; refused values shown next to their field.
#include <QTemporaryDir>

#include "scene/scene_parser.h"
#include "scene/world.h"
#include "studio_fixture.h"

namespace {

int treeItems(QTreeWidget* tree, const QString& text) {
    int n = 0;
    for (QTreeWidgetItemIterator it(tree); *it; ++it)
        if ((*it)->text(0) == text) ++n;
    return n;
}

TEST_F(StudioTest, AddAndRemoveObjectsWithUndo) {
    QUndoStack* undo = window_->document()->undoStack();
    ASSERT_TRUE(window_->addObject(ObjectKind::Obstacle));
    ASSERT_TRUE(window_->addObject(ObjectKind::Light));
    ASSERT_TRUE(window_->addObject(ObjectKind::Cloth));
    const SceneDesc& s = window_->document()->scene();
    ASSERT_EQ(s.obstacles.size(), 1u);
    EXPECT_EQ(s.obstacles[0].name, "ground");
    ASSERT_EQ(s.lights.size(), 1u);
    ASSERT_EQ(s.cloths.size(), 2u);
    EXPECT_EQ(s.cloths[1].name, "cloth");
    EXPECT_EQ(treeItems(window_->objectTree(), "obstacle \"ground\""), 1);
    EXPECT_EQ(treeItems(window_->objectTree(), "cloth \"cloth\""), 1);
    EXPECT_EQ(window_->selected(), (ObjectRef{ObjectKind::Cloth, 1}));  // the added one
    waitIdle();
    stepFrames(1);
    {
        auto access = sim()->lockWorld();
        ASSERT_TRUE(access);
        EXPECT_EQ(access.world->obstacles().size(), 1u);
        EXPECT_EQ(access.world->cloths().size(), 2u);
        EXPECT_EQ(access.world->cloths()[1].name(), "cloth");
    }
    undo->undo();  // the cloth
    EXPECT_EQ(s.cloths.size(), 1u);
    EXPECT_EQ(treeItems(window_->objectTree(), "cloth \"cloth\""), 0);
    waitIdle();
    {
        auto access = sim()->lockWorld();
        ASSERT_TRUE(access);
        EXPECT_EQ(access.world->cloths().size(), 1u);
    }
    undo->redo();
    EXPECT_EQ(s.cloths.size(), 2u);

    // Remove the obstacle from the tree; undo brings it back, selected.
    window_->select(ObjectRef{ObjectKind::Obstacle, 0});
    ASSERT_TRUE(window_->removeSelected());
    EXPECT_TRUE(s.obstacles.empty());
    EXPECT_EQ(treeItems(window_->objectTree(), "obstacle \"ground\""), 0);
    waitIdle();
    {
        auto access = sim()->lockWorld();
        ASSERT_TRUE(access);
        EXPECT_TRUE(access.world->obstacles().empty());
    }
    undo->undo();
    ASSERT_EQ(s.obstacles.size(), 1u);
    EXPECT_EQ(window_->selected(), (ObjectRef{ObjectKind::Obstacle, 0}));
    // The scene itself cannot be removed: a message, nothing changed.
    const int steps = undo->count();
    window_->select(ObjectRef{ObjectKind::Scene, 0});
    EXPECT_FALSE(window_->removeSelected());
    EXPECT_EQ(undo->count(), steps);
    while (undo->canUndo()) undo->undo();
    EXPECT_EQ(s.cloths.size(), 1u);
    EXPECT_TRUE(s.obstacles.empty());
    EXPECT_TRUE(s.lights.empty());
    waitIdle();
}

TEST_F(StudioTest, FluidWithEmittersIsAddedAndItsLastEmitterStays) {
    ASSERT_TRUE(window_->addObject(ObjectKind::Fluid));
    const SceneDesc& s = window_->document()->scene();
    ASSERT_EQ(s.fluids.size(), 1u);
    ASSERT_EQ(s.fluids[0].emitters.size(), 1u);
    waitIdle();
    Index particles = 0;
    {
        auto access = sim()->lockWorld();
        ASSERT_TRUE(access);
        ASSERT_EQ(access.world->fluids().size(), 1u);
        particles = access.world->fluids()[0].fluid->particleCount();
        EXPECT_EQ(particles, 1000);  // a 0.2 m cube at 0.02 m: 10 x 10 x 10
    }
    // A second emitter, then a bigger block in the first: the core has more particles.
    window_->select(ObjectRef{ObjectKind::Fluid, 0});
    ASSERT_TRUE(window_->addObject(ObjectKind::Emitter));
    ASSERT_EQ(s.fluids[0].emitters.size(), 2u);
    EXPECT_EQ(window_->selected(), (ObjectRef{ObjectKind::Emitter, 1}));
    ASSERT_TRUE(window_->removeSelected());
    window_->select(ObjectRef{ObjectKind::Emitter, 0});
    type(edit("max (m)"), "0.1 0.6 0.3");
    EXPECT_EQ(s.fluids[0].emitters[0].settings.max, Vec3(0.1, 0.6, 0.3));
    waitIdle();
    {
        auto access = sim()->lockWorld();
        ASSERT_TRUE(access);
        EXPECT_EQ(access.world->fluids()[0].fluid->particleCount(), 2000);
    }
    type(edit("max (m)"), "0.1 0.6");
    EXPECT_EQ(window_->propertyEditor()->errorText("max (m)"), "not three numbers (x y z)");
    type(edit("max (m)"), "-0.2 0.6 0.3");
    EXPECT_TRUE(window_->propertyEditor()->errorText("max (m)").contains("min must be < max"))
        << window_->propertyEditor()->errorText("max (m)").toStdString();
    // A spacing the fluid's radius (0.04 m) no longer fits: refused, with the fluid's
    // finding under the emitter's fields.
    type(edit("spacing (m)"), "0.001");
    EXPECT_TRUE(window_->propertyEditor()->objectErrorText().contains("1.5 to 6 times"))
        << window_->propertyEditor()->objectErrorText().toStdString();
    EXPECT_EQ(s.fluids[0].emitters[0].settings.spacing, 0.02);
    // A block becomes a nozzle where it was; saved and read, the scene is the same.
    type(edit("max (m)"), "0.1 0.6 0.1");
    choose("kind", "nozzle");
    EXPECT_EQ(s.fluids[0].emitters[0].settings.center, Vec3(0, 0.5, 0));
    EXPECT_GT(s.fluids[0].emitters[0].settings.radius, 0);
    QTemporaryDir dir;
    ASSERT_TRUE(dir.isValid());
    ASSERT_TRUE(window_->saveAs(dir.filePath("nozzle.tomato")));
    EXPECT_EQ(parseSceneFile(dir.filePath("nozzle.tomato").toStdString()), s);
    // The last emitter of a fluid cannot go: the fluid needs one.
    EXPECT_FALSE(window_->removeSelected());
    EXPECT_TRUE(window_->messageText().contains("needs at least one emitter"))
        << window_->messageText().toStdString();
    EXPECT_EQ(s.fluids[0].emitters.size(), 1u);
}

TEST_F(StudioTest, ObstacleLightOutputAndSolverPropertiesReachTheCore) {
    ASSERT_TRUE(window_->addObject(ObjectKind::Obstacle));
    // A plane becomes a sphere: the sphere's own fields replace the plane's.
    ASSERT_NE(window_->propertyEditor()->field("normal"), nullptr);
    choose("shape", "sphere");
    EXPECT_EQ(window_->propertyEditor()->field("normal"), nullptr);
    type(edit("center (m)"), "0 0.4 0");
    type(edit("radius (m)"), "-1");
    EXPECT_TRUE(window_->propertyEditor()->errorText("radius (m)").contains("radius must be > 0"));
    type(edit("radius (m)"), "0.15");
    type(edit("dynamic friction"), "0.3");
    ASSERT_TRUE(window_->addObject(ObjectKind::Light));
    type(edit("intensity"), "2.5");
    type(edit("color (r g b)"), "1 0.5 0.25");
    window_->select(ObjectRef{ObjectKind::Output, 0});
    click("PNG frames");
    type(edit("PNG width"), "320");
    type(edit("PNG height"), "0");
    EXPECT_TRUE(window_->propertyEditor()->errorText("PNG height").contains("png size"));
    window_->select(ObjectRef{ObjectKind::Cloth, 0});
    choose("integrator", "backward_euler");
    choose("linear solver", "multigrid");
    type(edit("solver tolerance"), "1e-5");
    type(edit("pins"), "0 31 5");
    type(edit("pins"), "0 x");
    EXPECT_EQ(window_->propertyEditor()->errorText("pins"), "'x' is not a vertex index");
    waitIdle();
    stepFrames(1);
    auto access = sim()->lockWorld();
    ASSERT_TRUE(access);
    const World& w = *access.world;
    ASSERT_EQ(w.obstacles().size(), 1u);
    EXPECT_EQ(w.obstacles()[0].shape, ObstacleShape::Sphere);
    EXPECT_EQ(w.obstacles()[0].center, Vec3(0, 0.4, 0));
    EXPECT_EQ(w.obstacles()[0].radius, 0.15);
    EXPECT_EQ(w.obstacles()[0].dynamic_friction, 0.3);
    EXPECT_FALSE(w.obstacles()[0].triangles.empty()) << "the sphere is tessellated";
    ASSERT_EQ(w.scene().lights.size(), 1u);
    EXPECT_EQ(w.scene().lights[0].intensity, 2.5);
    EXPECT_EQ(w.scene().lights[0].color, Vec3(1, 0.5, 0.25));
    EXPECT_TRUE(w.scene().output.png);
    EXPECT_EQ(w.scene().output.png_width, 320);
    EXPECT_EQ(w.scene().output.png_height, 480);
    const auto& cloth = w.cloths()[0].cloth();
    EXPECT_EQ(cloth.settings().kind, cloth::IntegratorKind::BackwardEuler);
    EXPECT_EQ(cloth.settings().solver, cloth::LinearSolverKind::Multigrid);
    EXPECT_EQ(cloth.settings().cg_tolerance, 1e-5);
    EXPECT_EQ(cloth.pinned().size(), 3u);
}

TEST_F(StudioTest, AnEditWhilePlayingResetsTheSimulationToFrameZero) {
    const long long start = sim()->framesDone();
    sim()->play();
    ASSERT_TRUE(QTest::qWaitFor([&] { return sim()->framesDone() - start >= 3; }, kTimeoutMs));
    window_->select(ObjectRef{ObjectKind::Cloth, 0});
    type(edit("bend (N/m)"), "25");
    waitIdle();
    EXPECT_FALSE(sim()->isPlaying());
    EXPECT_EQ(sim()->frame(), 0);
    auto access = sim()->lockWorld();
    ASSERT_TRUE(access);
    EXPECT_EQ(access.world->frame(), 0);
    EXPECT_EQ(access.world->cloths()[0].cloth().material().bend, 25);
}

TEST_F(StudioTest, ShapeSwitchUndoRestoresTheOldShapeAndItsValues) {
    ASSERT_TRUE(window_->addObject(ObjectKind::Obstacle));
    type(edit("point (m)"), "0 0.1 0");
    choose("shape", "box");
    const SceneDesc& s = window_->document()->scene();
    EXPECT_EQ(s.obstacles[0].shape, ObstacleShape::Box);
    EXPECT_LT(s.obstacles[0].min.x(), s.obstacles[0].max.x()) << "a usable box to start from";
    // What is saved reads back as the same scene: the plane's fields are gone.
    QTemporaryDir dir;
    ASSERT_TRUE(dir.isValid());
    ASSERT_TRUE(window_->saveAs(dir.filePath("box.tomato")));
    EXPECT_EQ(parseSceneFile(dir.filePath("box.tomato").toStdString()), s);
    window_->document()->undoStack()->undo();
    EXPECT_EQ(s.obstacles[0].shape, ObstacleShape::Plane);
    EXPECT_EQ(s.obstacles[0].point, Vec3(0, 0.1, 0));
    ASSERT_NE(window_->propertyEditor()->field("point (m)"), nullptr);
    EXPECT_EQ(edit("point (m)")->text(), "0 0.1 0");
    waitIdle();
}

}  // namespace
