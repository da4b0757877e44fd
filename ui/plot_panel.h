#pragma once
// The live plots (Qt Charts), one tab each, against the simulated time: the kinetic
// and potential energy, the error estimate of the cloths (step doubling) and the
// density error of the fluids, and each stage's time per frame. A point per frame as
// the simulation plays; a new World (load, reset, an edit) starts them again.
// Built only when CMake finds Qt6 Charts (TOMATO_STUDIO_CHARTS).
#include <QMap>
#include <QString>
#include <QWidget>
#include <memory>
#include <vector>

class QChart;
class QLineSeries;
class QValueAxis;
class QTabWidget;

namespace tomato::studio {

class Simulation;
struct FramePoint;

class PlotPanel : public QWidget {
    Q_OBJECT
  public:
    explicit PlotPanel(Simulation* simulation, QWidget* parent = nullptr);

    // The points of series `name` ("kinetic energy", "potential energy", "error
    // estimate", "density error", or a stage's name); -1 when there is no such series.
    int pointCount(const QString& name) const;
    void clear();

  private:
    struct Plot {
        QChart* chart = nullptr;
        QValueAxis* x = nullptr;
        QValueAxis* y = nullptr;
        double y_min = 0, y_max = 0;
        bool empty = true;
    };
    Plot* addPlot(const QString& title, const QString& y_label);
    QLineSeries* series(Plot* plot, const QString& name);
    void append(Plot* plot, const QString& name, double t, double value);
    void addPoint(const FramePoint& p);

    Simulation* simulation_;
    QTabWidget* tabs_ = nullptr;
    Plot* energy_ = nullptr;
    Plot* errors_ = nullptr;
    Plot* stages_ = nullptr;
    std::vector<std::unique_ptr<Plot>> plots_;
    QMap<QString, QLineSeries*> series_;
};

}  // namespace tomato::studio
