// A main() for a fuzz target without libFuzzer: runs LLVMFuzzerTestOneInput once on each file
// named on the command line (a directory stands for the files in it, in name order), and with
// --mutations N also on N variants of each, made by seeded edits (flipped bits, bytes set to
// boundary values, runs inserted, erased or repeated, the end cut off). The variants depend only
// on the seed, the file's name and its bytes, never on time, coverage or the machine: the same
// command runs the same inputs everywhere, so its verdict is the same on every run.
//
// The test suite replays the committed corpora and regressions with it, with mutations, in every
// build (plain, ASan + UBSan, TSan) and under valgrind memcheck, where a libFuzzer binary cannot
// run. A failing input aborts the target, after this has printed its name and variant.
//
// Usage: replay_<target> [--mutations N] [--seed S] FILE_OR_DIR...
#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <random>
#include <string>
#include <system_error>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size);

namespace {

namespace fs = std::filesystem;

bool add_inputs(const fs::path& path, std::vector<fs::path>& inputs) {
    std::error_code ec;
    if (fs::is_directory(path, ec)) {
        std::vector<fs::path> files;
        for (const fs::directory_entry& e : fs::directory_iterator(path, ec))
            if (e.is_regular_file()) files.push_back(e.path());
        std::sort(files.begin(), files.end());
        inputs.insert(inputs.end(), files.begin(), files.end());
        return !ec;
    }
    if (!fs::is_regular_file(path, ec)) return false;
    inputs.push_back(path);
    return true;
}

// FNV-1a: a hash that is the same with every compiler and library, so a file's variants are.
uint64_t stable_hash(const std::string& text) {
    uint64_t h = 14695981039346656037ull;
    for (unsigned char c : text) h = (h ^ c) * 1099511628211ull;
    return h;
}

// One to eight edits of `bytes`, drawn from `rng`.
std::vector<uint8_t> mutate(std::vector<uint8_t> bytes, std::mt19937_64& rng) {
    static const uint8_t kBoundary[] = {0x00, 0x01, 0x7f, 0x80, 0xfe, 0xff};
    const auto below = [&](size_t n) { return n ? size_t(rng() % n) : 0; };
    const int edits = 1 + int(rng() % 8);
    for (int e = 0; e < edits; ++e) {
        const size_t at = below(bytes.size());
        switch (rng() % 6) {
            case 0:
                if (!bytes.empty()) bytes[at] ^= uint8_t(1u << (rng() % 8));
                break;
            case 1:
                if (!bytes.empty()) bytes[at] = kBoundary[rng() % sizeof kBoundary];
                break;
            case 2: {
                const size_t n = 1 + below(16);
                bytes.insert(bytes.begin() + std::ptrdiff_t(at), n, uint8_t(rng()));
                break;
            }
            case 3: {
                const size_t n = std::min(bytes.size() - at, 1 + below(16));
                bytes.erase(bytes.begin() + std::ptrdiff_t(at),
                            bytes.begin() + std::ptrdiff_t(at + n));
                break;
            }
            case 4: {
                if (bytes.empty()) break;
                const size_t from = below(bytes.size());
                const size_t n = std::min(bytes.size() - from, 1 + below(64));
                const std::vector<uint8_t> slice(bytes.begin() + std::ptrdiff_t(from),
                                                 bytes.begin() + std::ptrdiff_t(from + n));
                bytes.insert(bytes.begin() + std::ptrdiff_t(at), slice.begin(), slice.end());
                break;
            }
            default:
                bytes.resize(at);
                break;
        }
    }
    return bytes;
}

bool number_after(int& i, int argc, char** argv, unsigned long& value) {
    if (i + 1 >= argc) return false;
    char* end = nullptr;
    value = std::strtoul(argv[++i], &end, 10);
    return end && *end == '\0';
}

}  // namespace

int main(int argc, char** argv) {
    std::vector<fs::path> inputs;
    unsigned long mutations = 0, seed = 1;
    for (int i = 1; i < argc; ++i) {
        const std::string arg = argv[i];
        if (arg == "--mutations" || arg == "--seed") {
            if (!number_after(i, argc, argv, arg == "--seed" ? seed : mutations)) {
                std::fprintf(stderr, "replay: %s needs a number\n", arg.c_str());
                return 2;
            }
            continue;
        }
        if (!add_inputs(argv[i], inputs)) {
            std::fprintf(stderr, "replay: %s is neither a file nor a directory\n", argv[i]);
            return 2;
        }
    }
    size_t runs = 0;
    for (const fs::path& input : inputs) {
        std::ifstream in(input, std::ios::binary);
        const std::vector<uint8_t> bytes{std::istreambuf_iterator<char>(in),
                                         std::istreambuf_iterator<char>()};
        if (!in.good() && !in.eof()) {
            std::fprintf(stderr, "replay: cannot read %s\n", input.c_str());
            return 2;
        }
        std::fprintf(stderr, "replay: %s (%zu bytes)\n", input.c_str(), bytes.size());
        // libFuzzer passes a valid pointer for an empty input too.
        static const uint8_t empty = 0;
        LLVMFuzzerTestOneInput(bytes.empty() ? &empty : bytes.data(), bytes.size());
        ++runs;
        std::mt19937_64 rng(stable_hash(input.filename().string()) ^
                            (seed * 0x9e3779b97f4a7c15ull));
        for (unsigned long m = 0; m < mutations; ++m) {
            const std::vector<uint8_t> variant = mutate(bytes, rng);
            // Printed only when it fails: the target aborts before the next line.
            std::fprintf(stderr, "\rreplay: %s, variant %lu of seed %lu  ", input.c_str(), m + 1,
                         seed);
            LLVMFuzzerTestOneInput(variant.empty() ? &empty : variant.data(), variant.size());
            ++runs;
        }
        if (mutations) std::fprintf(stderr, "\n");
    }
    std::fprintf(stderr, "replay: %zu runs on %zu inputs, all passed\n", runs, inputs.size());
    return 0;
}
