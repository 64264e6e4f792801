// The viewer's overlay: frame rate, frame and stage times, triangles, threads and the shading
// mode as lines of the built-in bitmap font on a translucent dark box, drawn into the picture.
#pragma once

#include <string>
#include <vector>

#include "heat_map.h"
#include "pixel_view.h"
#include "render/scene_renderer.h"
#include "tessera/pipeline_config.h"

namespace tessera::view {

struct OverlayInfo {
    double fps = 0;             // 0: not measured yet
    double frame_ms = 0;        // SceneRenderer::render: shadow and main pass
    PipelineCounters counters;  // of the frame (reset before it)
    render::FrameStats stats;
    int threads = 1, tile_size = 64, width = 0, height = 0;
    simd::Isa isa = simd::Isa::scalar;  // the pipeline's kernels
    render::Shading shading = render::Shading::lit;
    int shadow_map_size = 0;  // 0: shadows off
    bool heat_map = false;
    HeatMetric heat_metric = HeatMetric::time;
    double heat_max = 0;  // the costliest tile, in the metric's unit
};

// The overlay's text, one string per line.
std::vector<std::string> overlay_lines(const OverlayInfo& info);

// The font scale that suits a picture of this size: 1 below 1280x720, 2 from there, then one
// more per 1280x720 more.
int overlay_scale(int width, int height);

// Draws the lines on a translucent dark box in the top-left corner.
void draw_overlay(const PixelView& view, const std::vector<std::string>& lines, int scale);

// The heat map's legend line alone, at the bottom left (for the heat map without the overlay).
void draw_heat_legend(const PixelView& view, const OverlayInfo& info, int scale);

}  // namespace tessera::view
