// What the command-line tests share: running a command, scratch files, comparing PNGs.
#pragma once

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdio>
#include <filesystem>
#include <string>

#include "tessera/io/image_io.h"

namespace cli_test {

namespace fs = std::filesystem;

struct CommandResult {
    int status;
    std::string output;  // what the command printed (redirect stderr in it to get both)
};

inline CommandResult run_command(const std::string& command) {
    CommandResult r{-1, {}};
    FILE* p = popen(command.c_str(), "r");
    if (!p) return r;
    char buffer[512];
    while (fgets(buffer, sizeof buffer, p)) r.output += buffer;
    const int status = pclose(p);
    r.status = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    return r;
}

// A fresh path in this test program's scratch folder `folder`.
inline fs::path scratch_path(const std::string& folder, const std::string& name) {
    const fs::path dir = fs::path(TESSERA_TEST_TMPDIR) / folder;
    fs::create_directories(dir);
    const fs::path p = dir / name;
    fs::remove(p);
    return p;
}

inline tessera::ColorImage load_png(const fs::path& path) {
    auto image = tessera::io::load_image(path.string());
    EXPECT_TRUE(image.ok()) << image.status().message();
    return image.ok() ? std::move(image.value()) : tessera::ColorImage{};
}

// Pixels that differ; -1 for different sizes.
inline int count_differences(const tessera::ColorImage& a, const tessera::ColorImage& b) {
    if (a.width() != b.width() || a.height() != b.height()) return -1;
    int n = 0;
    for (size_t i = 0; i < a.pixels().size(); ++i) n += !(a.pixels()[i] == b.pixels()[i]);
    return n;
}

}  // namespace cli_test
