// The viewer's software drawing: the bitmap font, the translucent box, the overlay's lines and
// the tile heat map.
#include <gtest/gtest.h>

#include "bitmap_font.h"
#include "heat_map.h"
#include "overlay.h"

namespace {

using namespace tessera;
using namespace tessera::view;

ColorImage image(int w, int h, Rgba8 fill) {
    ColorImage i = std::move(ColorImage::create(w, h).value());
    i.clear(fill);
    return i;
}

int count(const ColorImage& i, Rgba8 c) {
    int n = 0;
    for (const Rgba8& p : i.pixels()) n += p == c;
    return n;
}

TEST(BitmapFont, EveryPrintableCharacterButSpaceHasInk) {
    for (char c = '!'; c <= '~'; ++c) {
        const uint8_t* g = glyph(c);
        int ink = 0;
        for (int x = 0; x < kGlyphWidth; ++x) {
            EXPECT_EQ(g[x] & 0x80, 0) << c;  // seven rows only
            ink += __builtin_popcount(g[x]);
        }
        EXPECT_GT(ink, 0) << c;
    }
    for (int x = 0; x < kGlyphWidth; ++x) EXPECT_EQ(glyph(' ')[x], 0);
    // Distinct glyphs for characters that are easy to confuse.
    for (auto [a, b] : {std::pair{'0', 'O'}, std::pair{'1', 'l'}, std::pair{'5', 'S'}})
        EXPECT_NE(std::memcmp(glyph(a), glyph(b), kGlyphWidth), 0) << a << b;
    EXPECT_NE(glyph('\n'), glyph(' '));  // unprintable: a box
}

TEST(BitmapFont, DrawsTheGlyphPixelsScaledAndClipped) {
    const Rgba8 bg{0, 0, 0, 7}, ink{255, 200, 100, 255};
    ColorImage i = image(40, 20, bg);
    draw_text(PixelView::of(i), 1, 2, "T", ink, 2);
    // 'T': the top row across five columns, the middle column down.
    int expected = 0;
    for (int x = 0; x < kGlyphWidth; ++x) expected += __builtin_popcount(glyph('T')[x]);
    EXPECT_EQ(count(i, {255, 200, 100, 7}), expected * 4);  // alpha kept
    EXPECT_EQ(i.at(1, 2).r, 255);
    EXPECT_EQ(i.at(1 + 4 * 2 + 1, 3).r, 255);
    EXPECT_EQ(i.at(1 + 2 * 2, 2 + 6 * 2).r, 255);  // the stem's foot
    EXPECT_EQ(i.at(1, 2 + 2 * 2).r, 0);
    EXPECT_EQ(text_width("T", 2), 10);
    EXPECT_EQ(text_width("ab", 1), 11);
    // Clipped at every edge without writing outside.
    draw_text(PixelView::of(i), -3, -3, "WWWWWWWWWWWW", ink, 3);
    draw_text(PixelView::of(i), 35, 15, "@@", ink, 1);
}

TEST(BlendRect, MixesByTheOpacityInsideTheRectangleOnly) {
    ColorImage i = image(10, 10, {200, 100, 0, 255});
    blend_rect(PixelView::of(i), 2, 3, 4, 5, {0, 0, 200, 255}, 0.25f);
    EXPECT_EQ(count(i, {150, 75, 50, 255}), 20);
    EXPECT_EQ(count(i, {200, 100, 0, 255}), 80);
    blend_rect(PixelView::of(i), -5, -5, 100, 100, {0, 0, 0, 255}, 1.0f);
    EXPECT_EQ(count(i, {0, 0, 0, 255}), 100);
}

TEST(PixelView, AStrideWiderThanTheRow) {
    std::vector<Rgba8> memory(12 * 4, Rgba8{1, 1, 1, 1});
    const PixelView v{memory.data(), 8, 4, 12};
    blend_rect(v, 0, 0, 100, 100, {9, 9, 9, 9}, 1.0f);
    for (int y = 0; y < 4; ++y)
        for (int x = 0; x < 12; ++x) EXPECT_EQ(memory[size_t(y * 12 + x)].r, x < 8 ? 9 : 1);
}

TEST(Overlay, LinesNameEveryNumber) {
    OverlayInfo info;
    info.fps = 59.94;
    info.frame_ms = 16.68;
    info.counters.vertex_ms = 1.25;
    info.counters.binning_ms = 0.5;
    info.counters.raster_ms = 3.0;
    info.counters.fragment_ms = 9.75;
    info.stats.main_pass.triangles_in = 33256;
    info.stats.main_pass.triangles_rasterized = 1200;
    info.threads = 3;
    info.tile_size = 64;
    info.width = 1280;
    info.height = 720;
    info.shading = render::Shading::normal;
    std::string all;
    for (const std::string& l : overlay_lines(info)) all += l + "\n";
    for (const char* s :
         {"59.9 fps", "16.68 ms", "vertex 1.25", "binning 0.50", "raster 3.00", "fragment 9.75",
          "33.3k", "1200 drawn", "threads 3", "tile 64", "1280x720", "shading normal"})
        EXPECT_NE(all.find(s), std::string::npos) << s << " in\n" << all;
    EXPECT_EQ(all.find("heat"), std::string::npos);
    info.heat_map = true;
    info.heat_max = 0.25;
    EXPECT_NE(overlay_lines(info).back().find("0.250 ms"), std::string::npos);
    info.fps = 0;
    EXPECT_EQ(overlay_lines(info)[0].rfind("-- fps", 0), 0u);
}

TEST(Overlay, DrawsADarkBoxWithLightTextInTheCorner) {
    const Rgba8 bg{200, 200, 200, 255};
    ColorImage i = image(300, 120, bg);
    draw_overlay(PixelView::of(i), {"fps 60", "frame 1.00 ms"}, 1);
    EXPECT_LT(i.at(5, 5).r, 100);   // the box
    EXPECT_EQ(i.at(299, 119), bg);  // far from it: untouched
    EXPECT_EQ(i.at(200, 10), bg);
    EXPECT_GT(count(i, {235, 235, 235, 255}), 20);  // the text
    EXPECT_EQ(overlay_scale(640, 360), 1);
    EXPECT_EQ(overlay_scale(1920, 1080), 2);
    EXPECT_EQ(overlay_scale(1279, 2000), 1);
    EXPECT_EQ(overlay_scale(3840, 2160), 4);
}

TEST(HeatMap, Colours) {
    EXPECT_EQ(heat_colour(0.0), (Rgba8{0, 0, 255, 255}));
    EXPECT_EQ(heat_colour(0.5), (Rgba8{0, 255, 0, 255}));
    EXPECT_EQ(heat_colour(1.0), (Rgba8{255, 0, 0, 255}));
    EXPECT_EQ(heat_colour(7.0), (Rgba8{255, 0, 0, 255}));
    EXPECT_EQ(heat_colour(-1.0), (Rgba8{0, 0, 255, 255}));
}

TEST(HeatMap, TintsEachTileByItsCost) {
    const Rgba8 grey{100, 100, 100, 255};
    ColorImage i = image(40, 20, grey);  // 3 x 2 tiles of 16, the last column and row cut
    std::vector<TileStats> tiles(6);
    tiles[1].raster_ms = 1.0;
    tiles[1].shade_ms = 3.0;  // the costliest
    tiles[4].shade_ms = 2.0;  // half of it
    tiles[5].fragments = 1000;
    HeatMap heat;
    heat.update(tiles, 3, 2, 16, HeatMetric::time);
    ASSERT_FALSE(heat.empty());
    EXPECT_DOUBLE_EQ(heat.red_cost(), 4.0);  // with 6 tiles the 95% quantile is the largest
    heat.draw(PixelView::of(i));
    const Rgba8 hot = i.at(16 + 8, 8), half = i.at(16 + 8, 16 + 2), cold = i.at(8, 8);
    EXPECT_GT(hot.r, hot.b);
    EXPECT_GT(half.g, half.r);
    EXPECT_GT(cold.b, cold.r);
    EXPECT_LT(i.at(16, 5).r, hot.r);  // the line on the tile's left edge

    // Another metric starts over.
    heat.update(tiles, 3, 2, 16, HeatMetric::fragments);
    EXPECT_DOUBLE_EQ(heat.red_cost(), 1000.0);
    ColorImage j = image(40, 20, grey);
    heat.draw(PixelView::of(j));
    EXPECT_GT(j.at(32 + 3, 16 + 2).r, j.at(32 + 3, 16 + 2).b);

    // Stats that do not fit the grid: nothing to draw.
    heat.update(tiles, 4, 2, 16, HeatMetric::fragments);
    EXPECT_TRUE(heat.empty());
    ColorImage k = image(40, 20, grey);
    heat.draw(PixelView::of(k));
    EXPECT_EQ(count(k, grey), 800);
}

TEST(HeatMap, ShowsTheLeastCostOfTheLastFramesAndIgnoresAFewOutliers) {
    std::vector<TileStats> tiles(100);
    for (size_t t = 0; t < tiles.size(); ++t) tiles[t].shade_ms = 1.0 + double(t % 10) * 0.1;
    HeatMap heat;
    heat.update(tiles, 10, 10, 16, HeatMetric::time);
    const double red = heat.red_cost();
    EXPECT_NEAR(red, 1.9, 1e-12);
    // One tile preempted in one frame: it keeps its cost, and the scale stays.
    std::vector<TileStats> spike = tiles;
    spike[3].shade_ms = 50.0;
    heat.update(spike, 10, 10, 16, HeatMetric::time);
    EXPECT_NEAR(heat.costs()[3], 1.3, 1e-12);
    EXPECT_NEAR(heat.red_cost(), red, 1e-12);
    // The scale is the 95% quantile, not the largest cost: five costly tiles stay red alone.
    std::vector<TileStats> hot = tiles;
    for (size_t t : {10, 20, 30, 40, 50}) hot[t].shade_ms = 40.0;
    HeatMap fresh;
    fresh.update(hot, 10, 10, 16, HeatMetric::time);
    EXPECT_NEAR(fresh.red_cost(), 1.9, 1e-12);
    // A tile that became costlier shows it once the window has passed.
    for (int f = 0; f < HeatMap::kWindow; ++f) heat.update(hot, 10, 10, 16, HeatMetric::time);
    EXPECT_NEAR(heat.costs()[10], 40.0, 1e-12);
    // A cheaper one at once.
    heat.update(tiles, 10, 10, 16, HeatMetric::time);
    EXPECT_NEAR(heat.costs()[10], 1.0, 1e-12);
}

}  // namespace
