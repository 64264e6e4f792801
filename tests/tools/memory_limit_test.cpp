// tessera-render under a real memory limit, as containers set one (a cgroup), not only
// RLIMIT_AS: a scene that needs more than fits is refused with exit 1 and a message naming
// the file and both sizes, instead of the process being killed by the OOM killer without a word.
// The cgroup is made for the test and removed after it; without the rights to make one (not
// root, no writable cgroup file system) the test skips.
#include <gtest/gtest.h>
#include <unistd.h>
#include <zlib.h>

#include <chrono>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "cli_support.h"
#include "scene/eight_images_scene.h"

namespace {

namespace fs = std::filesystem;
using cli_test::CommandResult;
using cli_test::run_command;

// A PNG of `w` x `h` whose rows are all zero, deflated by zlib: 8192 x 8192 in about 250 KB.
std::vector<uint8_t> flat_png(uint32_t w, uint32_t h) {
    const auto put32 = [](std::vector<uint8_t>& out, uint32_t v) {
        for (int s = 24; s >= 0; s -= 8) out.push_back(uint8_t(v >> s));
    };
    const auto chunk = [&](std::vector<uint8_t>& png, const char* type,
                           const std::vector<uint8_t>& data) {
        put32(png, uint32_t(data.size()));
        const size_t start = png.size();
        png.insert(png.end(), type, type + 4);
        png.insert(png.end(), data.begin(), data.end());
        put32(png, uint32_t(crc32(0, png.data() + start, uInt(png.size() - start))));
    };
    z_stream z{};
    deflateInit(&z, 9);
    std::vector<uint8_t> row(size_t(w) * 4 + 1, 0), packed;
    std::vector<uint8_t> out(1 << 16);
    for (uint32_t y = 0; y < h; ++y) {
        z.next_in = row.data();
        z.avail_in = uInt(row.size());
        const int flush = y + 1 == h ? Z_FINISH : Z_NO_FLUSH;
        do {
            z.next_out = out.data();
            z.avail_out = uInt(out.size());
            deflate(&z, flush);
            packed.insert(packed.end(), out.data(), out.data() + (out.size() - z.avail_out));
        } while (z.avail_out == 0);
    }
    deflateEnd(&z);
    std::vector<uint8_t> png = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'}, ihdr;
    put32(ihdr, w);
    put32(ihdr, h);
    for (uint8_t b : {8, 6, 0, 0, 0}) ihdr.push_back(b);
    chunk(png, "IHDR", ihdr);
    chunk(png, "IDAT", packed);
    chunk(png, "IEND", {});
    return png;
}

fs::path write_big_scene(const fs::path& dir) {
    return tessera::scene_test::write_eight_images_scene(dir, flat_png(8192, 8192));
}

// A memory cgroup of its own (v1 or v2), removed when the test ends.
class MemoryCgroup {
  public:
    explicit MemoryCgroup(uint64_t limit) {
        const std::string name = "tessera-test-" + std::to_string(::getpid());
        for (const auto& [root, file] :
             {std::pair<std::string, std::string>{"/sys/fs/cgroup/memory", "memory.limit_in_bytes"},
              {"/sys/fs/cgroup", "memory.max"}}) {
            std::error_code ec;
            const fs::path dir = fs::path(root) / name;
            if (!fs::exists(fs::path(root) / file, ec) &&
                !fs::exists(fs::path(root) / "cgroup.procs", ec))
                continue;
            if (!fs::create_directory(dir, ec) || ec) continue;
            std::ofstream(dir / file) << limit;
            std::ifstream check(dir / file);
            uint64_t set = 0;
            if (check >> set && set >= limit / 2 && set <= limit) {
                dir_ = dir;
                return;
            }
            fs::remove(dir, ec);
        }
    }
    ~MemoryCgroup() {
        if (dir_.empty()) return;
        // The process has exited; its cgroup empties a moment later.
        for (int i = 0; i < 50; ++i) {
            std::error_code ec;
            if (fs::remove(dir_, ec) || !fs::exists(dir_)) return;
            std::this_thread::sleep_for(std::chrono::milliseconds(100));
        }
    }
    bool made() const { return !dir_.empty(); }
    fs::path procs() const { return dir_ / "cgroup.procs"; }

  private:
    fs::path dir_;
};

TEST(MemoryLimit, ASceneOverACgroupLimitIsRefusedNotKilled) {
    const fs::path dir = fs::path(TESSERA_TEST_TMPDIR) / "memory_limit";
    fs::remove_all(dir);
    fs::create_directories(dir);
    const fs::path scene = write_big_scene(dir);
    MemoryCgroup cgroup(512ull << 20);
    if (!cgroup.made()) GTEST_SKIP() << "cannot make a memory cgroup here (needs root)";
    // The shell moves itself into the cgroup (exit 77 when it may not), then becomes
    // tessera-render.
    const CommandResult r = run_command(
        "sh -c 'echo $$ > " + cgroup.procs().string() + " 2>/dev/null || exit 77; exec " +
        TESSERA_RENDER_PATH + " " + scene.string() + " --size 16x16 --shadow-map 16' 2>&1");
    if (r.status == 77) GTEST_SKIP() << "cannot move a process into the cgroup here";
    EXPECT_EQ(r.status, 1) << r.output;  // not killed (-1), not 0
    EXPECT_NE(r.output.find(scene.string() + ": image"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("more than the memory budget"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("memory available to this process"), std::string::npos) << r.output;
}

TEST(MemoryLimit, MemoryLimitOptionSetsTheBudget) {
    const fs::path dir = fs::path(TESSERA_TEST_TMPDIR) / "memory_limit_option";
    fs::remove_all(dir);
    fs::create_directories(dir);
    const fs::path scene = write_big_scene(dir);
    CommandResult r = run_command(std::string(TESSERA_RENDER_PATH) + " " + scene.string() +
                                  " --size 16x16 --memory-limit 300M 2>&1");
    EXPECT_EQ(r.status, 1) << r.output;
    EXPECT_NE(r.output.find("more than the memory budget of 300 MB (--memory-limit)"),
              std::string::npos)
        << r.output;
    r = run_command(std::string(TESSERA_RENDER_PATH) + " --memory-limit lots 2>&1");
    EXPECT_EQ(r.status, 2) << r.output;
    EXPECT_NE(r.output.find("--memory-limit wants a size"), std::string::npos) << r.output;
}

}  // namespace
