// The tile heat map: each tile of the fast pipeline's grid tinted by what it costs
// (Pipeline::tile_stats()), from blue (cheapest) through green and yellow to red (the costliest
// tiles), so that a user sees where the frame's time goes.
#pragma once

#include <span>
#include <vector>

#include "pixel_view.h"
#include "tessera/pipeline_config.h"

namespace tessera::view {

enum class HeatMetric { time, fragments };  // raster + shade milliseconds, or fragments

// A tile's cost by the metric.
double tile_cost(const TileStats& tile, HeatMetric metric);

// The ramp: t in [0, 1] from blue to red.
Rgba8 heat_colour(double t);

// Tints tile i (row-major, `columns` per row, `tile_size` pixels) of `view` by costs[i] / red
// (red and above: red) and outlines the tiles. Nothing is drawn for no tiles.
void draw_heat_map(const PixelView& view, std::span<const double> costs, int columns, int tile_size,
                   double red);

// Per-tile costs over the last frames: each tile's smallest cost of the last kWindow frames, so
// that its colour shows what it costs undisturbed rather than one frame's scheduling noise (a
// worker preempted in the middle of a tile), and follows a moving camera within kWindow frames.
class HeatMap {
  public:
    static constexpr int kWindow = 8;
    static constexpr double kRedQuantile = 0.95;

    // Adds a frame's stats; starts over when the grid or the metric changes.
    void update(std::span<const TileStats> tiles, int columns, int rows, int tile_size,
                HeatMetric metric);
    void clear();
    bool empty() const { return costs_.empty(); }

    // The cost drawn red: the kRedQuantile quantile of the tiles' costs (the largest cost when
    // that is 0), so that a few outliers do not turn every other tile blue.
    double red_cost() const;
    const std::vector<double>& costs() const { return costs_; }  // per tile, as drawn
    HeatMetric metric() const { return metric_; }

    void draw(const PixelView& view) const;

  private:
    std::vector<std::vector<double>> history_;  // the last frames' costs, oldest first
    std::vector<double> costs_;
    int columns_ = 0, rows_ = 0, tile_size_ = 0;
    HeatMetric metric_ = HeatMetric::time;
};

}  // namespace tessera::view
