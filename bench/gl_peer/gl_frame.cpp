#include "gl_frame.h"

#include <cstddef>
#include <cstring>
#include <limits>

#include "render/draw_batches.h"

// Orientation. GL's window row 0 is the bottom of the picture, Tessera's is the top. Reading an
// upright GL frame back bottom-up gives the same pixels except where a pixel centre lies exactly
// on a horizontal edge: llvmpipe applies its top-left rule to its own rows, which in a user
// framebuffer object are GL's rows, so upright GL owns the edges that are *bottom* edges in the
// PNG, Tessera the top ones. With options.y_down the programs negate clip y (exact in floating
// point) and treat clockwise triangles as front-facing: GL's row 0 is then the PNG's top row,
// llvmpipe's top-left rule is the contract's, and the shadow map's row 0 is the light's +y side
// exactly as in Tessera. Window x, z, w and the interpolated varyings are unchanged.

namespace tessera::gl_peer {
namespace {

static_assert(sizeof(render::RenderVertex) == 12 * sizeof(float),
              "RenderVertex is uploaded as 12 packed floats");
static_assert(sizeof(render::InstanceTransform) == 32 * sizeof(float),
              "InstanceTransform is uploaded as two packed column-major mat4s");

Status gl_failure(const std::string& what) {
    const GLenum e = glGetError();
    char buf[32];
    std::snprintf(buf, sizeof buf, " (GL error 0x%04x)", unsigned(e));
    return {ErrorCode::io_error, what + (e != GL_NO_ERROR ? std::string(buf) : std::string())};
}

std::string info_log(GLuint object, bool program) {
    GLint length = 0;
    if (program)
        glGetProgramiv(object, GL_INFO_LOG_LENGTH, &length);
    else
        glGetShaderiv(object, GL_INFO_LOG_LENGTH, &length);
    std::string log(size_t(length > 0 ? length : 1), '\0');
    if (program)
        glGetProgramInfoLog(object, GLsizei(log.size()), nullptr, log.data());
    else
        glGetShaderInfoLog(object, GLsizei(log.size()), nullptr, log.data());
    log.resize(std::strlen(log.c_str()));
    while (!log.empty() && (log.back() == '\n' || log.back() == ' ')) log.pop_back();
    for (char& c : log)
        if (c == '\n') c = ' ';  // one line on stderr
    return log;
}

Result<GLuint> compile(GLenum type, const std::string& source, const std::string& name) {
    const GLuint shader = glCreateShader(type);
    const char* text = source.c_str();
    glShaderSource(shader, 1, &text, nullptr);
    glCompileShader(shader);
    GLint ok = GL_FALSE;
    glGetShaderiv(shader, GL_COMPILE_STATUS, &ok);
    if (!ok) {
        const std::string log = info_log(shader, false);
        glDeleteShader(shader);
        return {ErrorCode::io_error, std::string("the ") + name +
                                         (type == GL_VERTEX_SHADER ? " vertex" : " fragment") +
                                         " shader does not compile: " + log};
    }
    return shader;
}

GLint wrap_mode(Wrap w) {
    switch (w) {
        case Wrap::clamp_to_edge:
            return GL_CLAMP_TO_EDGE;
        case Wrap::mirrored_repeat:
            return GL_MIRRORED_REPEAT;
        case Wrap::repeat:
        default:
            return GL_REPEAT;
    }
}

void set_matrix(GLuint program, const char* name, const mat4& m) {
    glUniformMatrix4fv(glGetUniformLocation(program, name), 1, GL_FALSE, &m.col[0].x);
}

void set_vec3(GLuint program, const char* name, const vec3& v) {
    glUniform3f(glGetUniformLocation(program, name), v.x, v.y, v.z);
}

}  // namespace

GlFrame::~GlFrame() {
    for (Batch& b : batches_) {
        glDeleteVertexArrays(1, &b.vao);
        glDeleteBuffers(1, &b.vertex_buffer);
        glDeleteBuffers(1, &b.index_buffer);
        if (b.instance_buffer) glDeleteBuffers(1, &b.instance_buffer);
    }
    if (!textures_.empty()) glDeleteTextures(GLsizei(textures_.size()), textures_.data());
    if (!samplers_.empty()) glDeleteSamplers(GLsizei(samplers_.size()), samplers_.data());
    for (const auto& [name, p] : programs_) glDeleteProgram(p.id);
    if (main_fbo_) glDeleteFramebuffers(1, &main_fbo_);
    if (color_rb_) glDeleteRenderbuffers(1, &color_rb_);
    if (depth_rb_) glDeleteRenderbuffers(1, &depth_rb_);
    if (resolve_fbo_) glDeleteFramebuffers(1, &resolve_fbo_);
    if (resolve_rb_) glDeleteRenderbuffers(1, &resolve_rb_);
    if (shadow_fbo_) glDeleteFramebuffers(1, &shadow_fbo_);
    if (shadow_texture_) glDeleteTextures(1, &shadow_texture_);
}

Result<GLuint> GlFrame::program_for(const ProgramVariant& variant) {
    ProgramVariant v = variant;
    v.y_down = options_.y_down;
    const std::string name = variant_name(v);
    Result<GLuint> vs = compile(GL_VERTEX_SHADER, vertex_source(v), name);
    if (!vs.ok()) return vs.status();
    Result<GLuint> fs = compile(GL_FRAGMENT_SHADER, fragment_source(v), name);
    if (!fs.ok()) {
        glDeleteShader(*vs);
        return fs.status();
    }
    const GLuint program = glCreateProgram();
    glAttachShader(program, *vs);
    glAttachShader(program, *fs);
    glLinkProgram(program);
    glDeleteShader(*vs);
    glDeleteShader(*fs);
    GLint ok = GL_FALSE;
    glGetProgramiv(program, GL_LINK_STATUS, &ok);
    if (!ok) {
        const std::string log = info_log(program, true);
        glDeleteProgram(program);
        return {ErrorCode::io_error, "the " + name + " program does not link: " + log};
    }
    // The uniforms that stay for the whole run.
    glUseProgram(program);
    const mat4 view_projection = v.kind == ProgramKind::shadow_depth
                                     ? light_view_projection_
                                     : camera_.projection * camera_.view;
    set_matrix(program, "u_view_projection", view_projection);
    if (v.instanced) glUniform1f(glGetUniformLocation(program, "u_render_scale"), render_scale_);
    if (v.kind == ProgramKind::lit) {
        set_matrix(program, "u_light_view_projection", light_view_projection_);
        set_vec3(program, "u_eye", camera_.render_eye());
        set_vec3(program, "u_light_dir", settings_.light_dir);
        glUniform1i(glGetUniformLocation(program, "u_shadow_map"), kShadowMapUnit);
    }
    glUniform1i(glGetUniformLocation(program, "u_base_texture"), kBaseColorUnit);
    glUseProgram(0);
    return program;
}

bool GlFrame::textured(int material) const {
    return material >= 0 && materials_[size_t(material)].base_color_image >= 0;
}

Result<GlFrame::Program> GlFrame::main_program(const Batch& b, bool shadowed) {
    ProgramKind kind = ProgramKind::lit;
    switch (settings_.shading) {
        case render::Shading::lit:
            kind = b.mode == GL_TRIANGLES ? ProgramKind::lit : ProgramKind::unlit;
            break;
        case render::Shading::unlit:
            kind = ProgramKind::unlit;
            break;
        case render::Shading::normal:
            kind = ProgramKind::normal;
            break;
        case render::Shading::depth:
            kind = ProgramKind::depth;
            break;
    }
    const bool alpha = b.alpha_mode != scene::AlphaMode::opaque;
    const bool uses_texture = kind == ProgramKind::lit || kind == ProgramKind::unlit || alpha;
    ProgramVariant variant{kind, uses_texture && textured(b.material),
                           shadowed && kind == ProgramKind::lit, alpha};
    variant.instanced = b.instance_count > 0;
    return cached_program(variant);
}

Result<GlFrame::Program> GlFrame::cached_program(const ProgramVariant& v) {
    ProgramVariant variant = v;
    variant.y_down = options_.y_down;
    const std::string name = variant_name(variant);
    if (const auto found = programs_.find(name); found != programs_.end()) return found->second;
    Result<GLuint> id = program_for(variant);
    if (!id.ok()) return id.status();
    const Program program{*id, glGetUniformLocation(*id, "u_base_factor"),
                          glGetUniformLocation(*id, "u_alpha_cutoff"),
                          glGetUniformLocation(*id, "u_alpha_floor"), variant.textured};
    programs_.emplace(name, program);
    return program;
}

void GlFrame::bind_material(const Program& p, int material) const {
    const scene::Material no_material;
    const scene::Material& m = material >= 0 ? materials_[size_t(material)] : no_material;
    if (p.base_factor >= 0) {
        const vec4& f = m.base_color_factor;
        glUniform4f(p.base_factor, f.x, f.y, f.z, f.w);
    }
    // As SceneRenderer's BaseColor: MASK discards below the cutoff and stores 1; BLEND discards
    // nothing and its alpha is the blend's.
    const bool mask = m.alpha_mode == scene::AlphaMode::mask;
    if (p.alpha_cutoff >= 0)
        glUniform1f(p.alpha_cutoff,
                    mask ? m.alpha_cutoff : -std::numeric_limits<float>::infinity());
    if (p.alpha_floor >= 0) glUniform1f(p.alpha_floor, mask ? 1.0f : 0.0f);
    if (p.textured) {
        glActiveTexture(GL_TEXTURE0 + kBaseColorUnit);
        glBindTexture(GL_TEXTURE_2D, textures_[size_t(m.base_color_image)]);
        glBindSampler(kBaseColorUnit, samplers_[size_t(material)]);
    }
}

Status GlFrame::create(const scene::Scene& scene, const render::RenderSettings& settings,
                       const GlFrameOptions& options) {
    settings_ = settings;
    options_ = options;
    render::FlatScene flat;
    try {
        flat = render::flatten_scene(scene);
        materials_ = scene.materials;
    } catch (const std::bad_alloc&) {
        return {ErrorCode::out_of_memory, "not enough memory to prepare the scene for drawing"};
    }
    triangle_count_ = flat.triangle_count;
    render_scale_ = flat.bounds.render_scale;
    Result<render::ViewCamera> camera = render::choose_view_camera(
        scene, flat.bounds, settings.camera, settings.width, settings.height);
    if (!camera.ok()) return camera.status();
    camera_ = std::move(camera.value());
    light_view_projection_ = render::light_view_projection(flat.bounds, settings.light_dir);

    GLint max_size = 0;
    glGetIntegerv(GL_MAX_RENDERBUFFER_SIZE, &max_size);
    if (settings.width > max_size || settings.height > max_size ||
        settings.shadow_map_size > max_size)
        return {ErrorCode::invalid_argument, "this GL's render targets are at most " +
                                                 std::to_string(max_size) + " pixels wide"};

    // Geometry: one vertex and index buffer per batch, uploaded once.
    for (const render::DrawBatch& db : flat.batches) {
        Batch b;
        b.index_count = GLsizei(db.indices.size());
        b.mode = db.topology == scene::Topology::lines    ? GL_LINES
                 : db.topology == scene::Topology::points ? GL_POINTS
                                                          : GL_TRIANGLES;
        b.material = db.material;
        b.double_sided = db.double_sided;
        b.alpha_mode = db.alpha_mode;
        glGenVertexArrays(1, &b.vao);
        glGenBuffers(1, &b.vertex_buffer);
        glGenBuffers(1, &b.index_buffer);
        batches_.push_back(b);
        glBindVertexArray(b.vao);
        glBindBuffer(GL_ARRAY_BUFFER, b.vertex_buffer);
        glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(db.vertices.size() * sizeof(render::RenderVertex)),
                     db.vertices.data(), GL_STATIC_DRAW);
        glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, b.index_buffer);
        glBufferData(GL_ELEMENT_ARRAY_BUFFER, GLsizeiptr(db.indices.size() * sizeof(uint32_t)),
                     db.indices.data(), GL_STATIC_DRAW);
        const GLsizei stride = sizeof(render::RenderVertex);
        const auto attribute = [&](GLuint location, GLint size, size_t offset) {
            glEnableVertexAttribArray(location);
            glVertexAttribPointer(location, size, GL_FLOAT, GL_FALSE, stride,
                                  reinterpret_cast<const void*>(offset));
        };
        attribute(kPositionLocation, 3, offsetof(render::RenderVertex, position));
        attribute(kNormalLocation, 3, offsetof(render::RenderVertex, normal));
        attribute(kUvLocation, 2, offsetof(render::RenderVertex, uv));
        attribute(kColorLocation, 4, offsetof(render::RenderVertex, color));
        if (db.instances.empty()) continue;
        // The instances' two matrices, a column an attribute location, advancing per instance.
        Batch& placed = batches_.back();
        placed.instance_count = GLsizei(db.instances.size());
        glGenBuffers(1, &placed.instance_buffer);
        glBindBuffer(GL_ARRAY_BUFFER, placed.instance_buffer);
        glBufferData(GL_ARRAY_BUFFER,
                     GLsizeiptr(db.instances.size() * sizeof(render::InstanceTransform)),
                     db.instances.data(), GL_STATIC_DRAW);
        for (int c = 0; c < 4; ++c) {
            const auto column = [&](GLuint location, size_t matrix_offset) {
                glEnableVertexAttribArray(location);
                glVertexAttribPointer(
                    location, 4, GL_FLOAT, GL_FALSE, sizeof(render::InstanceTransform),
                    reinterpret_cast<const void*>(matrix_offset + size_t(c) * sizeof(vec4)));
                glVertexAttribDivisor(location, 1);
            };
            column(GLuint(kWorldLocation + c), offsetof(render::InstanceTransform, world));
            column(GLuint(kNormalMatrixLocation + c), offsetof(render::InstanceTransform, normal));
        }
    }
    glBindVertexArray(0);

    // Textures: RGBA8, row 0 of the image uploaded first, so t = 0 is the image's top row as
    // Tessera samples it (glTF UV (0,0) = top-left). Mips only for trilinear filtering.
    const bool mips = settings.filter == Filter::trilinear;
    for (const scene::SceneImage& image : scene.images) {
        GLuint t = 0;
        glGenTextures(1, &t);
        textures_.push_back(t);
        glBindTexture(GL_TEXTURE_2D, t);
        glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
        const ColorImage& px = image.pixels;
        if (mips && options.tessera_mips) {
            Result<Texture> tex = Texture::from_image(px, true);
            if (!tex.ok()) return tex.status();
            const TextureView view = tex->view();
            for (int level = 0; level < view.level_count; ++level)
                glTexImage2D(GL_TEXTURE_2D, level, GL_RGBA8, view.levels[level].width,
                             view.levels[level].height, 0, GL_RGBA, GL_UNSIGNED_BYTE,
                             view.levels[level].texels);
            glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAX_LEVEL, view.level_count - 1);
        } else {
            glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, px.width(), px.height(), 0, GL_RGBA,
                         GL_UNSIGNED_BYTE, px.pixels().data());
            if (mips)
                glGenerateMipmap(GL_TEXTURE_2D);
            else
                glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAX_LEVEL, 0);
        }
    }
    glBindTexture(GL_TEXTURE_2D, 0);
    // Sampler objects: a scene image may be shared by materials with different wrap modes.
    for (const scene::Material& m : materials_) {
        GLuint s = 0;
        glGenSamplers(1, &s);
        samplers_.push_back(s);
        GLint min_filter = GL_LINEAR, mag_filter = GL_LINEAR;
        if (settings.filter == Filter::nearest) min_filter = mag_filter = GL_NEAREST;
        if (settings.filter == Filter::trilinear) min_filter = GL_LINEAR_MIPMAP_LINEAR;
        glSamplerParameteri(s, GL_TEXTURE_MIN_FILTER, min_filter);
        glSamplerParameteri(s, GL_TEXTURE_MAG_FILTER, mag_filter);
        glSamplerParameteri(s, GL_TEXTURE_WRAP_S, wrap_mode(m.wrap_u));
        glSamplerParameteri(s, GL_TEXTURE_WRAP_T, wrap_mode(m.wrap_v));
    }

    // Programs, compiled and linked now; llvmpipe may still JIT state variants at first draw.
    const bool shadowed = settings.shading == render::Shading::lit && settings.shadow_map_size > 0;
    for (Batch& b : batches_) {
        Result<Program> p = main_program(b, shadowed);
        if (!p.ok()) return p.status();
        b.program = *p;
        // Points, lines and blended materials cast no shadow; MASK materials cut theirs out.
        if (!shadowed || b.mode != GL_TRIANGLES || b.alpha_mode == scene::AlphaMode::blend)
            continue;
        const bool mask = b.alpha_mode == scene::AlphaMode::mask;
        ProgramVariant shadow{ProgramKind::shadow_depth, mask && textured(b.material), false, mask};
        shadow.instanced = b.instance_count > 0;
        p = cached_program(shadow);
        if (!p.ok()) return p.status();
        b.shadow_program = *p;
    }

    // The main target: RGBA8 colour, 32-bit float depth, --msaa samples a pixel (4: resolved
    // into a one-sample RGBA8 target at the end of each frame).
    const GLsizei samples = settings.msaa > 1 ? settings.msaa : 0;
    glGenFramebuffers(1, &main_fbo_);
    glGenRenderbuffers(1, &color_rb_);
    glGenRenderbuffers(1, &depth_rb_);
    glBindRenderbuffer(GL_RENDERBUFFER, color_rb_);
    glRenderbufferStorageMultisample(GL_RENDERBUFFER, samples, GL_RGBA8, settings.width,
                                     settings.height);
    glBindRenderbuffer(GL_RENDERBUFFER, depth_rb_);
    glRenderbufferStorageMultisample(GL_RENDERBUFFER, samples, GL_DEPTH_COMPONENT32F,
                                     settings.width, settings.height);
    glBindRenderbuffer(GL_RENDERBUFFER, 0);
    glBindFramebuffer(GL_FRAMEBUFFER, main_fbo_);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, color_rb_);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, depth_rb_);
    if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
        return gl_failure("the RGBA8 + DEPTH_COMPONENT32F framebuffer is not complete");
    if (samples > 0) {
        GLint got = 0;
        glBindRenderbuffer(GL_RENDERBUFFER, color_rb_);
        glGetRenderbufferParameteriv(GL_RENDERBUFFER, GL_RENDERBUFFER_SAMPLES, &got);
        if (got != samples)
            return gl_failure("asked for " + std::to_string(samples) +
                              " samples a pixel, this GL gave " + std::to_string(got));
        glGenFramebuffers(1, &resolve_fbo_);
        glGenRenderbuffers(1, &resolve_rb_);
        glBindRenderbuffer(GL_RENDERBUFFER, resolve_rb_);
        glRenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, settings.width, settings.height);
        glBindRenderbuffer(GL_RENDERBUFFER, 0);
        glBindFramebuffer(GL_FRAMEBUFFER, resolve_fbo_);
        glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER,
                                  resolve_rb_);
        if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
            return gl_failure("the resolve framebuffer is not complete");
    }

    // The shadow map: an N x N DEPTH_COMPONENT32F texture read with texelFetch.
    if (shadowed) {
        shadow_size_ = settings.shadow_map_size;
        glGenTextures(1, &shadow_texture_);
        glBindTexture(GL_TEXTURE_2D, shadow_texture_);
        glTexImage2D(GL_TEXTURE_2D, 0, GL_DEPTH_COMPONENT32F, shadow_size_, shadow_size_, 0,
                     GL_DEPTH_COMPONENT, GL_FLOAT, nullptr);
        glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
        glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
        glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAX_LEVEL, 0);
        glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_COMPARE_MODE, GL_NONE);
        glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
        glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
        glBindTexture(GL_TEXTURE_2D, 0);
        glGenFramebuffers(1, &shadow_fbo_);
        glBindFramebuffer(GL_FRAMEBUFFER, shadow_fbo_);
        glFramebufferTexture2D(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_TEXTURE_2D, shadow_texture_,
                               0);
        glDrawBuffer(GL_NONE);
        glReadBuffer(GL_NONE);
        if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
            return gl_failure("the DEPTH_COMPONENT32F shadow framebuffer is not complete");
    }
    glBindFramebuffer(GL_FRAMEBUFFER, 0);

    // Fixed state: the contract's conventions are GL's defaults, made explicit.
    glDisable(GL_DITHER);
    glDisable(GL_BLEND);
    glDisable(GL_STENCIL_TEST);
    glDisable(GL_SCISSOR_TEST);
    // On with --msaa 4 (multisampled targets), as the contract's main pass; off it does nothing.
    if (settings_.msaa > 1)
        glEnable(GL_MULTISAMPLE);
    else
        glDisable(GL_MULTISAMPLE);
    glDisable(GL_FRAMEBUFFER_SRGB);
    glEnable(GL_DEPTH_TEST);
    glDepthFunc(GL_LESS);
    glDepthMask(GL_TRUE);
    glDepthRange(0.0, 1.0);
    glClearDepth(1.0);
    glCullFace(GL_BACK);
    glFrontFace(options.y_down ? GL_CW : GL_CCW);  // counter-clockwise in the contract's view
    glPixelStorei(GL_PACK_ALIGNMENT, 4);
    if (glGetError() != GL_NO_ERROR) return gl_failure("preparing the GL frame failed");
    return Status::success();
}

void GlFrame::render() {
    if (shadow_fbo_) {
        glBindFramebuffer(GL_FRAMEBUFFER, shadow_fbo_);
        glViewport(0, 0, shadow_size_, shadow_size_);
        glDisable(GL_CULL_FACE);
        glClear(GL_DEPTH_BUFFER_BIT);
        GLuint current = 0;
        for (const Batch& b : batches_) {
            if (b.shadow_program.id == 0) continue;
            if (b.shadow_program.id != current) glUseProgram(current = b.shadow_program.id);
            bind_material(b.shadow_program, b.material);
            draw_batch(b, GL_TRIANGLES);
        }
    }
    glBindFramebuffer(GL_FRAMEBUFFER, main_fbo_);
    glViewport(0, 0, settings_.width, settings_.height);
    const vec3& bg = settings_.background;
    glClearColor(bg.x, bg.y, bg.z, 1.0f);
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    if (shadow_texture_) {
        glActiveTexture(GL_TEXTURE0 + kShadowMapUnit);
        glBindTexture(GL_TEXTURE_2D, shadow_texture_);
    }
    GLuint current = 0;
    for (const Batch& b : batches_) {
        if (settings_.cull_back_faces && !b.double_sided)
            glEnable(GL_CULL_FACE);
        else
            glDisable(GL_CULL_FACE);
        // BLEND: src.rgb * a + dst.rgb * (1 - a), the stored alpha kept, no depth writes.
        if (b.alpha_mode == scene::AlphaMode::blend) {
            glEnable(GL_BLEND);
            glBlendFuncSeparate(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA, GL_ZERO, GL_ONE);
            glDepthMask(GL_FALSE);
        } else {
            glDisable(GL_BLEND);
            glDepthMask(GL_TRUE);
        }
        const Program& p = b.program;
        if (p.id != current) glUseProgram(current = p.id);
        bind_material(p, b.material);
        draw_batch(b, b.mode);
    }
    glBindVertexArray(0);
    glDisable(GL_BLEND);
    glDepthMask(GL_TRUE);
    if (resolve_fbo_) {
        glBindFramebuffer(GL_READ_FRAMEBUFFER, main_fbo_);
        glBindFramebuffer(GL_DRAW_FRAMEBUFFER, resolve_fbo_);
        glBlitFramebuffer(0, 0, settings_.width, settings_.height, 0, 0, settings_.width,
                          settings_.height, GL_COLOR_BUFFER_BIT, GL_NEAREST);
        glBindFramebuffer(GL_FRAMEBUFFER, main_fbo_);
    }
}

void GlFrame::draw_batch(const Batch& b, GLenum mode) const {
    glBindVertexArray(b.vao);
    if (b.instance_count > 0)
        glDrawElementsInstanced(mode, b.index_count, GL_UNSIGNED_INT, nullptr, b.instance_count);
    else
        glDrawElements(mode, b.index_count, GL_UNSIGNED_INT, nullptr);
}

Result<ColorImage> GlFrame::read_color() const {
    Result<ColorImage> image = ColorImage::create(settings_.width, settings_.height);
    if (!image.ok()) return image.status();
    std::vector<Rgba8> rows(size_t(settings_.width) * size_t(settings_.height));
    glBindFramebuffer(GL_READ_FRAMEBUFFER, resolve_fbo_ ? resolve_fbo_ : main_fbo_);
    glReadBuffer(GL_COLOR_ATTACHMENT0);
    glReadPixels(0, 0, settings_.width, settings_.height, GL_RGBA, GL_UNSIGNED_BYTE, rows.data());
    if (glGetError() != GL_NO_ERROR) return gl_failure("glReadPixels failed");
    // GL row 0 first: the image's top row when drawn y-down, else its bottom row.
    for (int y = 0; y < settings_.height; ++y) {
        const int gl_row = options_.y_down ? y : settings_.height - 1 - y;
        std::memcpy(image->row(y), rows.data() + size_t(gl_row) * size_t(settings_.width),
                    size_t(settings_.width) * sizeof(Rgba8));
    }
    return image;
}

}  // namespace tessera::gl_peer
