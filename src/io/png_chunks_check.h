// A PNG check made before stb_image decodes: stb (2.27, Debian's libstb) sizes its buffer for
// the compressed image data from the length an IDAT chunk claims before it reads the chunk,
// doubling up to 2^30 bytes, so a 100-byte file claiming a 1 GiB chunk costs a gigabyte of
// memory (and seconds under a sanitizer) before the read fails. A chunk that claims more bytes
// than the file has left makes the file truncated, which stb would refuse anyway; this walk
// refuses it first.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

namespace tessera::io::detail {

// Empty when every chunk up to IEND fits in the file (the signature already checked), or when
// the chunk structure ends early in a way stb reports itself; otherwise why the file is
// refused.
inline std::string png_chunk_past_end(const uint8_t* p, size_t n) {
    size_t i = 8;  // after the signature
    while (i + 8 <= n) {
        const uint32_t length = uint32_t(p[i]) << 24 | uint32_t(p[i + 1]) << 16 |
                                uint32_t(p[i + 2]) << 8 | uint32_t(p[i + 3]);
        const std::string type(reinterpret_cast<const char*>(p + i + 4), 4);
        const size_t left = n - (i + 8);
        if (length > left) {
            std::string printable;
            for (char c : type) printable += (c >= 0x20 && c < 0x7f) ? c : '?';
            return "its " + printable + " chunk claims " + std::to_string(length) +
                   " bytes, but only " + std::to_string(left) + " follow";
        }
        if (type == "IEND") break;
        i += 8 + size_t(length) + 4;  // header, data, CRC
    }
    return {};
}

}  // namespace tessera::io::detail
