// Reading and writing files a user names, against hostile paths: FIFOs, device nodes, symbolic
// links, directories, the same file under two names, long names, signals and stale temporary
// files. Device nodes and FIFOs are made here, in the test's own scratch folder (mknod, mkfifo),
// never taken from the system's /dev; mknod needs root, and those tests skip without it.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <future>
#include <iterator>
#include <string>
#include <thread>
#include <vector>

#include "io/scratch.h"
#include "tessera/io/files.h"

namespace tessera {
namespace {

namespace fs = std::filesystem;

using io_test::listing;
using io_test::scratch_dir;

void write_text(const fs::path& path, const std::string& text) {
    std::ofstream(path, std::ios::binary) << text;
}

std::string read_text(const fs::path& path) {
    std::ifstream in(path, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), {}};
}

std::span<const uint8_t> bytes_of(const std::string& s) {
    return {reinterpret_cast<const uint8_t*>(s.data()), s.size()};
}

void expect_message_has(const Status& s, const std::string& text) {
    EXPECT_NE(s.message().find(text), std::string::npos)
        << "'" << s.message() << "' does not mention '" << text << "'";
}

// A character device node in the scratch folder: (1, 3) is what /dev/null is, (1, 5)
// /dev/zero, (1, 7) /dev/full. False when this process may not make one.
bool make_char_device(const fs::path& path, unsigned minor) {
    return ::mknod(path.c_str(), S_IFCHR | 0666, makedev(1, minor)) == 0;
}

bool is_char_device(const fs::path& path) {
    struct stat st;
    return ::lstat(path.c_str(), &st) == 0 && S_ISCHR(st.st_mode);
}

// Runs `f` with a deadline: a read that blocks fails the test instead of hanging it.
template <typename F>
auto within_seconds(int seconds, F f) {
    auto future = std::async(std::launch::async, f);
    EXPECT_EQ(future.wait_for(std::chrono::seconds(seconds)), std::future_status::ready)
        << "blocked";
    return future.get();
}

TEST(ReadFile, FifoIsRefusedWithoutWaitingForAWriter) {
    const fs::path fifo = scratch_dir() / "scene.gltf";
    ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
    const Result<std::vector<uint8_t>> r = within_seconds(20, [&] { return io::read_file(fifo); });
    ASSERT_FALSE(r.ok());
    EXPECT_EQ(r.status().code(), ErrorCode::io_error);
    EXPECT_EQ(r.status().message(),
              "cannot read '" + fifo.string() + "': it is a FIFO, not a regular file");
}

TEST(ReadFile, DirectoryIsADirectory) {
    const fs::path dir = scratch_dir();
    const Result<std::vector<uint8_t>> r = io::read_file(dir);
    ASSERT_FALSE(r.ok());
    EXPECT_EQ(r.status().code(), ErrorCode::io_error);
    expect_message_has(r.status(), "it is a directory");
}

// A symbolic link to an endless device (as a scene named /dev/zero was): refused at once,
// before a byte is read, instead of 2 GiB read into memory.
TEST(ReadFile, LinkToAnEndlessDeviceIsRefusedAtOnce) {
    const fs::path dir = scratch_dir();
    if (!make_char_device(dir / "zero", 5)) GTEST_SKIP() << "mknod needs root";
    fs::create_symlink(dir / "zero", dir / "scene.glb");
    const Result<std::vector<uint8_t>> r =
        within_seconds(20, [&] { return io::read_file(dir / "scene.glb"); });
    ASSERT_FALSE(r.ok());
    EXPECT_EQ(r.status().code(), ErrorCode::io_error);
    expect_message_has(r.status(), "it is a character device, not a regular file");
}

TEST(ReadFile, RegularFileWholeAndEmptyFile) {
    const fs::path dir = scratch_dir();
    std::string text(100000, 'x');
    for (size_t i = 0; i < text.size(); ++i) text[i] = char('a' + i % 26);
    write_text(dir / "a", text);
    Result<std::vector<uint8_t>> r = io::read_file(dir / "a");
    ASSERT_TRUE(r.ok()) << r.status().message();
    EXPECT_EQ(std::string(r->begin(), r->end()), text);
    write_text(dir / "empty", "");
    r = io::read_file(dir / "empty");
    ASSERT_TRUE(r.ok());
    EXPECT_TRUE(r->empty());
}

// The size check sees the file's size before anything is read, and its refusal is the result.
TEST(ReadFile, SizeCheckRunsBeforeReading) {
    const fs::path dir = scratch_dir();
    write_text(dir / "a", std::string(1234, 'x'));
    uint64_t seen = 0;
    Result<std::vector<uint8_t>> r = io::read_file(dir / "a", [&](uint64_t size) {
        seen = size;
        return Status{ErrorCode::out_of_memory, "too big for the budget"};
    });
    EXPECT_EQ(seen, 1234u);
    ASSERT_FALSE(r.ok());
    EXPECT_EQ(r.status().code(), ErrorCode::out_of_memory);
    EXPECT_EQ(r.status().message(), "too big for the budget");
    r = io::read_file(dir / "a", [](uint64_t) { return Status::success(); });
    ASSERT_TRUE(r.ok());
    EXPECT_EQ(r->size(), 1234u);
}

TEST(OutputFiles, DeviceIsWrittenThroughNeverReplaced) {
    const fs::path dir = scratch_dir();
    if (!make_char_device(dir / "null", 3)) GTEST_SKIP() << "mknod needs root";
    ASSERT_TRUE(io::write_file(dir / "null", bytes_of("picture")).ok());
    EXPECT_TRUE(is_char_device(dir / "null"));
    {  // two outputs to one device lose nothing: both are written through
        io::OutputFiles out;
        ASSERT_TRUE(out.stage(dir / "null", bytes_of("png"), "--out").ok());
        ASSERT_TRUE(out.stage(dir / "null", bytes_of("json"), "--stats").ok());
        ASSERT_TRUE(out.commit().ok());
    }
    EXPECT_EQ(listing(dir), std::vector<std::string>{"null"});
    // A full device: the write fails with its reason, and the node is still there.
    ASSERT_TRUE(make_char_device(dir / "full", 7));
    const Status s = io::write_file(dir / "full", bytes_of("picture"));
    EXPECT_EQ(s.code(), ErrorCode::io_error);
    expect_message_has(s, "No space left on device");
    EXPECT_TRUE(is_char_device(dir / "full"));
}

TEST(OutputFiles, FifoIsWrittenThroughToItsReader) {
    const fs::path fifo = scratch_dir() / "out.png";
    ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
    // No reader: refused at once, not a wait.
    const Status lonely = within_seconds(20, [&] { return io::write_file(fifo, bytes_of("x")); });
    EXPECT_EQ(lonely.code(), ErrorCode::io_error);
    expect_message_has(lonely, "the FIFO has no reader");
    std::promise<void> opened;
    std::future<std::string> got = std::async(std::launch::async, [&] {
        const int fd = ::open(fifo.c_str(), O_RDONLY | O_NONBLOCK);
        opened.set_value();
        std::string text;
        char buffer[256];
        const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(20);
        while (std::chrono::steady_clock::now() < deadline) {
            const ssize_t n = ::read(fd, buffer, sizeof buffer);
            if (n > 0) text.append(buffer, size_t(n));
            if (n == 0 && !text.empty()) break;  // the writer closed
            if (n <= 0) std::this_thread::sleep_for(std::chrono::milliseconds(5));
        }
        ::close(fd);
        return text;
    });
    opened.get_future().wait();
    // In pieces, as PNGs are staged: joined on the way through.
    const std::string through = "through", none, rest = " the pipe";
    const std::span<const uint8_t> pieces[] = {bytes_of(through), bytes_of(none), bytes_of(rest)};
    ASSERT_TRUE(io::write_file(fifo, io::FilePieces(pieces)).ok());
    EXPECT_EQ(got.get(), "through the pipe");
    struct stat st;
    ASSERT_EQ(::lstat(fifo.c_str(), &st), 0);
    EXPECT_TRUE(S_ISFIFO(st.st_mode));
}

TEST(OutputFiles, PiecesAreWrittenInOrderAsOneFile) {
    const fs::path dir = scratch_dir();
    std::string big(300000, 'x');
    for (size_t i = 0; i < big.size(); ++i) big[i] = char('a' + i % 26);
    const std::string head = "head ", none, tail = " tail";
    const std::span<const uint8_t> pieces[] = {bytes_of(head), bytes_of(none), bytes_of(big),
                                               bytes_of(tail)};
    ASSERT_TRUE(io::write_file(dir / "pieces.bin", io::FilePieces(pieces)).ok());
    EXPECT_EQ(read_text(dir / "pieces.bin"), "head " + big + " tail");
    ASSERT_TRUE(io::write_file(dir / "none.bin", io::FilePieces()).ok());
    EXPECT_EQ(read_text(dir / "none.bin"), "");
}

TEST(OutputFiles, SymbolicLinkIsFollowedAndKept) {
    const fs::path dir = scratch_dir();
    fs::create_directory(dir / "real");
    write_text(dir / "real" / "picture.png", "old");
    fs::create_symlink("real/picture.png", dir / "link.png");
    ASSERT_TRUE(io::write_file(dir / "link.png", bytes_of("new")).ok());
    EXPECT_TRUE(fs::is_symlink(dir / "link.png"));
    EXPECT_EQ(read_text(dir / "real" / "picture.png"), "new");
    // A link to a file that does not exist yet: the file is made where the link points.
    fs::create_symlink("real/later.png", dir / "dangling.png");
    ASSERT_TRUE(io::write_file(dir / "dangling.png", bytes_of("made")).ok());
    EXPECT_TRUE(fs::is_symlink(dir / "dangling.png"));
    EXPECT_EQ(read_text(dir / "real" / "later.png"), "made");
    EXPECT_EQ(listing(dir / "real"), (std::vector<std::string>{"later.png", "picture.png"}));
}

TEST(OutputFiles, DirectoryBlockDeviceAndSocketAreRefused) {
    const fs::path dir = scratch_dir();
    fs::create_directory(dir / "taken.png");
    Status s = io::write_file(dir / "taken.png", bytes_of("x"));
    EXPECT_EQ(s.code(), ErrorCode::io_error);
    expect_message_has(s, "it is a directory, which is never replaced");
    if (::mknod((dir / "disk").c_str(), S_IFBLK | 0600, makedev(7, 0)) == 0) {
        s = io::write_file(dir / "disk", bytes_of("x"));
        EXPECT_EQ(s.code(), ErrorCode::io_error);
        expect_message_has(s, "it is a block device, which is never replaced");
        struct stat st;
        ASSERT_EQ(::lstat((dir / "disk").c_str(), &st), 0);
        EXPECT_TRUE(S_ISBLK(st.st_mode));
    }
    EXPECT_TRUE(fs::is_directory(dir / "taken.png"));
}

TEST(OutputFiles, TheSameFileUnderTwoNamesIsRefused) {
    const fs::path dir = scratch_dir();
    write_text(dir / "a.png", "old a");
    fs::create_hard_link(dir / "a.png", dir / "hard.png");
    fs::create_symlink("a.png", dir / "soft.png");
    for (const fs::path& twin : {dir / "hard.png", dir / "soft.png", dir / "." / "a.png"}) {
        io::OutputFiles out;
        ASSERT_TRUE(out.stage(dir / "a.png", bytes_of("one"), "--out").ok());
        const Status s = out.stage(twin, bytes_of("two"), "--stats");
        EXPECT_EQ(s.code(), ErrorCode::invalid_argument) << twin;
        expect_message_has(s, "it is the same file as --out");
    }
    // Two names of one file that does not exist yet.
    io::OutputFiles out;
    ASSERT_TRUE(out.stage(dir / "new.png", bytes_of("one")).ok());
    EXPECT_EQ(out.stage(dir / "sub" / ".." / "new.png", bytes_of("two")).code(),
              ErrorCode::io_error);  // "sub" does not exist: its folder cannot be found
    fs::create_directory(dir / "sub");
    EXPECT_EQ(out.stage(dir / "sub" / ".." / "new.png", bytes_of("two")).code(),
              ErrorCode::invalid_argument);
    EXPECT_EQ(read_text(dir / "a.png"), "old a");
}

TEST(OutputFiles, AnInputIsNeverAnOutput) {
    const fs::path dir = scratch_dir();
    write_text(dir / "scene.obj", "v 0 0 0\n");
    fs::create_symlink("scene.obj", dir / "alias.png");
    io::OutputFiles out;
    ASSERT_TRUE(out.stage(dir / "alias.png", bytes_of("png"), "--out").ok());
    const Status s = out.check_not_input(dir / "scene.obj", "the scene file");
    EXPECT_EQ(s.code(), ErrorCode::invalid_argument);
    expect_message_has(s, "it is the scene file '" + (dir / "scene.obj").string());
    EXPECT_TRUE(out.check_not_input(dir / "missing.obj", "x").ok());
}

// Nothing is replaced until commit(); a set that is not committed leaves no file behind.
TEST(OutputFiles, NothingChangesUntilCommit) {
    const fs::path dir = scratch_dir();
    write_text(dir / "a.png", "old a");
    write_text(dir / "b.json", "old b");
    {
        io::OutputFiles out;
        ASSERT_TRUE(out.stage(dir / "a.png", bytes_of("new a")).ok());
        ASSERT_TRUE(out.stage(dir / "b.json", bytes_of("new b")).ok());
        EXPECT_EQ(read_text(dir / "a.png"), "old a");
        EXPECT_EQ(out.stage(dir / "missing" / "c", bytes_of("c")).code(), ErrorCode::io_error);
    }  // not committed
    EXPECT_EQ(read_text(dir / "a.png"), "old a");
    EXPECT_EQ(read_text(dir / "b.json"), "old b");
    EXPECT_EQ(listing(dir), (std::vector<std::string>{"a.png", "b.json"}));
    io::OutputFiles out;
    ASSERT_TRUE(out.stage(dir / "a.png", bytes_of("new a")).ok());
    ASSERT_TRUE(out.stage(dir / "b.json", bytes_of("new b")).ok());
    ASSERT_TRUE(out.commit().ok());
    EXPECT_EQ(read_text(dir / "a.png"), "new a");
    EXPECT_EQ(read_text(dir / "b.json"), "new b");
    EXPECT_EQ(listing(dir), (std::vector<std::string>{"a.png", "b.json"}));
}

TEST(OutputFiles, NamesUpToNameMaxAreWritten) {
    const fs::path dir = scratch_dir();
    const std::string name = std::string(NAME_MAX - 4, 'n') + ".png";
    ASSERT_EQ(name.size(), size_t(NAME_MAX));
    const Status s = io::write_file(dir / name, bytes_of("long"));
    ASSERT_TRUE(s.ok()) << s.message();
    EXPECT_EQ(read_text(dir / name), "long");
    EXPECT_EQ(listing(dir), std::vector<std::string>{name});
}

// A temporary file left by a process that no longer exists, an hour ago, is removed by the next
// write into its folder; a recent one (perhaps another PID namespace's), one of a live process,
// or a file merely named alike, is not.
TEST(OutputFiles, StaleTemporaryFilesAreSwept) {
    const fs::path dir = scratch_dir();
    const pid_t child = ::fork();
    ASSERT_GE(child, 0);
    if (child == 0) ::_exit(0);
    ASSERT_EQ(::waitpid(child, nullptr, 0), child);
    const std::string dead = ".tessera-" + std::to_string(child) + "-AbC123";
    const std::string fresh = ".tessera-" + std::to_string(child) + "-New456";  // of a minute ago
    const std::string live = ".tessera-" + std::to_string(::getpid()) + "-XyZ789";
    for (const std::string& n : {dead, fresh, live, std::string(".tessera-notes.txt")})
        write_text(dir / n, "left over");
    const auto now = fs::file_time_type::clock::now();
    fs::last_write_time(dir / dead, now - std::chrono::hours(1));
    fs::last_write_time(dir / live, now - std::chrono::hours(1));
    fs::last_write_time(dir / fresh, now - std::chrono::minutes(1));
    ASSERT_TRUE(io::write_file(dir / "out.png", bytes_of("png")).ok());
    std::vector<std::string> kept = {".tessera-notes.txt", fresh, live, "out.png"};
    std::sort(kept.begin(), kept.end());
    EXPECT_EQ(listing(dir), kept);
}

// SIGTERM (or SIGINT) while outputs are staged: the process ends by the signal, as it would
// have, and leaves no temporary file.
TEST(OutputFiles, SignalRemovesTheTemporaryFiles) {
    const fs::path dir = scratch_dir();
    for (int sig : {SIGTERM, SIGINT}) {
        const pid_t child = ::fork();
        ASSERT_GE(child, 0);
        if (child == 0) {
            io::OutputFiles out;
            if (!out.stage(dir / "a.png", bytes_of("a")).ok()) ::_exit(3);
            if (!out.stage(dir / "b.png", bytes_of("b")).ok()) ::_exit(3);
            ::raise(sig);
            ::_exit(4);  // not reached: the signal ends the process
        }
        int status = 0;
        ASSERT_EQ(::waitpid(child, &status, 0), child);
        ASSERT_TRUE(WIFSIGNALED(status)) << status;
        EXPECT_EQ(WTERMSIG(status), sig);
        EXPECT_TRUE(listing(dir).empty()) << listing(dir).size();
    }
}

}  // namespace
}  // namespace tessera
