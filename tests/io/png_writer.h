// PNG files for tests, written here byte by byte (zlib for the deflate stream) so that the
// decoder under test is checked against an encoder that shares no code with it: any colour
// type, bit depth 1-16, a palette with transparency, a tRNS colour key, Adam7 interlacing.
#pragma once

#include <zlib.h>

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace tessera::testing {

struct PngSpec {
    uint32_t width = 1, height = 1;
    int bit_depth = 8;
    int colour_type = 6;  // 0 grey, 2 RGB, 3 palette, 4 grey+alpha, 6 RGBA
    bool interlaced = false;
    std::vector<std::array<uint8_t, 3>> palette;  // colour type 3
    std::vector<uint8_t> trns;                    // the tRNS chunk's data, if any
};

inline int png_channels(int colour_type) {
    switch (colour_type) {
        case 0:
            return 1;
        case 2:
            return 3;
        case 3:
            return 1;
        case 4:
            return 2;
        default:
            return 4;
    }
}

namespace png_detail {

inline void put32(std::vector<uint8_t>& out, uint32_t v) {
    for (int s = 24; s >= 0; s -= 8) out.push_back(uint8_t(v >> s));
}

inline void chunk(std::vector<uint8_t>& png, const char* type, const std::vector<uint8_t>& data) {
    put32(png, uint32_t(data.size()));
    const size_t start = png.size();
    png.insert(png.end(), type, type + 4);
    png.insert(png.end(), data.begin(), data.end());
    put32(png, uint32_t(crc32(0, png.data() + start, uInt(png.size() - start))));
}

// Samples of one pixel row (values below 2^bit_depth) packed as a PNG scanline, filter 0.
inline void append_row(std::vector<uint8_t>& raw, const std::vector<uint16_t>& samples,
                       int bit_depth) {
    raw.push_back(0);
    if (bit_depth == 16) {
        for (uint16_t s : samples) {
            raw.push_back(uint8_t(s >> 8));
            raw.push_back(uint8_t(s));
        }
        return;
    }
    int used = 0;
    uint8_t byte = 0;
    for (uint16_t s : samples) {
        byte = uint8_t(byte | (s << (8 - bit_depth - used)));
        used += bit_depth;
        if (used == 8) {
            raw.push_back(byte);
            byte = 0;
            used = 0;
        }
    }
    if (used) raw.push_back(byte);
}

}  // namespace png_detail

// `samples`: width * height * png_channels(colour_type) values, rows top first.
inline std::vector<uint8_t> write_png(const PngSpec& spec, const std::vector<uint16_t>& samples) {
    using namespace png_detail;
    const int channels = png_channels(spec.colour_type);
    std::vector<uint8_t> raw;
    auto add_pass = [&](uint32_t x0, uint32_t y0, uint32_t dx, uint32_t dy) {
        if (x0 >= spec.width || y0 >= spec.height) return;  // an empty pass has no rows
        for (uint32_t y = y0; y < spec.height; y += dy) {
            std::vector<uint16_t> row;
            for (uint32_t x = x0; x < spec.width; x += dx)
                for (int c = 0; c < channels; ++c)
                    row.push_back(samples[(size_t(y) * spec.width + x) * size_t(channels) + c]);
            append_row(raw, row, spec.bit_depth);
        }
    };
    if (spec.interlaced) {
        static const uint32_t passes[7][4] = {{0, 0, 8, 8}, {4, 0, 8, 8}, {0, 4, 4, 8},
                                              {2, 0, 4, 4}, {0, 2, 2, 4}, {1, 0, 2, 2},
                                              {0, 1, 1, 2}};
        for (const auto& p : passes) add_pass(p[0], p[1], p[2], p[3]);
    } else {
        add_pass(0, 0, 1, 1);
    }
    uLongf packed_size = compressBound(uLong(raw.size()));
    std::vector<uint8_t> packed(packed_size);
    compress(packed.data(), &packed_size, raw.data(), uLong(raw.size()));
    packed.resize(packed_size);

    std::vector<uint8_t> png = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
    std::vector<uint8_t> ihdr;
    put32(ihdr, spec.width);
    put32(ihdr, spec.height);
    for (int b : {spec.bit_depth, spec.colour_type, 0, 0, spec.interlaced ? 1 : 0})
        ihdr.push_back(uint8_t(b));
    chunk(png, "IHDR", ihdr);
    if (!spec.palette.empty()) {
        std::vector<uint8_t> plte;
        for (const auto& c : spec.palette) plte.insert(plte.end(), c.begin(), c.end());
        chunk(png, "PLTE", plte);
    }
    if (!spec.trns.empty()) chunk(png, "tRNS", spec.trns);
    chunk(png, "IDAT", packed);
    chunk(png, "IEND", {});
    return png;
}

}  // namespace tessera::testing
