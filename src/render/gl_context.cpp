#include "render/gl_context.h"

#include <dlfcn.h>
#include <epoxy/egl.h>
#include <epoxy/gl.h>

#include <vector>

#include "render/gl_functions.h"

namespace tomato::render {

bool glBackendByName(const std::string& word, GlBackend& out) {
    if (word == "auto")
        out = GlBackend::Auto;
    else if (word == "egl")
        out = GlBackend::Egl;
    else if (word == "osmesa")
        out = GlBackend::OsMesa;
    else
        return false;
    return true;
}

const char* glBackendName(GlBackend b) {
    switch (b) {
        case GlBackend::Egl:
            return "egl";
        case GlBackend::OsMesa:
            return "osmesa";
        default:
            return "auto";
    }
}

std::string GlContext::rendererName() const {
    const auto* s = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
    return s ? s : "unknown";
}

namespace {

// Tests force a backend to fail through this variable, to check the error path on a
// machine where every backend works.
bool disabledByEnvironment(const char* name) {
    const char* v = std::getenv("TOMATO_GL_DISABLE");
    if (!v) return false;
    const std::string s = v;
    return s == "all" || s.find(name) != std::string::npos;
}

class EglContext final : public GlContext {
  public:
    EglContext(EGLDisplay d, EGLContext c) : display_(d), context_(c) {}
    ~EglContext() override {
        eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
        eglDestroyContext(display_, context_);
        eglTerminate(display_);
    }
    GlBackend backend() const override { return GlBackend::Egl; }
    void makeCurrent() override {
        eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, context_);
    }

  private:
    EGLDisplay display_;
    EGLContext context_;
};

// Mesa's surfaceless platform needs no GPU, no display and no window system; the
// context renders only into framebuffer objects (EGL_KHR_surfaceless_context).
std::unique_ptr<GlContext> createEgl(std::string& why) {
    if (disabledByEnvironment("egl")) {
        why = "disabled by TOMATO_GL_DISABLE";
        return nullptr;
    }
    // libepoxy opens libEGL lazily; without it every EGL call would abort the process.
    if (void* h = dlopen("libEGL.so.1", RTLD_LAZY | RTLD_LOCAL)) {
        dlclose(h);
    } else {
        why = "libEGL.so.1 is not installed (Debian: libegl1, libegl-mesa0)";
        return nullptr;
    }
    if (!epoxy_has_egl_extension(EGL_NO_DISPLAY, "EGL_MESA_platform_surfaceless")) {
        why = "EGL has no EGL_MESA_platform_surfaceless (install Mesa's EGL: libegl-mesa0)";
        return nullptr;
    }
    EGLDisplay d =
        eglGetPlatformDisplayEXT(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
    EGLint major = 0, minor = 0;
    if (d == EGL_NO_DISPLAY || !eglInitialize(d, &major, &minor)) {
        why = "eglInitialize on the surfaceless platform failed";
        return nullptr;
    }
    if (!eglBindAPI(EGL_OPENGL_API)) {
        eglTerminate(d);
        why = "this EGL cannot bind desktop OpenGL";
        return nullptr;
    }
    const EGLint config_attr[] = {EGL_SURFACE_TYPE, 0, EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT,
                                  EGL_NONE};
    EGLConfig config = nullptr;
    EGLint n = 0;
    if (!eglChooseConfig(d, config_attr, &config, 1, &n) || n < 1)
        config = nullptr;  // EGL_KHR_no_config_context
    const EGLint ctx_attr[] = {EGL_CONTEXT_MAJOR_VERSION,
                               3,
                               EGL_CONTEXT_MINOR_VERSION,
                               3,
                               EGL_CONTEXT_OPENGL_PROFILE_MASK,
                               EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT,
                               EGL_NONE};
    EGLContext c =
        eglCreateContext(d, config ? config : EGL_NO_CONFIG_KHR, EGL_NO_CONTEXT, ctx_attr);
    if (c == EGL_NO_CONTEXT) {
        eglTerminate(d);
        why = "eglCreateContext gave no OpenGL 3.3 core context";
        return nullptr;
    }
    if (!eglMakeCurrent(d, EGL_NO_SURFACE, EGL_NO_SURFACE, c)) {
        eglDestroyContext(d, c);
        eglTerminate(d);
        why = "eglMakeCurrent without a surface failed";
        return nullptr;
    }
    return std::make_unique<EglContext>(d, c);
}

// OSMesa is opened with dlopen so that the binary runs where it is not installed. Its
// own GL entry points are then the ones the renderer must call; libepoxy resolves GL
// functions through the current EGL or GLX context, which OSMesa is neither of, so this
// backend points libepoxy's dispatch at OSMesa's functions (gl_functions.h) while its
// context lives.
using OSMesaContext = void*;
using CreateAttribsFn = OSMesaContext (*)(const int*, OSMesaContext);
using MakeCurrentFn = unsigned char (*)(OSMesaContext, void*, unsigned, int, int);
using DestroyFn = void (*)(OSMesaContext);
using GetProcFn = void* (*)(const char*);

// libepoxy's dispatch pointers for the functions the renderer uses, as they were
// before OSMesa took them over; put back when the OSMesa context goes.
struct SavedDispatch {
#define TOMATO_SAVE(f) decltype(epoxy_##f) s_##f = nullptr;
    TOMATO_GL_FUNCTIONS(TOMATO_SAVE)
#undef TOMATO_SAVE
};

bool pointDispatchAt(GetProcFn get, SavedDispatch& saved) {
    bool ok = true;
#define TOMATO_POINT(f)                                       \
    saved.s_##f = epoxy_##f;                                  \
    if (void* p = get(#f))                                    \
        epoxy_##f = reinterpret_cast<decltype(epoxy_##f)>(p); \
    else                                                      \
        ok = false;
    TOMATO_GL_FUNCTIONS(TOMATO_POINT)
#undef TOMATO_POINT
    return ok;
}

void restoreDispatch(const SavedDispatch& saved) {
#define TOMATO_RESTORE(f) \
    if (saved.s_##f) epoxy_##f = saved.s_##f;
    TOMATO_GL_FUNCTIONS(TOMATO_RESTORE)
#undef TOMATO_RESTORE
}
// The values of GL/osmesa.h (not included: it includes GL/gl.h, which clashes with libepoxy).
constexpr int kOsmesaFormat = 0x22, kOsmesaRgba = 0x1908, kOsmesaProfile = 0x33,
              kOsmesaCoreProfile = 0x34, kOsmesaMajor = 0x36, kOsmesaMinor = 0x37,
              kGlUnsignedByte = 0x1401;

class OsMesaContextHolder final : public GlContext {
  public:
    OsMesaContextHolder(void* lib, OSMesaContext c, DestroyFn destroy)
        : lib_(lib), ctx_(c), destroy_(destroy) {}
    ~OsMesaContextHolder() override {
        restoreDispatch(saved);
        destroy_(ctx_);
        dlclose(lib_);
    }
    GlBackend backend() const override { return GlBackend::OsMesa; }
    void makeCurrent() override { make_current(ctx_, buffer.data(), kGlUnsignedByte, 16, 16); }
    MakeCurrentFn make_current = nullptr;
    std::vector<unsigned char> buffer;  // the small colour buffer OSMesa insists on
    SavedDispatch saved;

  private:
    void* lib_;
    OSMesaContext ctx_;
    DestroyFn destroy_;
};

std::unique_ptr<GlContext> createOsMesa(std::string& why) {
    if (disabledByEnvironment("osmesa")) {
        why = "disabled by TOMATO_GL_DISABLE";
        return nullptr;
    }
    void* lib = dlopen("libOSMesa.so.8", RTLD_NOW | RTLD_GLOBAL);
    if (!lib) lib = dlopen("libOSMesa.so.6", RTLD_NOW | RTLD_GLOBAL);
    if (!lib) {
        why = "libOSMesa is not installed (Debian: libosmesa6)";
        return nullptr;
    }
    auto create = reinterpret_cast<CreateAttribsFn>(dlsym(lib, "OSMesaCreateContextAttribs"));
    auto make_current = reinterpret_cast<MakeCurrentFn>(dlsym(lib, "OSMesaMakeCurrent"));
    auto destroy = reinterpret_cast<DestroyFn>(dlsym(lib, "OSMesaDestroyContext"));
    auto get_proc = reinterpret_cast<GetProcFn>(dlsym(lib, "OSMesaGetProcAddress"));
    if (!create || !make_current || !destroy || !get_proc) {
        dlclose(lib);
        why = "libOSMesa lacks OSMesaCreateContextAttribs (needs Mesa 12 or later)";
        return nullptr;
    }
    const int attr[] = {kOsmesaFormat,
                        kOsmesaRgba,
                        kOsmesaProfile,
                        kOsmesaCoreProfile,
                        kOsmesaMajor,
                        3,
                        kOsmesaMinor,
                        3,
                        0};
    OSMesaContext c = create(attr, nullptr);
    if (!c) {
        dlclose(lib);
        why = "OSMesaCreateContextAttribs gave no OpenGL 3.3 core context";
        return nullptr;
    }
    auto holder = std::make_unique<OsMesaContextHolder>(lib, c, destroy);
    holder->buffer.assign(4 * 16 * 16, 0);
    holder->make_current = make_current;
    if (!make_current(c, holder->buffer.data(), kGlUnsignedByte, 16, 16)) {
        why = "OSMesaMakeCurrent failed";
        return nullptr;
    }
    if (!pointDispatchAt(get_proc, holder->saved) || !glGetString(GL_VERSION)) {
        why = "OSMesa lacks an OpenGL 3.3 function the renderer needs";
        return nullptr;
    }
    return holder;
}

// A context made current by its owner (the studio's widget): nothing to make or free.
class AdoptedContext final : public GlContext {
  public:
    GlBackend backend() const override { return GlBackend::Auto; }
    void makeCurrent() override {}
};

}  // namespace

std::unique_ptr<GlContext> GlContext::adoptCurrent() {
    if (!glGetString(GL_VERSION))
        throw GlUnavailableError("no OpenGL context is current to draw into");
    if (epoxy_gl_version() < 33)
        throw GlUnavailableError(
            "the current OpenGL context is " + std::to_string(epoxy_gl_version() / 10) + "." +
            std::to_string(epoxy_gl_version() % 10) + "; the renderer needs 3.3 or later");
    return std::make_unique<AdoptedContext>();
}

std::unique_ptr<GlContext> GlContext::create(GlBackend requested) {
    std::string egl_why, osmesa_why;
    if (requested == GlBackend::Egl || requested == GlBackend::Auto)
        if (auto c = createEgl(egl_why)) return c;
    if (requested == GlBackend::OsMesa || requested == GlBackend::Auto)
        if (auto c = createOsMesa(osmesa_why)) return c;
    std::string msg = "no off-screen OpenGL 3.3 context for --gl ";
    msg += glBackendName(requested);
    if (!egl_why.empty()) msg += "; egl: " + egl_why;
    if (!osmesa_why.empty()) msg += "; osmesa: " + osmesa_why;
    msg += ". Install Mesa (scripts/install-deps.sh), try another --gl, or run without --png";
    throw GlUnavailableError(msg);
}

}  // namespace tomato::render
