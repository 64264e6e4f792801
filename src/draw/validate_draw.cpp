#include <cmath>
#include <cstdint>
#include <string>
#include <utility>

#include "tessera/kernel/validate_draw.h"

namespace tessera::detail {

Status validate_target(const Framebuffer& target, const char* what, int& width, int& height) {
    const std::string w = what;
    if (!target.color && !target.depth)
        return {ErrorCode::invalid_argument,
                w + ": the framebuffer has neither a colour nor a depth target"};
    if (target.color && target.color->empty())
        return {ErrorCode::invalid_argument, w + ": the colour target is an empty image"};
    if (target.depth && target.depth->empty())
        return {ErrorCode::invalid_argument, w + ": the depth target is an empty image"};
    if (target.color && target.depth &&
        (target.color->width() != target.depth->width() ||
         target.color->height() != target.depth->height())) {
        return {ErrorCode::mismatch,
                w + ": colour target is " + std::to_string(target.color->width()) + "x" +
                    std::to_string(target.color->height()) + " but depth target is " +
                    std::to_string(target.depth->width()) + "x" +
                    std::to_string(target.depth->height())};
    }
    width = target.color ? target.color->width() : target.depth->width();
    height = target.color ? target.color->height() : target.depth->height();
    return Status::success();
}

Status validate_state(const DrawState& state) {
    // Values outside the enumerations (a cast integer, memory never initialised) would reach
    // the kernels' tables: refused by name here.
    if (int(state.cull) < int(CullMode::none) || int(state.cull) > int(CullMode::front))
        return {ErrorCode::invalid_argument, "draw: DrawState::cull is " +
                                                 std::to_string(int(state.cull)) +
                                                 ", not a CullMode (none, back or front)"};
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
    const BlendState& b = state.blend;
    const std::pair<const char*, BlendFactor> factors[] = {{"src_color", b.src_color},
                                                           {"dst_color", b.dst_color},
                                                           {"src_alpha", b.src_alpha},
                                                           {"dst_alpha", b.dst_alpha}};
    for (const auto& [name, f] : factors)
        if (!is_factor(f))
            return {ErrorCode::invalid_argument,
                    std::string("draw: DrawState::blend.") + name + " is " +
                        std::to_string(int(f)) +
                        ", not a BlendFactor (zero .. src_alpha_saturate)"};
    const std::pair<const char*, BlendOp> ops[] = {{"color_op", b.color_op},
                                                   {"alpha_op", b.alpha_op}};
    for (const auto& [name, op] : ops)
        if (!is_op(op))
            return {ErrorCode::invalid_argument, std::string("draw: DrawState::blend.") + name +
                                                     " is " + std::to_string(int(op)) +
                                                     ", not a BlendOp (add .. max)"};
    return Status::success();
}

Status validate_draw(size_t vertex_count, const Indices& indices, const Instances& instances,
                     const DrawState& state, const Framebuffer& target, int& width, int& height) {
    if (Status s = validate_target(target, "draw", width, height); !s.ok()) return s;
    if (Status s = validate_state(state); !s.ok()) return s;
    if (uint64_t(instances.first) + instances.count > uint64_t(UINT32_MAX) + 1)
        return {ErrorCode::invalid_argument, "draw: instances " + std::to_string(instances.first) +
                                                 " + " + std::to_string(instances.count) +
                                                 " go past the last 32-bit instance index"};

    if (indices.size() % 3 != 0) {
        return {ErrorCode::invalid_argument,
                "draw: " + std::to_string(indices.size()) +
                    " indices is not a whole number of triangles (a multiple of 3)"};
    }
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
