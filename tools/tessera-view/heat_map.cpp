#include "heat_map.h"

#include <algorithm>
#include <cmath>

namespace tessera::view {
namespace {

constexpr float kTint = 0.5f;  // opacity of the heat colour over the picture

}  // namespace

double tile_cost(const TileStats& tile, HeatMetric metric) {
    return metric == HeatMetric::time ? tile.raster_ms + tile.shade_ms : double(tile.fragments);
}

Rgba8 heat_colour(double t) {
    t = std::clamp(std::isfinite(t) ? t : 0.0, 0.0, 1.0);
    // blue -> cyan -> green -> yellow -> red, in four equal steps
    static constexpr float kStops[5][3] = {
        {0, 0, 255}, {0, 255, 255}, {0, 255, 0}, {255, 255, 0}, {255, 0, 0}};
    const double s = t * 4.0;
    const int i = std::min(int(s), 3);
    const float f = float(s - double(i));
    auto channel = [&](int c) {
        return uint8_t(std::lround(kStops[i][c] + (kStops[i + 1][c] - kStops[i][c]) * f));
    };
    return {channel(0), channel(1), channel(2), 255};
}

void draw_heat_map(const PixelView& view, std::span<const double> costs, int columns, int tile_size,
                   double red) {
    if (costs.empty() || columns <= 0 || tile_size <= 0) return;
    for (size_t i = 0; i < costs.size(); ++i) {
        const int x = int(i % size_t(columns)) * tile_size,
                  y = int(i / size_t(columns)) * tile_size;
        blend_rect(view, x, y, tile_size, tile_size, heat_colour(red > 0.0 ? costs[i] / red : 0.0),
                   kTint);
        // A dark line on the tile's top and left edges shows the grid.
        blend_rect(view, x, y, tile_size, 1, {0, 0, 0, 255}, 0.6f);
        blend_rect(view, x, y + 1, 1, tile_size - 1, {0, 0, 0, 255}, 0.6f);
    }
}

void HeatMap::update(std::span<const TileStats> tiles, int columns, int rows, int tile_size,
                     HeatMetric metric) {
    const size_t n = size_t(std::max(columns, 0)) * size_t(std::max(rows, 0));
    if (tiles.size() != n || n == 0) {
        clear();
        return;
    }
    if (costs_.size() != n || columns != columns_ || rows != rows_ || tile_size != tile_size_ ||
        metric != metric_) {
        clear();
        columns_ = columns;
        rows_ = rows;
        tile_size_ = tile_size;
        metric_ = metric;
    }
    if (history_.size() == size_t(kWindow)) history_.erase(history_.begin());
    std::vector<double>& frame = history_.emplace_back(n);
    for (size_t i = 0; i < n; ++i) frame[i] = tile_cost(tiles[i], metric);
    costs_ = history_.front();
    for (const std::vector<double>& h : history_)
        for (size_t i = 0; i < n; ++i) costs_[i] = std::min(costs_[i], h[i]);
}

void HeatMap::clear() {
    history_.clear();
    costs_.clear();
}

double HeatMap::red_cost() const {
    if (costs_.empty()) return 0.0;
    std::vector<double> sorted = costs_;
    // The smallest cost that kRedQuantile of the tiles do not exceed.
    const size_t rank = size_t(std::ceil(kRedQuantile * double(sorted.size())));
    const size_t k = std::clamp<size_t>(rank, 1, sorted.size()) - 1;
    std::nth_element(sorted.begin(), sorted.begin() + ptrdiff_t(k), sorted.end());
    const double q = sorted[k];
    return q > 0.0 ? q : *std::max_element(costs_.begin(), costs_.end());
}

void HeatMap::draw(const PixelView& view) const {
    draw_heat_map(view, costs_, columns_, tile_size_, red_cost());
}

}  // namespace tessera::view
