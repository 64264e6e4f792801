// A JPEG check made before stb_image decodes: stb (2.27, Debian's libstb) allocates its
// decoder state, its component planes and its progressive coefficients with malloc and never
// clears them, so a file whose scans use a quantization or Huffman table that the file never
// defines, or that leaves a component out of every scan (out of every first DC scan when
// progressive), decodes "successfully" to pixels made of uninitialised memory: a different
// picture on every load. Such files are corrupt; this walk of the markers finds them.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

namespace tessera::io::detail {

// Empty when the file (already known to start with SOI) defines every table its scans use
// and covers every component, or when its structure is beyond this walk (no frame header, a
// frame stb does not decode, a truncated segment): stb then gives its own error. Otherwise
// why the file is refused.
inline std::string jpeg_undefined_data(const uint8_t* p, size_t n) {
    auto be16 = [&](size_t i) { return size_t(p[i]) << 8 | size_t(p[i + 1]); };
    bool quant_defined[4] = {}, dc_defined[4] = {}, ac_defined[4] = {};
    struct Component {
        int id, quant;
        bool scanned;
    };
    Component components[4] = {};
    int component_count = 0;
    bool frame = false, progressive = false;
    size_t i = 2;  // after SOI
    while (i + 4 <= n) {
        if (p[i] != 0xff) {
            // stb looks for the next marker before the frame header, and stops decoding (with
            // what it has) at anything but a marker after it.
            if (frame) break;
            ++i;
            continue;
        }
        const uint8_t marker = p[i + 1];
        if (marker == 0xff) {  // fill byte
            ++i;
            continue;
        }
        if (marker == 0xd9) break;  // EOI: stb stops here
        if (marker == 0x01 || (marker >= 0xd0 && marker <= 0xd7)) {
            i += 2;
            continue;
        }
        const bool known = marker == 0xdb || marker == 0xc4 || marker == 0xdd || marker == 0xda ||
                           marker == 0xfe || (marker >= 0xe0 && marker <= 0xef) ||
                           (!frame && (marker == 0xc0 || marker == 0xc1 || marker == 0xc2));
        if (!known) {
            if (frame) break;  // stb stops decoding at an unknown marker after the frame
            return {};         // and refuses the file before it
        }
        const size_t length = be16(i + 2);
        if (length < 2 || i + 2 + length > n) {
            if (frame) break;  // a cut segment ends what stb decodes
            return {};
        }
        const uint8_t* s = p + i + 4;  // the segment's payload
        const size_t size = length - 2;
        if (marker == 0xdb) {  // DQT: tables of 64 8-bit or 16-bit entries
            for (size_t k = 0; k < size;) {
                const int precision = s[k] >> 4, id = s[k] & 15;
                if (id > 3) return {};
                quant_defined[id] = true;
                k += 1 + (precision ? 128 : 64);
            }
        } else if (marker == 0xc4) {  // DHT: class/id, 16 counts, the symbols
            for (size_t k = 0; k + 17 <= size;) {
                const int table_class = s[k] >> 4, id = s[k] & 15;
                if (table_class > 1 || id > 3) return {};
                (table_class ? ac_defined : dc_defined)[id] = true;
                size_t symbols = 0;
                for (int c = 0; c < 16; ++c) symbols += s[k + 1 + size_t(c)];
                k += 17 + symbols;
            }
        } else if (marker == 0xc0 || marker == 0xc1 || marker == 0xc2) {  // SOF
            if (size < 6) return {};
            frame = true;
            progressive = marker == 0xc2;
            component_count = s[5];
            if (component_count < 1 || component_count > 4 ||
                size < 6 + 3 * size_t(component_count))
                return {};
            for (int c = 0; c < component_count; ++c)
                components[c] = {s[6 + 3 * c], s[6 + 3 * c + 2], false};
        } else if (marker == 0xda) {  // SOS, then entropy-coded data up to the next marker
            if (!frame || size < 1) return {};
            const int scan_count = s[0];
            if (scan_count < 1 || size < 1 + 2 * size_t(scan_count) + 3) return {};
            const uint8_t spectral_start = s[1 + 2 * scan_count];
            const uint8_t approx_high = s[1 + 2 * scan_count + 2] >> 4;
            const bool needs_dc = !progressive || (spectral_start == 0 && approx_high == 0);
            const bool needs_ac = !progressive || spectral_start != 0;
            for (int k = 0; k < scan_count; ++k) {
                const int id = s[1 + 2 * k], dc = s[2 + 2 * k] >> 4, ac = s[2 + 2 * k] & 15;
                int c = 0;  // the first component with this id, as stb matches them
                while (c < component_count && components[c].id != id) ++c;
                if (c == component_count || dc > 3 || ac > 3 || components[c].quant > 3)
                    return {};  // stb refuses these itself
                if (!quant_defined[components[c].quant])
                    return "its scan uses quantization table " +
                           std::to_string(components[c].quant) + ", which it never defines";
                if (needs_dc && !dc_defined[dc])
                    return "its scan uses DC Huffman table " + std::to_string(dc) +
                           ", which it never defines";
                if (needs_ac && !ac_defined[ac])
                    return "its scan uses AC Huffman table " + std::to_string(ac) +
                           ", which it never defines";
                // Baseline scans decode every block of their components; a progressive
                // component's coefficients are cleared by its first DC scan.
                if (!progressive || (spectral_start == 0 && approx_high == 0))
                    components[c].scanned = true;
            }
            i += 2 + length;
            while (i + 1 < n &&
                   !(p[i] == 0xff && p[i + 1] != 0x00 && !(p[i + 1] >= 0xd0 && p[i + 1] <= 0xd7)))
                ++i;
            continue;
        }
        i += 2 + length;
    }
    if (!frame) return {};
    for (int c = 0; c < component_count; ++c)
        if (!components[c].scanned)
            return "component " + std::to_string(components[c].id) + " is in no " +
                   (progressive ? "first DC scan" : "scan");
    return {};
}

}  // namespace tessera::io::detail
