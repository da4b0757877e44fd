#pragma once
// An off-screen OpenGL 3.3 core context with no display and no X server: EGL on Mesa's
// surfaceless platform first, OSMesa as the fallback, chosen at run time. The renderer
// draws into its own framebuffer objects, so the context needs no window surface.
// The studio (ui/) instead hands the renderer the context its window system made
// current (adoptCurrent), which the renderer uses but does not own.
#include <memory>
#include <string>

#include "core/error.h"

namespace tomato::render {

enum class GlBackend { Auto, Egl, OsMesa };

// "auto", "egl", "osmesa"; false for any other word.
bool glBackendByName(const std::string& word, GlBackend& out);
const char* glBackendName(GlBackend b);

// No requested backend could give a GL 3.3 core context. An InputError, so the command
// line exits 2 before it writes anything: the fix is in the environment or on the
// command line (another --gl), not in the run.
class GlUnavailableError : public InputError {
  public:
    using InputError::InputError;
};

class GlContext {
  public:
    virtual ~GlContext() = default;
    virtual GlBackend backend() const = 0;
    // Makes this context current on the calling thread again (another renderer's may
    // have been made current since). While an OSMesa context lives, libepoxy's dispatch
    // points at OSMesa, so an EGL and an OSMesa renderer must not be used side by side.
    virtual void makeCurrent() = 0;
    // The GL_RENDERER string (e.g. "llvmpipe (LLVM 15.0.6, 256 bits)").
    std::string rendererName() const;

    // Makes a context current on the calling thread, or throws GlUnavailableError whose
    // message says what each backend tried answered and what to do.
    static std::unique_ptr<GlContext> create(GlBackend requested);
    // The context current on the calling thread, made and owned by someone else (a Qt
    // QOpenGLWidget's, reached through libepoxy's GLX/EGL dispatch). makeCurrent does
    // nothing: the owner makes it current before each draw. backend() answers Auto.
    // Throws GlUnavailableError when no context is current or it is older than 3.3.
    static std::unique_ptr<GlContext> adoptCurrent();
};

}  // namespace tomato::render
