#pragma once
// The viewport: draws the live World with the renderer of src/render into this
// QOpenGLWidget's framebuffer (Renderer::CurrentContext), through the orbit camera, in
// one of the display modes of display_mode.h.
// Mouse: left drag on a cloth vertex pulls it (vertex_picking.h, a drag spring the
// worker integrates), left drag elsewhere orbits, middle or shift+left pans, wheel
// zooms; a right click on a cloth vertex pins or unpins it.
#include <QOpenGLWidget>
#include <memory>
#include <optional>

#include "display_mode.h"
#include "orbit_camera.h"
#include "render/renderer.h"
#include "vertex_picking.h"

namespace tomato::studio {

class Simulation;

class ViewportWidget : public QOpenGLWidget {
    Q_OBJECT
  public:
    explicit ViewportWidget(Simulation* simulation, QWidget* parent = nullptr);
    ~ViewportWidget() override;

    OrbitCamera& camera() { return camera_; }
    // How the scene is shown (display_mode.h) and how particles are coloured (the
    // modes of `tomato run --png`).
    void setDisplayMode(DisplayMode mode);
    DisplayMode displayMode() const { return mode_; }
    void setParticleColor(ParticleColor c);
    // The view of the last frame drawn, in pixels of this widget (logical pixels).
    render::View currentView() const;
    const std::optional<PickedVertex>& grabbed() const { return grabbed_; }
    const QString& glError() const { return gl_error_; }  // empty when drawing works
    long long framesDrawn() const { return frames_drawn_; }
    // Frames the scene again: its camera, or the bounds of what it shows.
    void frameScene();
    // Frames it once the next World is loaded (a newly opened scene; an edit's reload
    // keeps the user's view).
    void frameOnNextLoad() { frame_next_load_ = true; }

  Q_SIGNALS:
    void message(const QString& text);
    // A right click on a cloth vertex: pin it, or unpin it.
    void pinToggleRequested(int cloth, int vertex);

  protected:
    void initializeGL() override;
    void paintGL() override;
    void mousePressEvent(QMouseEvent* e) override;
    void mouseMoveEvent(QMouseEvent* e) override;
    void mouseReleaseEvent(QMouseEvent* e) override;
    void wheelEvent(QWheelEvent* e) override;

  private:
    enum class Gesture { None, Orbit, Pan, Drag };
    void updateDrag(const QPointF& pos);

    Simulation* simulation_;
    std::unique_ptr<render::Renderer> renderer_;
    OrbitCamera camera_;
    QString gl_error_;
    Gesture gesture_ = Gesture::None;
    QPointF last_pos_;
    std::optional<PickedVertex> grabbed_;
    Vec3 grab_anchor_ = Vec3::Zero();
    Real drag_stiffness_ = 0;
    long long frames_drawn_ = 0;
    DisplayMode mode_ = DisplayMode::Shaded;
    ParticleColor particle_color_ = ParticleColor::Speed;
    bool frame_next_load_ = true;
};

}  // namespace tomato::studio
