// One frame of the render contract: the shadow pass from the light (lit shading only), then
// the main pass in the chosen shading mode, drawn by the fast pipeline or the reference one.
// Shared by tessera-render, the benchmarks and the tests.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "render/camera.h"
#include "render/draw_batches.h"
#include "render/scene_shaders.h"
#include "scene/scene.h"
#include "tessera/pipeline.h"

namespace tessera::render {

enum class Shading { lit, unlit, normal, depth };

// "lit", "unlit", "normal" or "depth", as the command line spells them.
const char* shading_name(Shading shading);

struct RenderSettings {
    int width = 1920, height = 1080;
    Shading shading = Shading::lit;
    vec3 light_dir{-0.4f, -1.0f, -0.3f};  // the direction light travels
    int shadow_map_size = 1024;           // 0: no shadows
    vec3 background{0.1f, 0.1f, 0.12f};
    bool cull_back_faces = true;  // doubleSided materials are never culled
    Filter filter = Filter::trilinear;
    CameraOptions camera;
    // What the renderer may allocate (flattened geometry, textures with mipmaps, targets),
    // checked before anything is; 0: scene::default_memory_budget(), UINT64_MAX: no limit.
    uint64_t memory_budget_bytes = 0;
    // Threads that build the textures (mipmaps) at create(); 0: the machine's hardware threads.
    int threads = 0;
    // Samples a pixel of the main pass (the contract's --msaa): 1, or 4 (MSAA 4x, resolved into
    // the picture after the pass). The shadow pass has one.
    int msaa = 1;
    // Meshes that several nodes draw are drawn with instanced draws (render::flatten_scene);
    // false flattens every copy, as a comparison.
    bool instancing = true;
};

struct FrameStats {
    DrawStats main_pass, shadow_pass;
};

class SceneRenderer {
  public:
    // Flattens the scene, makes its textures, chooses the cameras and allocates the targets.
    // The scene must pass scene::validate. Errors: invalid_argument for settings the contract
    // rejects (sizes, zero light direction, camera errors), out_of_memory.
    static Result<SceneRenderer> create(const scene::Scene& scene, const RenderSettings& settings);
    // As create, but the textures take the scene's decoded images over instead of copying them
    // (Texture::from_image(ColorImage&&)), leaving those images empty: for a scene that is not
    // drawn or saved again (tessera-render, once it has staged --save-scene).
    static Result<SceneRenderer> create_taking_images(scene::Scene& scene,
                                                      const RenderSettings& settings);

    // pipeline == nullptr draws with the reference pipeline. A frame is the shadow pass (lit
    // shading with a shadow map only) and then the main pass.
    Result<FrameStats> render(Pipeline* pipeline);
    // The frame of render() in the background: records both passes on the pipeline and
    // flushes them (Pipeline::flush), returning at once; finish_frame waits for it and returns
    // its stats. Between the two the renderer must not be changed (set_*, resize) nor its images
    // read: the pipeline is drawing them.
    Status submit_frame(Pipeline& pipeline);
    Result<FrameStats> finish_frame(Pipeline& pipeline);

    // The two passes of render(), for timing one of them alone.
    Result<DrawStats> render_shadow_pass(Pipeline* pipeline);
    Result<DrawStats> render_main_pass(Pipeline* pipeline);  // clears colour and depth first

    // Calls draw(shader, batch, state, target) for each draw of the main pass, in order, with
    // the shader (placing the batch's instances: draw it with instances_of(batch)), state and
    // target render_main_pass uses for it (it does not clear), and stops at the first error.
    // For drawing the frame's own draws another way: the shading-limit
    // benchmark captures their fragments.
    template <class DrawFn>
    Result<DrawStats> for_each_main_draw(DrawFn&& draw);

    // Changes for later frames, for an interactive viewer. Each leaves the renderer as create()
    // would have made it with the changed settings, except that the camera stays the one set.

    // Draws from `camera` (its view, projection and eye) instead of the chosen one.
    void set_camera(const ViewCamera& camera);
    // Errors: out_of_memory (a shadow map for lit shading); the renderer is then unchanged.
    Status set_shading(Shading shading);
    // 0: no shadows. Errors: invalid_argument outside [0, kMaxImageSize], out_of_memory.
    Status set_shadow_map_size(int size);
    // New targets of width x height; the camera's projection takes the new aspect ratio (its
    // field of view and clip planes stay). Errors: invalid_argument, out_of_memory.
    Status resize(int width, int height);

    // The picture: the main pass's colour target, or with msaa its resolved samples.
    const ColorImage& color() const { return settings_.msaa > 1 ? picture_ : color_; }
    const DepthImage& shadow_map() const { return shadow_; }
    const ViewCamera& camera() const { return camera_; }
    const SceneBounds& bounds() const { return flat_.bounds; }
    uint64_t triangle_count() const { return flat_.triangle_count; }
    uint64_t line_count() const { return flat_.line_count; }
    uint64_t point_count() const { return flat_.point_count; }
    const RenderSettings& settings() const { return settings_; }

  private:
    // create and create_taking_images: `take_images_from` is the scene itself, or nullptr.
    static Result<SceneRenderer> build(const scene::Scene& scene, scene::Scene* take_images_from,
                                       const RenderSettings& settings);
    // With the fast pipeline, records the draw (Pipeline::submit); finish_pass runs the pass's
    // draws together, and returns their stats (or `recorded`'s error) summed. `shader` is
    // already placed for the batch's instances (placed_for).
    template <class S>
    Result<DrawStats> draw(Pipeline* pipeline, const S& shader, const DrawBatch& batch,
                           const DrawState& state, const Framebuffer& target);
    Result<DrawStats> finish_pass(Pipeline* pipeline, Result<DrawStats> recorded);
    // The passes' clears and draws: drawn with the reference pipeline (their stats summed), or
    // recorded on the fast one (empty stats; they come from its finish()).
    Result<DrawStats> record_shadow_pass(Pipeline* pipeline);
    Result<DrawStats> record_main_pass(Pipeline* pipeline);
    Status record_frame(Pipeline& pipeline);  // both passes, for finish_frame
    template <BaseSource kSource, bool kShadowed>
    LitShader<kSource, kShadowed> lit_shader(const DrawBatch& batch) const;
    // Calls draw(shader, state, target) with the main pass's shader for `batch`.
    template <class DrawFn>
    Result<DrawStats> with_main_shader(const DrawBatch& batch, DrawFn&& draw);
    // The material's base colour: factor, texture and sampler, and the alpha mode's cutoff
    // (a MASK or BLEND material without a texture gets white_).
    BaseColor base_color(int material) const;
    Status allocate_shadow_map();
    Status allocate_targets(int width, int height);
    Status resolve_picture(Pipeline* pipeline);  // with msaa, after the main pass
    RenderSettings settings_;
    FlatScene flat_;
    std::vector<Texture> textures_;  // one per scene image, with mips
    Texture white_;                  // 1x1, for alpha materials without a texture
    std::vector<std::shared_ptr<const void>> recorded_shaders_;  // until finish_pass
    size_t shadow_draws_recorded_ =
        0;  // of a submitted frame: its first stats are the shadow pass's
    std::vector<scene::Material> materials_;
    ViewCamera camera_;
    mat4 light_view_projection_;
    ColorImage color_;
    ColorImage picture_;  // with msaa: color_ resolved
    DepthImage depth_, shadow_;
};

template <BaseSource kSource, bool kShadowed>
LitShader<kSource, kShadowed> SceneRenderer::lit_shader(const DrawBatch& batch) const {
    LitShader<kSource, kShadowed> shader;
    shader.view_projection = camera_.projection * camera_.view;
    shader.light_view_projection = light_view_projection_;
    shader.eye = camera_.render_eye();
    shader.to_light = -normalize(settings_.light_dir);
    shader.base = base_color(batch.material);
    if constexpr (kShadowed) shader.shadow_map = shadow_.as_texture();
    return shader;
}

// The state the contract gives a BLEND material's draws: src.rgb * a + dst.rgb * (1 - a) over
// what is there, the stored alpha kept (1), depth tested but not written.
inline DrawState blended(DrawState state) {
    state.depth_write = false;
    state.blend = BlendState::alpha();
    state.blend.src_alpha = BlendFactor::zero;
    state.blend.dst_alpha = BlendFactor::one;
    return state;
}

template <class DrawFn>
Result<DrawStats> SceneRenderer::with_main_shader(const DrawBatch& batch, DrawFn&& draw) {
    DrawState state;
    state.primitive = primitive_of(batch.topology);
    state.cull = settings_.cull_back_faces && !batch.double_sided ? CullMode::back : CullMode::none;
    if (batch.alpha_mode == scene::AlphaMode::blend) state = blended(state);
    const Framebuffer target{&color_, &depth_};
    const mat4 view_projection = camera_.projection * camera_.view;
    const BaseColor base = base_color(batch.material);
    const bool alpha = batch.alpha_mode != scene::AlphaMode::opaque;
    const BaseSource source = alpha                  ? BaseSource::texture_and_alpha
                              : base.texture.empty() ? BaseSource::factor
                                                     : BaseSource::texture;
    // Points and lines are not lit: lit shading shows their base colour, as unlit does.
    const Shading shading =
        settings_.shading == Shading::lit && state.primitive != Primitive::triangles
            ? Shading::unlit
            : settings_.shading;
    const auto lit = [&]<bool kShadowed>() {
        switch (source) {
            case BaseSource::factor:
                return draw(lit_shader<BaseSource::factor, kShadowed>(batch), state, target);
            case BaseSource::texture:
                return draw(lit_shader<BaseSource::texture, kShadowed>(batch), state, target);
            case BaseSource::texture_and_alpha:
                break;
        }
        return draw(lit_shader<BaseSource::texture_and_alpha, kShadowed>(batch), state, target);
    };
    switch (shading) {
        case Shading::lit:
            return shadow_.empty() ? lit.template operator()<false>()
                                   : lit.template operator()<true>();
        case Shading::unlit:
            switch (source) {
                case BaseSource::factor:
                    return draw(UnlitShader<BaseSource::factor>{view_projection, base, {}}, state,
                                target);
                case BaseSource::texture:
                    return draw(UnlitShader<BaseSource::texture>{view_projection, base, {}}, state,
                                target);
                case BaseSource::texture_and_alpha:
                    break;
            }
            return draw(UnlitShader<BaseSource::texture_and_alpha>{view_projection, base, {}},
                        state, target);
        case Shading::normal:
            if (alpha) return draw(NormalShader<true>{view_projection, base, {}}, state, target);
            return draw(NormalShader<false>{view_projection, base, {}}, state, target);
        case Shading::depth:
            if (alpha) return draw(DepthShader<true>{view_projection, base, {}}, state, target);
            return draw(DepthShader<false>{view_projection, base, {}}, state, target);
    }
    return Status{ErrorCode::invalid_argument, "unknown shading mode"};
}

template <class DrawFn>
Result<DrawStats> SceneRenderer::for_each_main_draw(DrawFn&& draw) {
    DrawStats stats;
    for (const DrawBatch& batch : flat_.batches) {
        Result<DrawStats> s = with_main_shader(
            batch, [&](const auto& shader, const DrawState& state, const Framebuffer& target) {
                return draw(placed_for(shader, batch, flat_.bounds.render_scale), batch, state,
                            target);
            });
        if (!s.ok()) return s.status();
        stats += *s;
    }
    return stats;
}

}  // namespace tessera::render
