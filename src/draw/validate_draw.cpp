#include <cmath>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "tessera/kernel/validate_draw.h"

namespace tessera::detail {

Status validate_target(const Framebuffer& target, const char* what, int& width, int& height) {
    const std::string w = what;
    struct Image {
        std::string name;
        bool present, empty;
        int width, height, samples;
        bool stencil = false;
    };
    auto image = [](std::string name, const auto* i, int samples) {
        return Image{std::move(name),    i != nullptr,        i && i->empty(),
                     i ? i->width() : 0, i ? i->height() : 0, samples};
    };
    if (target.color && target.colors[0].present())
        return {ErrorCode::invalid_argument,
                w + ": colour target 0 is given twice (Framebuffer::color and colors[0])"};
    std::vector<Image> images;
    for (int t = 0; t < kMaxColorTargets; ++t) {
        const ColorTarget c = target.color_target(t);
        if (!c.present()) continue;
        for (int u = 0; u < t; ++u)
            if (target.color_target(u) == c)
                return {ErrorCode::invalid_argument, w + ": colour targets " + std::to_string(u) +
                                                         " and " + std::to_string(t) +
                                                         " are the same image"};
        // A single target keeps its old name in messages.
        const std::string name = t == 0 && !target.color_target(1).present()
                                     ? std::string("colour")
                                     : "colour " + std::to_string(t);
        images.push_back(Image{name, true, c.empty(), c.width(), c.height(), c.samples()});
    }
    images.push_back(image("depth", target.depth, target.depth ? target.depth->samples() : 1));
    Image stencil = image("stencil", target.stencil, 1);
    stencil.stencil = true;
    images.push_back(stencil);
    const Image* first = nullptr;
    for (const Image& i : images) {
        if (!i.present) continue;
        if (i.empty)
            return {ErrorCode::invalid_argument,
                    w + ": the " + i.name + " target is an empty image"};
        if (!first) {
            first = &i;
        } else if (i.width != first->width || i.height != first->height) {
            return {ErrorCode::mismatch,
                    w + ": " + first->name + " target is " + std::to_string(first->width) + "x" +
                        std::to_string(first->height) + " but " + i.name + " target is " +
                        std::to_string(i.width) + "x" + std::to_string(i.height)};
        } else if (i.samples != first->samples) {
            if (i.stencil)  // the stencil image, after a multisampled one
                return {ErrorCode::invalid_argument,
                        w + ": a stencil image cannot be used with multisampled targets (stencil "
                            "has one sample a pixel; multisampled stencil is not supported)"};
            return {ErrorCode::mismatch, w + ": " + first->name + " target has " +
                                             std::to_string(first->samples) +
                                             " samples a pixel but " + i.name + " target has " +
                                             std::to_string(i.samples)};
        }
    }
    if (!first)
        return {ErrorCode::invalid_argument,
                w + ": the framebuffer has no colour, depth or stencil target"};
    width = first->width;
    height = first->height;
    return Status::success();
}

Status validate_state(const DrawState& state) {
    // Values outside the enumerations (a cast integer, memory never initialised) would reach
    // the kernels' tables: refused by name here.
    if (int(state.cull) < int(CullMode::none) || int(state.cull) > int(CullMode::front))
        return {ErrorCode::invalid_argument, "draw: DrawState::cull is " +
                                                 std::to_string(int(state.cull)) +
                                                 ", not a CullMode (none, back or front)"};
    if (int(state.primitive) < int(Primitive::triangles) ||
        int(state.primitive) > int(Primitive::points))
        return {ErrorCode::invalid_argument,
                "draw: DrawState::primitive is " + std::to_string(int(state.primitive)) +
                    ", not a Primitive (triangles, lines, line_strip, line_loop or points)"};
    if (!(state.point_size > 0.0f && state.point_size <= 1024.0f))
        return {ErrorCode::invalid_argument, "draw: DrawState::point_size is " +
                                                 std::to_string(state.point_size) +
                                                 ": it must be above 0 and at most 1024 pixels"};
    if (int(state.depth_func) < int(DepthFunc::never) ||
        int(state.depth_func) > int(DepthFunc::always))
        return {ErrorCode::invalid_argument, "draw: DrawState::depth_func is " +
                                                 std::to_string(int(state.depth_func)) +
                                                 ", not a DepthFunc (never .. always)"};
    if (state.scissor.width < 0 || state.scissor.height < 0)
        return {ErrorCode::invalid_argument,
                "draw: DrawState::scissor is " + std::to_string(state.scissor.width) + "x" +
                    std::to_string(state.scissor.height) + ": a size cannot be negative"};
    const Viewport& vp = state.viewport;
    const std::string viewport = "draw: DrawState::viewport " + std::to_string(vp.x) + ", " +
                                 std::to_string(vp.y) + ", " + std::to_string(vp.width) + "x" +
                                 std::to_string(vp.height);
    if (vp.width != 0 || vp.height != 0) {
        constexpr int64_t kLimit = 8192;  // keeps the guard band's coordinates within +-2^22
        if (vp.width < 1 || vp.height < 1 || vp.width > kLimit || vp.height > kLimit)
            return {ErrorCode::invalid_argument,
                    viewport + ": width and height must be 1 to 8192 (or both 0: the target)"};
        if (vp.x < -kLimit || vp.y < -kLimit || int64_t(vp.x) + vp.width > kLimit ||
            int64_t(vp.y) + vp.height > kLimit)
            return {ErrorCode::invalid_argument,
                    viewport + ": the rectangle must lie within [-8192, 8192] on both axes"};
    }
    if (!std::isfinite(vp.min_depth) || !std::isfinite(vp.max_depth))
        return {ErrorCode::invalid_argument, viewport + ": the depth range " +
                                                 std::to_string(vp.min_depth) + " .. " +
                                                 std::to_string(vp.max_depth) + " is not finite"};
    if (!std::isfinite(state.polygon_offset.factor) || !std::isfinite(state.polygon_offset.units))
        return {ErrorCode::invalid_argument,
                "draw: DrawState::polygon_offset " + std::to_string(state.polygon_offset.factor) +
                    ", " + std::to_string(state.polygon_offset.units) + " is not finite"};
    const auto is_factor = [](BlendFactor f) {
        return int(f) >= int(BlendFactor::zero) && int(f) <= int(BlendFactor::src_alpha_saturate);
    };
    const auto is_op = [](BlendOp op) {
        return int(op) >= int(BlendOp::add) && int(op) <= int(BlendOp::max);
    };
    for (int t = 0; t < kMaxColorTargets; ++t) {
        if (t > 0 && !state.independent_blend) break;
        const BlendState& b = state.blend_of(t);
        const std::string field =
            t == 0 ? "draw: DrawState::blend."
                   : "draw: DrawState::other_blend[" + std::to_string(t - 1) + "].";
        const std::pair<const char*, BlendFactor> factors[] = {{"src_color", b.src_color},
                                                               {"dst_color", b.dst_color},
                                                               {"src_alpha", b.src_alpha},
                                                               {"dst_alpha", b.dst_alpha}};
        for (const auto& [name, f] : factors)
            if (!is_factor(f))
                return {ErrorCode::invalid_argument,
                        field + name + " is " + std::to_string(int(f)) +
                            ", not a BlendFactor (zero .. src_alpha_saturate)"};
        const std::pair<const char*, BlendOp> ops[] = {{"color_op", b.color_op},
                                                       {"alpha_op", b.alpha_op}};
        for (const auto& [name, op] : ops)
            if (!is_op(op))
                return {ErrorCode::invalid_argument, field + name + " is " +
                                                         std::to_string(int(op)) +
                                                         ", not a BlendOp (add .. max)"};
    }
    const auto is_compare = [](CompareFunc f) {
        return int(f) >= int(CompareFunc::never) && int(f) <= int(CompareFunc::always);
    };
    const auto is_stencil_op = [](StencilOp op) {
        return int(op) >= int(StencilOp::keep) && int(op) <= int(StencilOp::invert);
    };
    for (const auto& [facing, face] :
         {std::pair{"front", &state.stencil.front}, std::pair{"back", &state.stencil.back}}) {
        const std::string field = std::string("draw: DrawState::stencil.") + facing + ".";
        if (!is_compare(face->func))
            return {ErrorCode::invalid_argument, field + "func is " +
                                                     std::to_string(int(face->func)) +
                                                     ", not a CompareFunc (never .. always)"};
        const std::pair<const char*, StencilOp> stencil_ops[] = {
            {"stencil_fail", face->stencil_fail},
            {"depth_fail", face->depth_fail},
            {"pass", face->pass}};
        for (const auto& [name, op] : stencil_ops)
            if (!is_stencil_op(op))
                return {ErrorCode::invalid_argument, field + name + " is " +
                                                         std::to_string(int(op)) +
                                                         ", not a StencilOp (keep .. invert)"};
    }
    return Status::success();
}

bool has_color_target(const Framebuffer& target) {
    for (int t = 0; t < kMaxColorTargets; ++t)
        if (target.color_target(t).present()) return true;
    return false;
}

Status validate_color_outputs(const ColorOutputs& outputs, const Framebuffer& target) {
    if (!has_color_target(target)) return Status::success();  // a depth or stencil pass
    for (int t = 0; t < kMaxColorTargets; ++t) {
        const ColorTarget c = target.color_target(t);
        const std::string which = "draw: colour target " + std::to_string(t);
        if (t >= outputs.count) {
            if (c.present())
                return {ErrorCode::invalid_argument,
                        which + " is given, but the shader writes " +
                            std::to_string(outputs.count) + " colour target" +
                            (outputs.count == 1 ? "" : "s") + " (its color_formats)"};
            continue;
        }
        const ColorFormat declared = outputs.formats[size_t(t)];
        if (!c.present())
            return {ErrorCode::invalid_argument,
                    which + " is missing: the shader writes " + format_name(declared) +
                        " to it (give every declared target, or none for a depth pass)"};
        if (c.format() != declared)
            return {ErrorCode::mismatch, which + " is " + format_name(c.format()) +
                                             " but the shader writes " + format_name(declared) +
                                             " to it (its color_formats)"};
    }
    return Status::success();
}

Status validate_draw(size_t vertex_count, const Indices& indices, const Instances& instances,
                     const DrawState& state, const ColorOutputs& outputs, const Framebuffer& target,
                     int& width, int& height) {
    if (Status s = validate_target(target, "draw", width, height); !s.ok()) return s;
    if (Status s = validate_color_outputs(outputs, target); !s.ok()) return s;
    if (Status s = validate_state(state); !s.ok()) return s;
    if (uint64_t(instances.first) + instances.count > uint64_t(UINT32_MAX) + 1)
        return {ErrorCode::invalid_argument, "draw: instances " + std::to_string(instances.first) +
                                                 " + " + std::to_string(instances.count) +
                                                 " go past the last 32-bit instance index"};

    if (state.primitive == Primitive::triangles && indices.size() % 3 != 0) {
        return {ErrorCode::invalid_argument,
                "draw: " + std::to_string(indices.size()) +
                    " indices is not a whole number of triangles (a multiple of 3)"};
    }
    if (state.primitive == Primitive::lines && indices.size() % 2 != 0) {
        return {ErrorCode::invalid_argument,
                "draw: " + std::to_string(indices.size()) +
                    " indices is not a whole number of lines (a multiple of 2)"};
    }
    // Whether any index is out of range first, in a loop with no branch an index that the
    // compiler vectorises (a draw of a million triangles checks three million indices every
    // frame); which one it is, only when there is one. The comparison is a signed one of the
    // values with their top bit flipped: SSE2, the library's baseline, compares 32-bit lanes
    // signed only.
    if (vertex_count > UINT32_MAX) return Status::success();
    const auto limit = int32_t(uint32_t(vertex_count) ^ 0x80000000u);
    auto any_out_of_range = [&](const auto* index) {
        uint32_t out = 0;
        for (size_t i = 0; i < indices.size(); ++i)
            out |= uint32_t(int32_t(uint32_t(index[i]) ^ 0x80000000u) >= limit);
        return out != 0;
    };
    if (!(indices.type() == IndexType::u16
              ? any_out_of_range(static_cast<const uint16_t*>(indices.data()))
              : any_out_of_range(static_cast<const uint32_t*>(indices.data()))))
        return Status::success();
    for (size_t i = 0; i < indices.size(); ++i) {
        if (indices[i] >= vertex_count) {
            return {ErrorCode::out_of_range,
                    "draw: index " + std::to_string(i) + " is " + std::to_string(indices[i]) +
                        " but there are only " + std::to_string(vertex_count) + " vertices"};
        }
    }
    return Status::success();
}

}  // namespace tessera::detail
