#include "plot_panel.h"

#include <QChart>
#include <QChartView>
#include <QLineSeries>
#include <QTabWidget>
#include <QVBoxLayout>
#include <QValueAxis>
#include <algorithm>
#include <cmath>

#include "simulation.h"

namespace tomato::studio {

namespace {
constexpr int kMaxPoints = 20000;  // per series: a long scene keeps its first frames
}

PlotPanel::PlotPanel(Simulation* simulation, QWidget* parent)
    : QWidget(parent), simulation_(simulation) {
    auto* layout = new QVBoxLayout(this);
    layout->setContentsMargins(0, 0, 0, 0);
    tabs_ = new QTabWidget(this);
    layout->addWidget(tabs_);
    energy_ = addPlot("energy", "J");
    errors_ = addPlot("errors", "relative");
    stages_ = addPlot("stage times", "ms per frame");
    connect(simulation_, &Simulation::loaded, this, [this] { clear(); });
    connect(simulation_, &Simulation::frameDone, this, [this](int frame) {
        if (frame > 0) addPoint(simulation_->lastPoint());
    });
}

PlotPanel::Plot* PlotPanel::addPlot(const QString& title, const QString& y_label) {
    auto plot = std::make_unique<Plot>();
    plot->chart = new QChart;
    plot->chart->legend()->setAlignment(Qt::AlignRight);
    plot->chart->setMargins(QMargins(2, 2, 2, 2));
    plot->x = new QValueAxis;
    plot->x->setTitleText("t (s)");
    plot->x->setRange(0, 1);
    plot->y = new QValueAxis;
    plot->y->setTitleText(y_label);
    plot->y->setRange(0, 1);
    plot->chart->addAxis(plot->x, Qt::AlignBottom);
    plot->chart->addAxis(plot->y, Qt::AlignLeft);
    auto* view = new QChartView(plot->chart);
    view->setRenderHint(QPainter::Antialiasing);
    view->setObjectName("plot:" + title);
    tabs_->addTab(view, title);
    plots_.push_back(std::move(plot));
    return plots_.back().get();
}

QLineSeries* PlotPanel::series(Plot* plot, const QString& name) {
    if (QLineSeries* s = series_.value(name)) return s;
    auto* s = new QLineSeries;
    s->setName(name);
    plot->chart->addSeries(s);
    s->attachAxis(plot->x);
    s->attachAxis(plot->y);
    series_.insert(name, s);
    return s;
}

void PlotPanel::append(Plot* plot, const QString& name, double t, double value) {
    QLineSeries* s = series(plot, name);
    if (s->count() >= kMaxPoints || !std::isfinite(value)) return;
    s->append(t, value);
    if (plot->empty) {
        plot->y_min = plot->y_max = value;
        plot->empty = false;
    }
    plot->y_min = std::min(plot->y_min, value);
    plot->y_max = std::max(plot->y_max, value);
    const double pad = 0.05 * (plot->y_max - plot->y_min) + 1e-12;
    plot->y->setRange(plot->y_min - pad, plot->y_max + pad);
    plot->x->setRange(0, std::max(plot->x->max(), t));
}

void PlotPanel::addPoint(const FramePoint& p) {
    append(energy_, "kinetic energy", p.time, p.kinetic);
    append(energy_, "potential energy", p.time, p.potential);
    if (p.has_cloth) append(errors_, "error estimate", p.time, p.error_estimate);
    if (p.has_fluid) append(errors_, "density error", p.time, p.density_error);
    for (const auto& [name, ms] : p.stage_ms) append(stages_, name, p.time, ms);
}

int PlotPanel::pointCount(const QString& name) const {
    const QLineSeries* s = series_.value(name);
    return s ? s->count() : -1;
}

void PlotPanel::clear() {
    for (QLineSeries* s : series_) s->clear();
    for (auto& plot : plots_) {
        plot->empty = true;
        plot->x->setRange(0, 1);
        plot->y->setRange(0, 1);
    }
}

}  // namespace tomato::studio
