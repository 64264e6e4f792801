#include "overlay.h"

#include <algorithm>
#include <cstdarg>
#include <cstdio>

#include "bitmap_font.h"

namespace tessera::view {
namespace {

#if defined(__GNUC__)
__attribute__((format(printf, 1, 2)))
#endif
std::string
format(const char* f, ...) {
    char buffer[160];
    va_list args;
    va_start(args, f);
    std::vsnprintf(buffer, sizeof buffer, f, args);
    va_end(args);
    return buffer;
}

// 33256 -> "33.3k", 1234567 -> "1.23M"
std::string count(uint64_t n) {
    if (n < 10000) return format("%llu", static_cast<unsigned long long>(n));
    if (n < 1000000) return format("%.1fk", double(n) / 1e3);
    return format("%.2fM", double(n) / 1e6);
}

std::string heat_line(const OverlayInfo& i) {
    if (i.heat_metric == HeatMetric::time)
        return format("heat: tile time, red >= %.3f ms", i.heat_max);
    return "heat: tile fragments, red >= " + count(uint64_t(i.heat_max));
}

constexpr Rgba8 kText{235, 235, 235, 255};
constexpr Rgba8 kBox{8, 8, 12, 255};
constexpr float kBoxOpacity = 0.7f;

}  // namespace

std::vector<std::string> overlay_lines(const OverlayInfo& i) {
    const PipelineCounters& c = i.counters;
    std::vector<std::string> lines;
    lines.push_back(i.fps > 0 ? format("%.1f fps  frame %.2f ms", i.fps, i.frame_ms)
                              : format("-- fps  frame %.2f ms", i.frame_ms));
    lines.push_back(format("vertex %.2f  binning %.2f ms", c.vertex_ms, c.binning_ms));
    lines.push_back(format("raster %.2f  fragment %.2f ms", c.raster_ms, c.fragment_ms));
    lines.push_back("triangles " + count(i.stats.main_pass.triangles_in) + ", " +
                    count(i.stats.main_pass.triangles_rasterized) + " drawn");
    lines.push_back(format("threads %d  tile %d  %s  %dx%d", i.threads, i.tile_size,
                           simd::isa_name(i.isa), i.width, i.height));
    const std::string shadows = i.shading != render::Shading::lit ? "-"
                                : i.shadow_map_size > 0           ? format("%d", i.shadow_map_size)
                                                                  : "off";
    lines.push_back(std::string("shading ") + render::shading_name(i.shading) + "  shadows " +
                    shadows);
    if (i.heat_map) lines.push_back(heat_line(i));
    return lines;
}

int overlay_scale(int width, int height) {
    return std::max(1, std::min(width / 1280 + 1, height / 720 + 1));
}

void draw_overlay(const PixelView& view, const std::vector<std::string>& lines, int scale) {
    const int margin = 4 * scale, pad = 4 * scale;
    int widest = 0;
    for (const std::string& l : lines) widest = std::max(widest, text_width(l, scale));
    const int height =
        int(lines.size()) * kLineHeight * scale - (kLineHeight - kGlyphHeight) * scale;
    blend_rect(view, margin, margin, widest + 2 * pad, height + 2 * pad, kBox, kBoxOpacity);
    for (size_t n = 0; n < lines.size(); ++n)
        draw_text(view, margin + pad, margin + pad + int(n) * kLineHeight * scale, lines[n], kText,
                  scale);
}

void draw_heat_legend(const PixelView& view, const OverlayInfo& info, int scale) {
    const std::string line = heat_line(info);
    const int margin = 4 * scale, pad = 3 * scale;
    const int w = text_width(line, scale) + 2 * pad, h = text_height(scale) + 2 * pad;
    const int y = view.height - margin - h;
    blend_rect(view, margin, y, w, h, kBox, kBoxOpacity);
    draw_text(view, margin + pad, y + pad, line, kText, scale);
}

}  // namespace tessera::view
