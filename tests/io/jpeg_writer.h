// JPEG files for tests, made by libjpeg-turbo's encoder (the project reads JPEGs and never
// writes them, so this lives with the tests). Channels 3 (RGB) or 1 (grey), rows top first.
#pragma once

#include <gtest/gtest.h>
#include <turbojpeg.h>

#include <cstdint>
#include <vector>

namespace tessera::testing {

struct JpegOptions {
    int quality = 90;
    bool progressive = false;
    int subsampling = TJSAMP_444;
};

inline std::vector<uint8_t> encode_jpeg(const std::vector<uint8_t>& samples, int width, int height,
                                        int channels, JpegOptions options = {}) {
    std::vector<uint8_t> out;
    tjhandle handle = tjInitCompress();
    EXPECT_NE(handle, nullptr);
    if (!handle) return out;
    unsigned char* buffer = nullptr;
    unsigned long size = 0;
    const int format = channels == 1 ? TJPF_GRAY : TJPF_RGB;
    const int subsampling = channels == 1 ? TJSAMP_GRAY : options.subsampling;
    const int flags = options.progressive ? TJFLAG_PROGRESSIVE : 0;
    const int rc = tjCompress2(handle, samples.data(), width, width * channels, height, format,
                               &buffer, &size, subsampling, options.quality, flags);
    EXPECT_EQ(rc, 0) << tjGetErrorStr2(handle);
    if (rc == 0) out.assign(buffer, buffer + size);
    tjFree(buffer);
    tjDestroy(handle);
    return out;
}

}  // namespace tessera::testing
