// One draw of 10 million triangles: the pipeline's internal buffers stay bounded by the batch
// size. Prints the peak resident memory before and after the draw and the internal bytes.
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include "tessera/pipeline.h"

namespace {

using namespace tessera;

long peak_rss_kib() {
    std::ifstream status("/proc/self/status");
    for (std::string line; std::getline(status, line);)
        if (line.rfind("VmHWM:", 0) == 0) return std::strtol(line.c_str() + 6, nullptr, 10);
    return -1;
}

struct Flat {
    using Vertex = vec4;
    static constexpr int varying_count = 4;
    VertexOutput<4> vertex(const Vertex& v) const { return {v, {v.x, v.y, v.z, 1.0f}}; }
    template <int N>
    void fragment(const FragmentInput<N, 4>& in, FragmentOutput<N>& out) const {
        out.color = in.vec4_at(0);
    }
};

}  // namespace

int main(int argc, char** argv) {
    const size_t triangles = argc > 1 ? std::strtoull(argv[1], nullptr, 10) : 10'000'000;
    // A grid of shared vertices, indexed many times over: the caller's buffers.
    const int side = 1024;
    std::vector<vec4> vertices;
    vertices.reserve(size_t(side) * side);
    for (int y = 0; y < side; ++y)
        for (int x = 0; x < side; ++x)
            vertices.push_back({2.0f * x / (side - 1) - 1, 2.0f * y / (side - 1) - 1, 0.5f, 1});
    std::vector<uint32_t> indices;
    indices.reserve(triangles * 3);
    for (size_t t = 0; indices.size() < triangles * 3; ++t) {
        const uint32_t cell = uint32_t((t / 2) % size_t((side - 1) * (side - 1)));
        const uint32_t x = cell % (side - 1), y = cell / (side - 1), i = y * side + x;
        if (t % 2 == 0)
            indices.insert(indices.end(), {i, i + 1, i + uint32_t(side)});
        else
            indices.insert(indices.end(), {i + 1, i + uint32_t(side) + 1, i + uint32_t(side)});
    }
    auto color = ColorImage::create(1920, 1080);
    auto depth = DepthImage::create(1920, 1080);
    auto pipeline = Pipeline::create();
    if (!color.ok() || !depth.ok() || !pipeline.ok()) return 1;
    depth->clear(1.0f);
    const long before = peak_rss_kib();
    auto r =
        pipeline->draw(Flat{}, std::span<const vec4>(vertices), std::span<const uint32_t>(indices),
                       DrawState{}, Framebuffer{&color.value(), &depth.value()});
    if (!r.ok()) {
        std::fprintf(stderr, "%s\n", r.status().message().c_str());
        return 1;
    }
    const long after = peak_rss_kib();
    std::printf("triangles %zu, caller buffers %.1f MiB, batch %d\n", triangles,
                double(vertices.size() * sizeof(vec4) + indices.size() * 4) / 1048576.0,
                pipeline->batch_triangles());
    std::printf("peak RSS before draw %.1f MiB, after %.1f MiB: draw added %.1f MiB\n",
                before / 1024.0, after / 1024.0, (after - before) / 1024.0);
    std::printf("internal buffers %.1f MiB; %llu fragments\n",
                double(pipeline->internal_memory_bytes()) / 1048576.0,
                (unsigned long long)r->fragments_shaded);
    return 0;
}
