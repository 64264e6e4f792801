#include "render/scene_renderer.h"

#include <cmath>
#include <optional>

#include "scene/memory_budget.h"
#include "scene/parallel_for.h"
#include "tessera/reference.h"

namespace tessera::render {
namespace {

Status check_settings(const RenderSettings& s) {
    if (Status st = check_image_size(s.width, s.height, "the output image"); !st.ok()) return st;
    if (s.shadow_map_size < 0 || s.shadow_map_size > kMaxImageSize)
        return {ErrorCode::invalid_argument,
                "the shadow map size must be in [0, " + std::to_string(kMaxImageSize) + "]"};
    const vec3& d = s.light_dir;
    if (!std::isfinite(d.x) || !std::isfinite(d.y) || !std::isfinite(d.z) || !(length(d) > 0.0f))
        return {ErrorCode::invalid_argument, "the light direction must be a non-zero vector"};
    if (s.msaa != 1 && s.msaa != kMultisampleCount)
        return {ErrorCode::invalid_argument,
                "--msaa must be 1 or 4 (got " + std::to_string(s.msaa) + ")"};
    return Status::success();
}

// Everything create() allocates, counted from sizes before any of it is: a scene instanced
// into 1e9 triangles is refused with a message, not found out by the allocator (or a
// container's OOM killer) half-way.
Status check_memory(const scene::Scene& scene, const RenderSettings& s) {
    scene::MemoryBudget budget(s.memory_budget_bytes);
    const FlatSceneSize flat = flat_scene_size(scene, s.instancing);
    if (Status st =
            budget.charge(flat.bytes, "drawing the scene's " + std::to_string(flat.triangles) +
                                          " triangles (after instancing)");
        !st.ok())
        return st;
    uint64_t textures = 0;
    for (const scene::SceneImage& image : scene.images)  // a mip chain adds a third
        textures += uint64_t(image.pixels.width()) * uint64_t(image.pixels.height()) * 4 * 4 / 3;
    if (Status st = budget.charge(textures, "the scene's textures with their mipmaps"); !st.ok())
        return st;
    // Colour and depth of msaa samples a pixel, and the resolved picture.
    const uint64_t pixels = uint64_t(s.width) * uint64_t(s.height);
    const uint64_t targets = pixels * 8 * uint64_t(s.msaa) + (s.msaa > 1 ? pixels * 4 : 0) +
                             uint64_t(s.shadow_map_size) * uint64_t(s.shadow_map_size) * 4;
    return budget.charge(targets, "the colour, depth and shadow targets");
}

}  // namespace

const char* shading_name(Shading s) {
    switch (s) {
        case Shading::lit:
            return "lit";
        case Shading::unlit:
            return "unlit";
        case Shading::normal:
            return "normal";
        case Shading::depth:
            return "depth";
    }
    return "?";
}

Result<SceneRenderer> SceneRenderer::create(const scene::Scene& scene,
                                            const RenderSettings& settings) {
    return build(scene, nullptr, settings);
}

Result<SceneRenderer> SceneRenderer::create_taking_images(scene::Scene& scene,
                                                          const RenderSettings& settings) {
    return build(scene, &scene, settings);
}

Result<SceneRenderer> SceneRenderer::build(const scene::Scene& scene,
                                           scene::Scene* take_images_from,
                                           const RenderSettings& settings) {
    if (Status s = check_settings(settings); !s.ok()) return s;
    if (Status s = check_memory(scene, settings); !s.ok()) return s;
    SceneRenderer r;
    r.settings_ = settings;
    r.settings_.light_dir = usable_direction(settings.light_dir);  // the shaders normalise it
    try {
        r.flat_ = flatten_scene(scene, settings.instancing);
        r.materials_ = scene.materials;
        // Mipmaps on several threads, one texture each at a time, kept in scene order.
        std::vector<std::optional<Result<Texture>>> textures(scene.images.size());
        scene::parallel_for(textures.size(), settings.threads, [&](size_t i) {
            try {
                textures[i] =
                    take_images_from
                        ? Texture::from_image(std::move(take_images_from->images[i].pixels), true)
                        : Texture::from_image(scene.images[i].pixels, true);
            } catch (const std::bad_alloc&) {
                textures[i].reset();
            }
        });
        for (std::optional<Result<Texture>>& t : textures) {
            if (!t) throw std::bad_alloc();
            if (!t->ok()) return t->status();
            r.textures_.push_back(std::move(t->value()));
        }
        Result<ColorImage> white = ColorImage::create(1, 1);
        if (!white.ok()) return white.status();
        white->at(0, 0) = {255, 255, 255, 255};
        Result<Texture> white_texture = Texture::from_image(*white, false);
        if (!white_texture.ok()) return white_texture.status();
        r.white_ = std::move(white_texture.value());
    } catch (const std::bad_alloc&) {
        return {ErrorCode::out_of_memory, "not enough memory to prepare the scene for drawing"};
    }
    Result<ViewCamera> camera =
        choose_view_camera(scene, r.flat_.bounds, settings.camera, settings.width, settings.height);
    if (!camera.ok()) return camera.status();
    r.camera_ = std::move(camera.value());
    r.light_view_projection_ = light_view_projection(r.flat_.bounds, settings.light_dir);

    if (Status s = r.allocate_targets(settings.width, settings.height); !s.ok()) return s;
    if (Status s = r.allocate_shadow_map(); !s.ok()) return s;
    return r;
}

Status SceneRenderer::allocate_targets(int width, int height) {
    const int samples = settings_.msaa;
    Result<ColorImage> color = ColorImage::create(width, height, samples);
    if (!color.ok()) return color.status();
    Result<DepthImage> depth = DepthImage::create(width, height, samples);
    if (!depth.ok()) return depth.status();
    ColorImage picture;
    if (samples > 1) {
        Result<ColorImage> made = ColorImage::create(width, height);
        if (!made.ok()) return made.status();
        picture = std::move(made.value());
    }
    color_ = std::move(color.value());
    depth_ = std::move(depth.value());
    picture_ = std::move(picture);
    return Status::success();
}

// On the pipeline's workers when there is one.
Status SceneRenderer::resolve_picture(Pipeline* pipeline) {
    if (settings_.msaa == 1) return Status::success();
    return pipeline ? pipeline->resolve(color_, picture_) : resolve(color_, picture_);
}

// The shadow map the settings ask for: one for lit shading with a size, else none.
Status SceneRenderer::allocate_shadow_map() {
    const int n = settings_.shading == Shading::lit ? settings_.shadow_map_size : 0;
    if (n == 0) {
        shadow_ = DepthImage();
        return Status::success();
    }
    if (shadow_.width() == n) return Status::success();
    Result<DepthImage> shadow = DepthImage::create(n, n);
    if (!shadow.ok()) return shadow.status();
    shadow_ = std::move(shadow.value());
    return Status::success();
}

void SceneRenderer::set_camera(const ViewCamera& camera) {
    camera_.view = camera.view;
    camera_.projection = camera.projection;
    camera_.eye = camera.eye;
    camera_.fov_degrees = camera.fov_degrees;
    camera_.near_z = camera.near_z;
    camera_.far_z = camera.far_z;
    camera_.render_scale = camera.render_scale;
}

Status SceneRenderer::set_shading(Shading shading) {
    const RenderSettings before = settings_;
    settings_.shading = shading;
    Status s = allocate_shadow_map();
    if (!s.ok()) settings_ = before;
    return s;
}

Status SceneRenderer::set_shadow_map_size(int size) {
    RenderSettings changed = settings_;
    changed.shadow_map_size = size;
    if (Status s = check_settings(changed); !s.ok()) return s;
    const RenderSettings before = settings_;
    settings_ = changed;
    Status s = allocate_shadow_map();
    if (!s.ok()) settings_ = before;
    return s;
}

Status SceneRenderer::resize(int width, int height) {
    if (Status s = check_image_size(width, height, "the output image"); !s.ok()) return s;
    if (Status s = allocate_targets(width, height); !s.ok()) return s;
    settings_.width = width;
    settings_.height = height;
    camera_.projection = camera_projection(camera_, float(width) / float(height));
    return Status::success();
}

template <class S>
Result<DrawStats> SceneRenderer::draw(Pipeline* pipeline, const S& shader, const DrawBatch& batch,
                                      const DrawState& state, const Framebuffer& target) {
    const std::span<const RenderVertex> vertices(batch.vertices);
    const std::span<const uint32_t> indices(batch.indices);
    const Instances instances = instances_of(batch);
    if (!pipeline) return reference::draw(shader, vertices, indices, instances, state, target);
    // Recorded, to run with the pass's other draws at finish_pass: a copy of the shader lives
    // until then. The stats come from finish_pass.
    auto held = std::make_shared<const S>(shader);
    recorded_shaders_.push_back(held);
    if (Status s = pipeline->submit(*held, vertices, indices, instances, state, target); !s.ok())
        return s;
    return DrawStats{};
}

Result<DrawStats> SceneRenderer::finish_pass(Pipeline* pipeline, Result<DrawStats> recorded) {
    if (!pipeline) return recorded;
    // Run even after an error: the draws recorded before it are valid, and none may outlive
    // the shaders held for them.
    Result<std::vector<DrawStats>> done = pipeline->finish();
    recorded_shaders_.clear();
    if (!recorded.ok()) return recorded.status();
    if (!done.ok()) return done.status();
    DrawStats stats;
    for (const DrawStats& s : *done) stats += s;
    return stats;
}

BaseColor SceneRenderer::base_color(int material) const {
    BaseColor base;
    base.sampler.filter = settings_.filter;
    if (material < 0) return base;
    const scene::Material& m = materials_[size_t(material)];
    base.factor = m.base_color_factor;
    base.sampler.wrap_u = m.wrap_u;
    base.sampler.wrap_v = m.wrap_v;
    if (m.base_color_image >= 0) base.texture = textures_[size_t(m.base_color_image)].view();
    if (m.alpha_mode == scene::AlphaMode::opaque) return base;
    if (m.alpha_mode == scene::AlphaMode::mask) {
        base.alpha_cutoff = m.alpha_cutoff;
        base.alpha_floor = 1.0f;
    }
    if (base.texture.empty()) {
        // Its one texel, exactly 1 with nearest filtering, leaves the factor and colour as they
        // are.
        base.texture = white_.view();
        base.sampler.filter = Filter::nearest;
    }
    return base;
}

Result<DrawStats> SceneRenderer::record_shadow_pass(Pipeline* pipeline) {
    DrawStats stats;
    if (shadow_.empty()) return stats;
    const Framebuffer shadow_target{nullptr, &shadow_};
    if (pipeline) {
        if (Status s = pipeline->submit_clear(shadow_target, vec4(), 1.0f); !s.ok()) return s;
    } else {
        shadow_.clear(1.0f);
    }
    DrawState state;
    state.cull = CullMode::none;
    state.color_write = false;
    for (const DrawBatch& batch : flat_.batches) {
        // Points, lines and blended materials cast none.
        if (batch.topology != scene::Topology::triangles ||
            batch.alpha_mode == scene::AlphaMode::blend)
            continue;
        const float scale = flat_.bounds.render_scale;
        Result<DrawStats> s =
            batch.alpha_mode == scene::AlphaMode::mask
                ? draw(pipeline,
                       placed_for(
                           DepthOnlyShader<true>{
                               light_view_projection_, base_color(batch.material), {}},
                           batch, scale),
                       batch, state, shadow_target)
                : draw(pipeline,
                       placed_for(DepthOnlyShader<false>{light_view_projection_, {}, {}}, batch,
                                  scale),
                       batch, state, shadow_target);
        if (!s.ok()) return s.status();
        stats += *s;
    }
    return stats;
}

Result<DrawStats> SceneRenderer::record_main_pass(Pipeline* pipeline) {
    const vec3& bg = settings_.background;
    const vec4 background(bg.x, bg.y, bg.z, 1.0f);
    if (pipeline) {
        if (Status s = pipeline->submit_clear(Framebuffer{&color_, &depth_}, background, 1.0f);
            !s.ok())
            return s;
    } else {
        color_.clear(background);
        depth_.clear(1.0f);
    }
    return for_each_main_draw(
        [&](const auto& shader, const DrawBatch& batch, const DrawState& state,
            const Framebuffer& target) { return draw(pipeline, shader, batch, state, target); });
}

Result<DrawStats> SceneRenderer::render_shadow_pass(Pipeline* pipeline) {
    return finish_pass(pipeline, record_shadow_pass(pipeline));
}

Result<DrawStats> SceneRenderer::render_main_pass(Pipeline* pipeline) {
    Result<DrawStats> done = finish_pass(pipeline, record_main_pass(pipeline));
    if (done.ok())
        if (Status s = resolve_picture(pipeline); !s.ok()) return s;
    return done;
}

Status SceneRenderer::record_frame(Pipeline& pipeline) {
    Result<DrawStats> shadow = record_shadow_pass(&pipeline);
    shadow_draws_recorded_ = recorded_shaders_.size();
    if (shadow.ok()) shadow = record_main_pass(&pipeline);
    if (!shadow.ok()) return finish_pass(&pipeline, shadow.status()).status();
    return Status::success();
}

Status SceneRenderer::submit_frame(Pipeline& pipeline) {
    if (Status s = record_frame(pipeline); !s.ok()) return s;
    pipeline.flush();
    return Status::success();
}

Result<FrameStats> SceneRenderer::finish_frame(Pipeline& pipeline) {
    Result<std::vector<DrawStats>> done = pipeline.finish();
    recorded_shaders_.clear();
    if (!done.ok()) return done.status();
    FrameStats stats;
    for (size_t i = 0; i < done->size(); ++i)
        (i < shadow_draws_recorded_ ? stats.shadow_pass : stats.main_pass) += (*done)[i];
    if (Status s = resolve_picture(&pipeline); !s.ok()) return s;
    return stats;
}

Result<FrameStats> SceneRenderer::render(Pipeline* pipeline) {
    if (pipeline) {
        // Recorded as one submission (the main pass waits for the shadow map it samples) and
        // run here at finish, the caller as worker 0.
        if (Status s = record_frame(*pipeline); !s.ok()) return s;
        return finish_frame(*pipeline);
    }
    FrameStats stats;
    Result<DrawStats> shadow = render_shadow_pass(nullptr);
    if (!shadow.ok()) return shadow.status();
    stats.shadow_pass = *shadow;
    Result<DrawStats> main = render_main_pass(nullptr);
    if (!main.ok()) return main.status();
    stats.main_pass = *main;
    return stats;
}

}  // namespace tessera::render
