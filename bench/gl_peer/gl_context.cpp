#include "gl_context.h"

#include <EGL/eglext.h>
#include <GL/glcorearb.h>

#include <cstdio>
#include <cstring>
#include <vector>

namespace tessera::gl_peer {
namespace {

bool has_extension(const char* list, const char* name) {
    if (!list) return false;
    const size_t n = std::strlen(name);
    for (const char* p = list; (p = std::strstr(p, name)) != nullptr; p += n) {
        const bool starts = p == list || p[-1] == ' ';
        const bool ends = p[n] == '\0' || p[n] == ' ';
        if (starts && ends) return true;
    }
    return false;
}

Status fail(const std::string& what) {
    const EGLint e = eglGetError();
    if (e == EGL_SUCCESS) return {ErrorCode::io_error, what};
    char buf[32];
    std::snprintf(buf, sizeof buf, " (EGL error 0x%04x)", unsigned(e));
    return {ErrorCode::io_error, what + buf};
}

// The surfaceless platform, else the first software device (else the first device) of
// EGL_EXT_platform_device. Sets `platform` to the one used.
EGLDisplay open_display(std::string& platform) {
    const char* client = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
    auto get_platform_display = reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(
        eglGetProcAddress("eglGetPlatformDisplayEXT"));
    if (!get_platform_display) return EGL_NO_DISPLAY;
    if (has_extension(client, "EGL_MESA_platform_surfaceless")) {
        EGLDisplay d =
            get_platform_display(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
        if (d != EGL_NO_DISPLAY) {
            platform = "EGL_MESA_platform_surfaceless";
            return d;
        }
    }
    if (has_extension(client, "EGL_EXT_platform_device")) {
        auto query_devices =
            reinterpret_cast<PFNEGLQUERYDEVICESEXTPROC>(eglGetProcAddress("eglQueryDevicesEXT"));
        auto query_device_string = reinterpret_cast<PFNEGLQUERYDEVICESTRINGEXTPROC>(
            eglGetProcAddress("eglQueryDeviceStringEXT"));
        EGLint count = 0;
        if (query_devices && query_device_string && query_devices(0, nullptr, &count) &&
            count > 0) {
            std::vector<EGLDeviceEXT> devices(static_cast<size_t>(count));
            query_devices(count, devices.data(), &count);
            EGLDeviceEXT chosen = devices[0];
            for (EGLDeviceEXT dev : devices)
                if (has_extension(query_device_string(dev, EGL_EXTENSIONS),
                                  "EGL_MESA_device_software")) {
                    chosen = dev;
                    break;
                }
            EGLDisplay d = get_platform_display(EGL_PLATFORM_DEVICE_EXT, chosen, nullptr);
            if (d != EGL_NO_DISPLAY) {
                platform = "EGL_EXT_platform_device";
                return d;
            }
        }
    }
    return EGL_NO_DISPLAY;
}

}  // namespace

GlContext::~GlContext() {
    if (display_ == EGL_NO_DISPLAY) return;
    eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
    if (context_ != EGL_NO_CONTEXT) eglDestroyContext(display_, context_);
    eglTerminate(display_);
}

Status GlContext::create() {
    display_ = open_display(platform_);
    if (display_ == EGL_NO_DISPLAY)
        return fail(
            "no EGL display: neither EGL_MESA_platform_surfaceless nor EGL_EXT_platform_device "
            "gave one (apt-get install libegl-mesa0 libgl1-mesa-dri)");
    EGLint major = 0, minor = 0;
    if (!eglInitialize(display_, &major, &minor)) {
        display_ = EGL_NO_DISPLAY;
        return fail("cannot initialise the EGL display on " + platform_);
    }
    const char* extensions = eglQueryString(display_, EGL_EXTENSIONS);
    if (!has_extension(extensions, "EGL_KHR_surfaceless_context"))
        return {ErrorCode::io_error,
                "the EGL display lacks EGL_KHR_surfaceless_context, needed to draw without a "
                "window"};
    if (!eglBindAPI(EGL_OPENGL_API)) return fail("EGL cannot bind the OpenGL API");

    EGLConfig config = nullptr;  // EGL_NO_CONFIG_KHR
    if (!has_extension(extensions, "EGL_KHR_no_config_context")) {
        const EGLint wanted[] = {EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT, EGL_SURFACE_TYPE,
                                 EGL_DONT_CARE, EGL_NONE};
        EGLint n = 0;
        if (!eglChooseConfig(display_, wanted, &config, 1, &n) || n < 1)
            return fail("no EGL config for desktop OpenGL");
    }
    const EGLint attributes[] = {EGL_CONTEXT_MAJOR_VERSION,
                                 3,
                                 EGL_CONTEXT_MINOR_VERSION,
                                 3,
                                 EGL_CONTEXT_OPENGL_PROFILE_MASK,
                                 EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT,
                                 EGL_NONE};
    context_ = eglCreateContext(display_, config, EGL_NO_CONTEXT, attributes);
    if (context_ == EGL_NO_CONTEXT) return fail("no OpenGL 3.3 core context");
    if (!eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, context_))
        return fail("cannot make the OpenGL 3.3 context current");

    GLint gl_major = 0, gl_minor = 0;
    glGetIntegerv(GL_MAJOR_VERSION, &gl_major);
    glGetIntegerv(GL_MINOR_VERSION, &gl_minor);
    if (gl_major * 10 + gl_minor < 33)
        return {ErrorCode::io_error, "the OpenGL context is version " + std::to_string(gl_major) +
                                         "." + std::to_string(gl_minor) + ", not 3.3 or later"};
    const auto text = [](GLenum name) {
        const GLubyte* s = glGetString(name);
        return s ? std::string(reinterpret_cast<const char*>(s)) : std::string();
    };
    renderer_ = text(GL_RENDERER);
    version_ = text(GL_VERSION);
    return Status::success();
}

}  // namespace tessera::gl_peer
