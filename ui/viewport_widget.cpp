#include "viewport_widget.h"

#include <QMouseEvent>
#include <QWheelEvent>

#include "simulation.h"

namespace tomato::studio {

namespace {
constexpr double kPickRadiusPx = 12;  // how far from a vertex a click still grabs it
}

ViewportWidget::ViewportWidget(Simulation* simulation, QWidget* parent)
    : QOpenGLWidget(parent), simulation_(simulation) {
    setMinimumSize(320, 240);
    setFocusPolicy(Qt::StrongFocus);
    // Keep the picture when a paint finds the World busy (an orbit while playing).
    setUpdateBehavior(QOpenGLWidget::PartialUpdate);
    // Draw each frame now, while the worker waits for its next request: a later paint
    // would find it inside the next frame and could not read the World.
    connect(simulation_, &Simulation::frameDone, this, [this] {
        if (isVisible())
            repaint();
        else
            update();
    });
    connect(simulation_, &Simulation::surfaceReady, this, [this] { update(); });
    connect(simulation_, &Simulation::loaded, this, [this] {
        if (!frame_next_load_) return;
        frame_next_load_ = false;
        frameScene();
    });
}

ViewportWidget::~ViewportWidget() {
    // The renderer's GL objects belong to this widget's context: free them while it is
    // current.
    makeCurrent();
    renderer_.reset();
    doneCurrent();
}

void ViewportWidget::frameScene() {
    auto access = simulation_->lockWorld();
    if (!access) return;
    if (access.world->scene().camera)
        camera_.lookFrom(*access.world->scene().camera);
    else
        camera_.frame(render::drawnBounds(*access.world));
    update();
}

void ViewportWidget::setDisplayMode(DisplayMode mode) {
    mode_ = mode;
    simulation_->setSurfaceShown(mode == DisplayMode::Surface);  // redraws once extracted
    update();
}

void ViewportWidget::setParticleColor(ParticleColor c) {
    particle_color_ = c;
    update();
}

render::View ViewportWidget::currentView() const {
    return camera_.view(static_cast<Real>(std::max(width(), 1)) / std::max(height(), 1));
}

void ViewportWidget::initializeGL() {
    try {
        renderer_ = std::make_unique<render::Renderer>(render::Renderer::CurrentContext{});
    } catch (const std::exception& e) {
        gl_error_ = QString("the viewport cannot draw: ") + e.what();
        Q_EMIT message(gl_error_);
    }
}

void ViewportWidget::paintGL() {
    if (!renderer_) return;
    // While the worker advances a frame the World is not ours to read: keep the
    // previous picture; frameDone asks for a new one.
    auto access = simulation_->lockWorld(/*try_only=*/true);
    if (!access) return;
    const qreal dpr = devicePixelRatioF();
    render::RenderSettings s;
    s.width = std::max(1, static_cast<int>(width() * dpr));
    s.height = std::max(1, static_cast<int>(height() * dpr));
    s.view = currentView();
    s.particle_color = particle_color_;
    applyDisplayMode(mode_, s);
    if (mode_ == DisplayMode::Surface) s.surface = access.surface;
    try {
        renderer_->renderToFramebuffer(*access.world, s, defaultFramebufferObject());
        ++frames_drawn_;
    } catch (const std::exception& e) {
        gl_error_ = QString("the viewport cannot draw: ") + e.what();
        Q_EMIT message(gl_error_);
        renderer_.reset();
    }
}

void ViewportWidget::mousePressEvent(QMouseEvent* e) {
    last_pos_ = e->position();
    const bool pan = e->button() == Qt::MiddleButton ||
                     (e->button() == Qt::LeftButton && (e->modifiers() & Qt::ShiftModifier));
    if (pan) {
        gesture_ = Gesture::Pan;
        return;
    }
    if (e->button() == Qt::RightButton) {
        std::optional<PickedVertex> pick;
        {
            auto access = simulation_->lockWorld();
            if (!access) return;
            std::vector<const Vec3Array*> cloths;
            for (const auto& c : access.world->cloths()) cloths.push_back(&c.cloth().positions());
            pick = pickVertex(currentView(), width(), height(), cloths, e->position().x(),
                              e->position().y(), kPickRadiusPx);
        }
        if (pick) Q_EMIT pinToggleRequested(pick->cloth, pick->vertex);
        return;
    }
    if (e->button() != Qt::LeftButton) return;
    gesture_ = Gesture::Orbit;
    auto access = simulation_->lockWorld();
    if (!access) return;
    std::vector<const Vec3Array*> cloths;
    for (const auto& c : access.world->cloths()) cloths.push_back(&c.cloth().positions());
    const render::View v = currentView();
    auto pick = pickVertex(v, width(), height(), cloths, e->position().x(), e->position().y(),
                           kPickRadiusPx);
    if (!pick) return;
    const auto& cloth = access.world->cloths()[pick->cloth].cloth();
    grabbed_ = pick;
    grab_anchor_ = cloth.positions()[pick->vertex];
    // As stiff as the cloth's structural springs: the vertex follows the cursor about
    // as firmly as its neighbours hold it, with no stiffer spring than the cloth's own
    // for the integrator's stability.
    drag_stiffness_ = cloth.material().stretch;
    gesture_ = Gesture::Drag;
    const QString name = QString::fromStdString(access.world->cloths()[pick->cloth].name());
    access = {};  // updateDrag hands the target to the worker, which takes the lock
    updateDrag(e->position());
    Q_EMIT message(QString("dragging vertex %1 of cloth \"%2\"").arg(pick->vertex).arg(name));
}

void ViewportWidget::updateDrag(const QPointF& pos) {
    if (!grabbed_) return;
    const Vec3 target =
        pointUnderCursor(currentView(), width(), height(), pos.x(), pos.y(), grab_anchor_);
    simulation_->setDrag(grabbed_->cloth, grabbed_->vertex, target, drag_stiffness_);
}

void ViewportWidget::mouseMoveEvent(QMouseEvent* e) {
    const QPointF d = e->position() - last_pos_;
    last_pos_ = e->position();
    switch (gesture_) {
        case Gesture::Orbit:
            camera_.orbit(d.x(), d.y());
            update();
            break;
        case Gesture::Pan:
            camera_.pan(d.x(), d.y(), height());
            update();
            break;
        case Gesture::Drag:
            updateDrag(e->position());
            break;
        case Gesture::None:
            break;
    }
}

void ViewportWidget::mouseReleaseEvent(QMouseEvent*) {
    if (gesture_ == Gesture::Drag) {
        simulation_->clearDrag();
        grabbed_.reset();
        Q_EMIT message("vertex released");
    }
    gesture_ = Gesture::None;
}

void ViewportWidget::wheelEvent(QWheelEvent* e) {
    camera_.zoom(e->angleDelta().y() / 120.0);
    update();
}

}  // namespace tomato::studio
