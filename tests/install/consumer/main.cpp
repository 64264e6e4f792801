// Draws one triangle with the installed library and checks a pixel.
#include <tessera/io/image_io.h>
#include <tessera/tessera.h>

#include <cstdio>

struct Flat {
    using Vertex = tessera::vec4;
    static constexpr int varying_count = 0;
    tessera::VertexOutput<0> vertex(const Vertex& v) const { return {v}; }
    template <int N>
    void fragment(const tessera::FragmentInput<N, 0>&, tessera::FragmentOutput<N>& out) const {
        out.color = tessera::Vec4<tessera::Float<N>>(tessera::Float<N>(1.0f));
    }
};

int main(int argc, char** argv) {
    auto image = tessera::ColorImage::create(8, 8);
    if (!image.ok()) return 1;
    image->clear(tessera::Rgba8{});
    const tessera::vec4 v[3] = {{-1, -1, 0, 1}, {3, -1, 0, 1}, {-1, 3, 0, 1}};
    const uint16_t i[3] = {0, 1, 2};
    auto r = tessera::reference::draw(Flat{}, std::span<const tessera::vec4>(v),
                                      std::span<const uint16_t>(i), tessera::DrawState{},
                                      tessera::Framebuffer{&image.value(), nullptr});
    if (!r.ok() || image->at(4, 4).r != 255) return 1;
    if (argc > 1 && !tessera::io::save_png(*image, argv[1]).ok()) return 1;
    std::puts("consumer ok");
    return 0;
}
