// An OpenGL 3.3 core context with no window: EGL on Mesa's surfaceless platform
// (EGL_MESA_platform_surfaceless), else a device of EGL_EXT_platform_device, preferring Mesa's
// software device. Drawing goes to framebuffer objects; there is no default framebuffer.
#pragma once

#include <EGL/egl.h>

#include <string>

#include "tessera/status.h"

namespace tessera::gl_peer {

class GlContext {
  public:
    GlContext() = default;
    GlContext(const GlContext&) = delete;
    GlContext& operator=(const GlContext&) = delete;
    ~GlContext();

    // Initialises EGL, creates the context and makes it current on this thread. Environment
    // variables that steer Mesa (LP_NUM_THREADS, LIBGL_ALWAYS_SOFTWARE) must be set before.
    // Errors: io_error naming the step that failed (no display, no GL 3.3 core context).
    Status create();

    const std::string& renderer() const { return renderer_; }  // GL_RENDERER
    const std::string& version() const { return version_; }    // GL_VERSION
    const std::string& platform() const { return platform_; }  // the EGL platform used

  private:
    EGLDisplay display_ = EGL_NO_DISPLAY;
    EGLContext context_ = EGL_NO_CONTEXT;
    std::string renderer_, version_, platform_;
};

}  // namespace tessera::gl_peer
