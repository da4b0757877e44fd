// tomato-studio [SCENE] [--screenshot PNG]: the Qt scene editor (docs/studio.md).
// --screenshot opens SCENE, lets it run a few frames, saves a picture of the whole
// window and quits (the pictures of docs/studio.md are made so, under Xvfb); --view
// and --select choose the display mode and the object shown in the property editor.
#include <QApplication>
#include <QCommandLineParser>
#include <QSurfaceFormat>
#include <QTimer>
#include <cstdio>

#include "main_window.h"

int main(int argc, char** argv) {
    // The renderer needs OpenGL 3.3 core; ask for it before any widget exists.
    QSurfaceFormat format;
    format.setVersion(3, 3);
    format.setProfile(QSurfaceFormat::CoreProfile);
    format.setDepthBufferSize(24);
    QSurfaceFormat::setDefaultFormat(format);
    QApplication app(argc, argv);
    QApplication::setOrganizationName("Tomato");
    QApplication::setApplicationName("tomato-studio");

    QCommandLineParser parser;
    parser.setApplicationDescription("Tomato's scene editor");
    parser.addHelpOption();
    parser.addPositionalArgument("scene", "a scene file (.tomato) to open");
    QCommandLineOption screenshot("screenshot", "save a picture of the window and quit", "png");
    QCommandLineOption frames("frames", "frames to run before --screenshot (default 20)", "n",
                              "20");
    QCommandLineOption display("view",
                               "display mode: shaded, wireframe, velocity colour, particles or "
                               "fluid surface",
                               "mode", "shaded");
    QCommandLineOption select("select", "the object to show, KIND:INDEX (cloth:0, obstacle:1, ...)",
                              "object");
    parser.addOption(screenshot);
    parser.addOption(frames);
    parser.addOption(display);
    parser.addOption(select);
    parser.process(app);
    using tomato::studio::DisplayMode;
    using tomato::studio::ObjectKind;
    int mode = 0;
    while (mode < int(tomato::studio::kDisplayModeNames.size()) &&
           parser.value(display) != tomato::studio::kDisplayModeNames[std::size_t(mode)])
        ++mode;
    if (mode == int(tomato::studio::kDisplayModeNames.size())) {
        std::fprintf(stderr, "tomato-studio: no display mode '%s'\n",
                     parser.value(display).toLocal8Bit().constData());
        return 2;
    }

    tomato::studio::MainWindow window;
    window.show();
    if (!parser.positionalArguments().isEmpty())
        window.openFile(parser.positionalArguments().first());
    window.viewport()->setDisplayMode(static_cast<DisplayMode>(mode));
    if (parser.isSet(select)) {
        const QStringList kinds = {"scene",    "cloth",  "fluid", "emitter",
                                   "obstacle", "camera", "light", "output"};
        const QStringList parts = parser.value(select).split(':');
        const int kind = kinds.indexOf(parts.value(0));
        if (kind >= 0)
            window.select(tomato::studio::ObjectRef{static_cast<ObjectKind>(kind),
                                                    parts.value(1, "0").toInt()});
    }
    if (parser.isSet(screenshot)) {
        const QString out = parser.value(screenshot);
        const int wanted = parser.value(frames).toInt();
        auto* sim = window.simulation();
        QObject::connect(sim, &tomato::studio::Simulation::loaded, sim, [sim] { sim->play(); });
        auto* poll = new QTimer(&window);
        QObject::connect(poll, &QTimer::timeout, &window, [&window, sim, out, wanted, poll] {
            // Wait for the scene's World, then for `wanted` frames (or the end, or a
            // failure, which stop the playing).
            if (!sim->hasWorld() && sim->framesDone() == 0 && window.messageText().isEmpty())
                return;
            if (sim->isPlaying() && sim->frame() < wanted) return;
            sim->pause();  // the frame under way, if any, still ends
            if (sim->isBusy()) return;
            poll->stop();
            window.viewport()->frameScene();  // what the scene shows now, not at frame 0
            QTimer::singleShot(300, &window, [&window, out] {
                const bool ok = window.grab().save(out);
                std::fprintf(ok ? stdout : stderr, "%s %s\n", ok ? "wrote" : "could not write",
                             out.toLocal8Bit().constData());
                QApplication::exit(ok ? 0 : 1);
            });
        });
        poll->start(50);
    }
    return app.exec();
}
