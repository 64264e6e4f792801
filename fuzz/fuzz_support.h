// What the fuzz targets share: a scratch directory per process for loaders that take a path,
// and the check that a failure is a proper Status (a code and a message), never a crash.
#pragma once

#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "tessera/status.h"

namespace tessera::fuzz {

// A fresh directory, made once per process under $TMPDIR (else /dev/shm, else /tmp) and
// removed at exit. Every exec overwrites the same few files in it, so nothing piles up.
inline const std::string& scratch_dir() {
    static const std::string dir = [] {
        const char* base = std::getenv("TMPDIR");
        if (!base || !*base) base = access("/dev/shm", W_OK) == 0 ? "/dev/shm" : "/tmp";
        std::string pattern = std::string(base) + "/tessera-fuzz-XXXXXX";
        if (!mkdtemp(pattern.data())) {
            std::perror("tessera fuzz: mkdtemp");
            std::abort();
        }
        static std::string removal;  // kept alive for the atexit handler
        removal = pattern;
        std::atexit([] { std::system(("rm -rf '" + removal + "'").c_str()); });
        return pattern;
    }();
    return dir;
}

// Writes `size` bytes to `path` (replacing it); aborts if that fails, since every later
// result would be meaningless.
inline void write_file_or_die(const std::string& path, const void* data, size_t size) {
    FILE* f = std::fopen(path.c_str(), "wb");
    if (!f || (size && std::fwrite(data, 1, size, f) != size) || std::fclose(f) != 0) {
        std::perror(("tessera fuzz: writing " + path).c_str());
        std::abort();
    }
}

// A refused input must say why: an error code other than ok and a non-empty message.
inline void require_explained(const Status& s, const char* what) {
    if (s.ok()) return;
    if (s.message().empty()) {
        std::fprintf(stderr, "%s failed with code %s and an empty message\n", what,
                     error_code_name(s.code()));
        std::abort();
    }
}

}  // namespace tessera::fuzz
