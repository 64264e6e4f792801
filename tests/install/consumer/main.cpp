// Draws one triangle with the installed library, through the reference and the fast pipeline,
// and checks a pixel and that both agree.
#include <tessera/io/image_io.h>
#include <tessera/tessera.h>

#include <cstdio>

struct Flat {
    using Vertex = tessera::vec4;
    static constexpr int varying_count = 1;
    tessera::VertexOutput<1> vertex(const Vertex& v) const { return {v, {v.x * 0.5f + 0.5f}}; }
    template <int N>
    void fragment(const tessera::FragmentInput<N, 1>& in, tessera::FragmentOutput<N>& out) const {
        using F = tessera::Float<N>;
        out.color = tessera::Vec4<F>(F(1.0f), in[0], F(0.0f), F(1.0f));
    }
};

int main(int argc, char** argv) {
    auto reference_image = tessera::ColorImage::create(32, 32);
    auto fast_image = tessera::ColorImage::create(32, 32);
    auto pipeline = tessera::Pipeline::create({2, 16, 0});
    if (!reference_image.ok() || !fast_image.ok() || !pipeline.ok()) return 1;
    reference_image->clear(tessera::Rgba8{});
    fast_image->clear(tessera::Rgba8{});
    const tessera::vec4 v[3] = {{-1, -1, 0, 1}, {3, -1, 0, 1}, {-1, 0.5f, 0, 1}};
    const uint16_t i[3] = {0, 1, 2};
    const std::span<const tessera::vec4> vertices(v);
    const std::span<const uint16_t> indices(i);
    auto r = tessera::reference::draw(Flat{}, vertices, indices, tessera::DrawState{},
                                      tessera::Framebuffer{&reference_image.value(), nullptr});
    auto f = pipeline->draw(Flat{}, vertices, indices, tessera::DrawState{},
                            tessera::Framebuffer{&fast_image.value(), nullptr});
    if (!r.ok() || !f.ok() || reference_image->at(4, 28).r != 255) return 1;
    for (int y = 0; y < 32; ++y) {
        for (int x = 0; x < 32; ++x) {
            if (!(reference_image->at(x, y) == fast_image->at(x, y))) {
                std::printf("pixel (%d, %d) differs between the pipelines\n", x, y);
                return 1;
            }
        }
    }
    if (argc > 1 && !tessera::io::save_png(*fast_image, argv[1]).ok()) return 1;
    std::puts("consumer ok");
    return 0;
}
