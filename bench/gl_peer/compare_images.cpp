// tessera-compare-images A.png B.png [--json]: how far two renderings of the same frame are
// apart, pixel by pixel. Prints the share of identical pixels (all four channels equal), the
// share within 1 (no channel off by more than 1), the largest channel difference and the PSNR
// of the RGB channels (peak 255; "inf" when they are equal, null in JSON), plus the
// differing pixel count; with --json the same as one line of JSON.
// Exit status: 0 compared (whatever the result), 1 unreadable files or different sizes,
// 2 usage.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "scene/json_text.h"
#include "tessera/io/image_io.h"

namespace {

using namespace tessera;

struct Comparison {
    int width = 0, height = 0;
    uint64_t pixels = 0, identical = 0, within_one = 0;
    int max_diff = 0;
    double psnr_rgb = INFINITY;
};

Comparison compare(const ColorImage& a, const ColorImage& b) {
    Comparison c;
    c.width = a.width();
    c.height = a.height();
    c.pixels = uint64_t(a.width()) * uint64_t(a.height());
    double squared = 0.0;
    const auto pa = a.pixels(), pb = b.pixels();
    for (size_t i = 0; i < pa.size(); ++i) {
        const Rgba8 x = pa[i], y = pb[i];
        const int d[4] = {std::abs(x.r - y.r), std::abs(x.g - y.g), std::abs(x.b - y.b),
                          std::abs(x.a - y.a)};
        int m = 0;
        for (int k = 0; k < 4; ++k) m = d[k] > m ? d[k] : m;
        c.identical += m == 0;
        c.within_one += m <= 1;
        c.max_diff = m > c.max_diff ? m : c.max_diff;
        for (int k = 0; k < 3; ++k) squared += double(d[k]) * double(d[k]);
    }
    if (squared > 0.0) {
        const double mse = squared / (3.0 * double(c.pixels));
        c.psnr_rgb = 10.0 * std::log10(255.0 * 255.0 / mse);
    }
    return c;
}

std::string quoted(const std::string& s) { return scene::json_string(s); }

int usage(const char* message) {
    std::fprintf(stderr,
                 "tessera-compare-images: %s\nUsage: tessera-compare-images A.png B.png [--json]\n",
                 message);
    return 2;
}

}  // namespace

int main(int argc, char** argv) {
    std::string files[2];
    int count = 0;
    bool json = false;
    for (int i = 1; i < argc; ++i) {
        const std::string arg = argv[i];
        if (arg == "--help" || arg == "-h") {
            std::printf(
                "Usage: tessera-compare-images A.png B.png [--json]\n"
                "Compares two images of the same size pixel by pixel: identical share, share\n"
                "within 1, max channel difference, PSNR of RGB. Exit status: 0 compared,\n"
                "1 unreadable or different sizes, 2 usage.\n");
            return 0;
        }
        if (arg == "--json") {
            json = true;
        } else if (arg.rfind("--", 0) == 0) {
            return usage(("unknown option '" + arg + "'").c_str());
        } else {
            if (count == 2) return usage("exactly two images are compared");
            files[count++] = arg;
        }
    }
    if (count != 2) return usage("two images are needed");
    Result<ColorImage> a = io::load_image(files[0]);
    if (!a.ok()) {
        std::fprintf(stderr, "tessera-compare-images: %s\n", a.status().message().c_str());
        return 1;
    }
    Result<ColorImage> b = io::load_image(files[1]);
    if (!b.ok()) {
        std::fprintf(stderr, "tessera-compare-images: %s\n", b.status().message().c_str());
        return 1;
    }
    if (a->width() != b->width() || a->height() != b->height()) {
        std::fprintf(stderr, "tessera-compare-images: %s is %dx%d but %s is %dx%d\n",
                     files[0].c_str(), a->width(), a->height(), files[1].c_str(), b->width(),
                     b->height());
        return 1;
    }
    const Comparison c = compare(*a, *b);
    const double identical = c.pixels ? double(c.identical) / double(c.pixels) : 1.0;
    const double within_one = c.pixels ? double(c.within_one) / double(c.pixels) : 1.0;
    char psnr[32];
    if (std::isinf(c.psnr_rgb))
        std::snprintf(psnr, sizeof psnr, json ? "null" : "inf");
    else
        std::snprintf(psnr, sizeof psnr, "%.2f", c.psnr_rgb);
    if (json) {
        std::printf(
            "{\"a\":%s,\"b\":%s,\"width\":%d,\"height\":%d,\"pixels\":%llu,\"identical_share\":%."
            "6f,"
            "\"within_one_share\":%.6f,\"differing_pixels\":%llu,\"max_channel_diff\":%d,"
            "\"psnr_rgb\":%s}\n",
            quoted(files[0]).c_str(), quoted(files[1]).c_str(), c.width, c.height,
            (unsigned long long)c.pixels, identical, within_one,
            (unsigned long long)(c.pixels - c.identical), c.max_diff, psnr);
    } else {
        std::printf(
            "%dx%d: identical %.4f%%, within 1 %.4f%%, %llu pixels differ, max channel "
            "difference %d, PSNR(RGB) %s dB\n",
            c.width, c.height, 100.0 * identical, 100.0 * within_one,
            (unsigned long long)(c.pixels - c.identical), c.max_diff, psnr);
    }
    return 0;
}
