// One frame of the render contract in OpenGL 3.3 core, mirroring render::SceneRenderer: the
// shadow pass from the light (lit shading with a shadow map only), then the main pass into an
// RGBA8 + DEPTH_COMPONENT32F framebuffer object. Geometry, textures and programs are created
// once; render() only issues the passes.
#pragma once

#include <GL/glcorearb.h>

#include <map>
#include <string>
#include <vector>

#include "gl_shaders.h"
#include "render/scene_renderer.h"
#include "scene/scene.h"

namespace tessera::gl_peer {

struct GlFrameOptions {
    // Draw with clip y negated and front faces clockwise, so that GL's row 0 is the image's
    // top row and its top-left fill rule is the contract's (see gl_frame.cpp).
    bool y_down = true;
    // Trilinear mip levels: Tessera's own chain (the exact, correctly rounded box filter of
    // Texture::from_image) uploaded level by level, so that both sample the same texels; else
    // glGenerateMipmap, whose levels differ by rounding that compounds down the chain (on the
    // demo floor: 90% of pixels within 1 instead of 98.6%). Not part of the frame either way.
    bool tessera_mips = true;
};

class GlFrame {
  public:
    GlFrame() = default;
    GlFrame(const GlFrame&) = delete;
    GlFrame& operator=(const GlFrame&) = delete;
    ~GlFrame();

    // Needs a current GL context. Errors: invalid_argument (sizes GL cannot hold), io_error
    // (a shader that does not compile or link, an incomplete framebuffer, a GL error).
    Status create(const scene::Scene& scene, const render::RenderSettings& settings,
                  const GlFrameOptions& options = {});

    // Issues the shadow and main passes; does not wait for them (call glFinish()).
    void render();

    // The main pass's colour, row 0 on top (waits for the frame).
    Result<ColorImage> read_color() const;

    const render::ViewCamera& camera() const { return camera_; }
    uint64_t triangle_count() const { return triangle_count_; }

  private:
    struct Program {
        GLuint id = 0;
        GLint base_factor = -1, alpha_cutoff = -1, alpha_floor = -1;
        bool textured = false;  // samples the base colour texture
    };
    struct Batch {
        GLuint vao = 0, vertex_buffer = 0, index_buffer = 0;
        GLuint instance_buffer = 0;  // an instanced batch's InstanceTransforms
        GLsizei index_count = 0;
        GLsizei instance_count = 0;  // 0: not instanced
        GLenum mode = GL_TRIANGLES;  // GL_LINES and GL_POINTS for lines and points
        int material = -1;
        bool double_sided = false;
        scene::AlphaMode alpha_mode = scene::AlphaMode::opaque;
        Program program;         // of the main pass
        Program shadow_program;  // of the shadow pass (id 0: casts no shadow)
    };

    Result<GLuint> program_for(const ProgramVariant& v);
    // The main pass's program for `b` (compiled on first use): points and lines are unlit in
    // lit shading, as in SceneRenderer.
    Result<Program> main_program(const Batch& b, bool shadowed);
    // A program of `variant`, compiled on first use.
    Result<Program> cached_program(const ProgramVariant& variant);
    // The material's base colour uniforms and texture, for a program that reads them.
    void bind_material(const Program& p, int material) const;
    bool textured(int material) const;
    void draw_batch(const Batch& b, GLenum mode) const;  // instanced or not
    render::RenderSettings settings_;
    GlFrameOptions options_;
    render::ViewCamera camera_;
    mat4 light_view_projection_;
    uint64_t triangle_count_ = 0;
    float render_scale_ = 1.0f;  // SceneBounds::render_scale, for instanced batches
    std::vector<scene::Material> materials_;
    std::vector<Batch> batches_;
    std::vector<GLuint> textures_;             // one per scene image
    std::vector<GLuint> samplers_;             // one per material (filter + its wrap modes)
    std::map<std::string, Program> programs_;  // by variant name
    GLuint main_fbo_ = 0, color_rb_ = 0, depth_rb_ = 0;
    // With --msaa 4, main_fbo_ is multisampled and each frame ends resolved into this one.
    GLuint resolve_fbo_ = 0, resolve_rb_ = 0;
    GLuint shadow_fbo_ = 0, shadow_texture_ = 0;
    int shadow_size_ = 0;
};

}  // namespace tessera::gl_peer
