// RGBA16F and RGBA32F sampling, out of line (texture_sampling.h says why): the same templates
// as the inline formats, at width 1, one lane after the other. This unit is built for baseline
// x86-64 like the rest of the library, and Float<1> gives the same bits on every ISA.
#include <algorithm>
#include <cstdint>

#include "tessera/texture.h"

namespace tessera::texture_detail {

namespace {

void store_colour(const Vec4<Float<1>>& c, int n, int lane, float* rgba_out) {
    for (int ch = 0; ch < 4; ++ch) rgba_out[ch * n + lane] = c[ch].v;
}

void store_empty(int n, float* rgba_out) {
    for (int lane = 0; lane < n; ++lane) store_colour(empty_colour<1>(), n, lane, rgba_out);
}

template <TextureFormat kFormat>
void sample_lanes(const TextureView& t, const Sampler& s, int level_count, int n, const float* u,
                  const float* v, const float* lod, float* rgba_out) {
    for (int lane = 0; lane < n; ++lane) {
        const Vec2<Float<1>> uv(u[lane], v[lane]);
        store_colour(sample_format<1, kFormat>(t, level_count, s, uv, Float<1>(lod[lane])), n, lane,
                     rgba_out);
    }
}

template <TextureFormat kFormat>
void fetch_lanes(const TextureLevel& l, int n, const int32_t* x, const int32_t* y,
                 float* rgba_out) {
    for (int lane = 0; lane < n; ++lane) {
        const Int<1> index = clamp_index(Int<1>(y[lane]), l.height) * Int<1>(l.width) +
                             clamp_index(Int<1>(x[lane]), l.width);
        store_colour(finish<1, kFormat>(load_raw<1, kFormat>(l, index)), n, lane, rgba_out);
    }
}

}  // namespace

void sample_wide_texels(const TextureView& t, const Sampler& s, int level_count, int n,
                        const float* u, const float* v, const float* lod, float* rgba_out) {
    // Called with sample_lod's count; capped again so that no other caller reads a level that
    // is not there.
    const int levels = std::min(level_count, usable_levels(t));
    if (levels <= 0 || !wide_format(t.format)) return store_empty(n, rgba_out);
    if (t.format == TextureFormat::rgba16f)
        return sample_lanes<TextureFormat::rgba16f>(t, s, levels, n, u, v, lod, rgba_out);
    return sample_lanes<TextureFormat::rgba32f>(t, s, levels, n, u, v, lod, rgba_out);
}

void fetch_wide_texels(const TextureView& t, int level, int n, const int32_t* x, const int32_t* y,
                       float* rgba_out) {
    const int levels = usable_levels(t);
    if (levels == 0 || !wide_format(t.format)) return store_empty(n, rgba_out);
    const TextureLevel& l = t.levels[std::clamp(level, 0, levels - 1)];
    if (t.format == TextureFormat::rgba16f)
        return fetch_lanes<TextureFormat::rgba16f>(l, n, x, y, rgba_out);
    return fetch_lanes<TextureFormat::rgba32f>(l, n, x, y, rgba_out);
}

}  // namespace tessera::texture_detail
