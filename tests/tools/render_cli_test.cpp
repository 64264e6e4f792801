// tessera-render as a user runs it: it writes a PNG that loads back at the asked size, reports
// the frame time, and rejects bad options with exit status 2.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdio>
#include <filesystem>
#include <string>

#include "tessera/io/image_io.h"

namespace {

struct CommandResult {
    int status;
    std::string output;
};

CommandResult run(const std::string& args) {
    const std::string command = std::string(TESSERA_RENDER_PATH) + " " + args + " 2>&1";
    CommandResult r{-1, {}};
    FILE* p = popen(command.c_str(), "r");
    if (!p) return r;
    char buffer[512];
    while (fgets(buffer, sizeof buffer, p)) r.output += buffer;
    const int status = pclose(p);
    r.status = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    return r;
}

TEST(RenderCli, WritesTheDemoAtTheAskedSize) {
    const std::filesystem::path dir = TESSERA_TEST_TMPDIR;
    std::filesystem::create_directories(dir);
    const std::string out = (dir / "demo_small.png").string();
    std::filesystem::remove(out);
    const CommandResult r = run("--size 96x54 --shadow-map 128 --frames 3 --out " + out);
    ASSERT_EQ(r.status, 0) << r.output;
    EXPECT_NE(r.output.find("wrote " + out), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("median"), std::string::npos) << r.output;
    auto image = tessera::io::load_image(out);
    ASSERT_TRUE(image.ok()) << image.status().message();
    EXPECT_EQ(image->width(), 96);
    EXPECT_EQ(image->height(), 54);
    // Not just the background: the scene is in the picture.
    int lit = 0;
    for (const tessera::Rgba8& p : image->pixels()) lit += p.r > 100;
    EXPECT_GT(lit, 96 * 54 / 10);
}

TEST(RenderCli, BadOptionsAreUsageErrors) {
    for (const char* args :
         {"--size 0x10", "--size 10", "--frames -1", "--bogus", "--shadow-map 99999", "--out"}) {
        const CommandResult r = run(args);
        EXPECT_EQ(r.status, 2) << args << ": " << r.output;
        EXPECT_NE(r.output.find("tessera-render:"), std::string::npos) << args;
    }
}

TEST(RenderCli, UnwritableOutputIsAnErrorNotACrash) {
    const CommandResult r = run("--size 16x16 --out /nonexistent-dir/x.png");
    EXPECT_EQ(r.status, 1) << r.output;
    EXPECT_NE(r.output.find("/nonexistent-dir/x.png"), std::string::npos) << r.output;
}

}  // namespace
