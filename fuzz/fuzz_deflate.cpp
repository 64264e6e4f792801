// Deflate encoder fuzzing (src/io/deflate_encoder.cpp, the PNG writer's level 1): the first four
// bytes give the row length the encoder is told (1 to 65536) and two cuts (as fractions of the
// rest); the rest is data, deflated in three pieces as the PNG writer deflates its strips, each
// after the bytes before it, all but the last ended by a sync flush. zlib's inflate must give the
// data back exactly, with nothing after the stream's end, and no piece may be longer than
// DeflateEncoder::bound allows.
#include <zlib.h>

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include "io/deflate_encoder.h"

namespace {

[[noreturn]] void fail(const char* what) {
    std::fprintf(stderr, "fuzz_deflate: %s\n", what);
    std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    using tessera::io::detail::DeflateEncoder;
    if (size < 4) return 0;
    const size_t line = 1 + (size_t(data[0]) | size_t(data[1]) << 8);
    const uint8_t* bytes = data + 4;
    const size_t n = size - 4;
    const size_t cut1 = n * data[2] / 255, cut2 = cut1 + (n - cut1) * data[3] / 255;
    const size_t cuts[] = {0, cut1, cut2, n};
    DeflateEncoder encoder(line);
    std::vector<uint8_t> stream;
    for (int k = 0; k < 3; ++k) {
        const size_t from = cuts[k], to = cuts[k + 1];
        std::vector<uint8_t> piece(DeflateEncoder::bound(to - from));
        const size_t written = encoder.deflate(bytes, from, to, k == 2, piece.data());
        if (written + 8 > piece.size()) fail("a piece went past the bound");
        stream.insert(stream.end(), piece.begin(), piece.begin() + std::ptrdiff_t(written));
    }
    std::vector<uint8_t> back(n + 1);
    z_stream z{};
    if (inflateInit2(&z, -15) != Z_OK) fail("inflateInit2");
    z.next_in = stream.data();
    z.avail_in = uInt(stream.size());
    z.next_out = back.data();
    z.avail_out = uInt(back.size());
    const int r = inflate(&z, Z_FINISH);
    const size_t left = z.avail_in, out = z.total_out;
    inflateEnd(&z);
    if (r != Z_STREAM_END) fail("the stream does not inflate to its end");
    if (left != 0) fail("bytes after the stream's end");
    if (out != n || !std::equal(back.begin(), back.begin() + std::ptrdiff_t(n), bytes))
        fail("the stream inflates to other bytes");
    return 0;
}
