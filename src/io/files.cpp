#include "tessera/io/files.h"

#include <dirent.h>
#include <fcntl.h>
#include <limits.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <new>
#include <system_error>

namespace tessera::io {

namespace {

std::string in_quotes(const std::string& name) { return "'" + name + "'"; }

std::string errno_text(int err) { return std::generic_category().message(err); }

class FileDescriptor {
  public:
    explicit FileDescriptor(int fd) : fd_(fd) {}
    ~FileDescriptor() {
        if (fd_ >= 0) ::close(fd_);
    }
    FileDescriptor(const FileDescriptor&) = delete;
    FileDescriptor& operator=(const FileDescriptor&) = delete;
    int get() const { return fd_; }
    // Closes now, reporting the error that a deferred write may only surface here.
    int close() {
        const int r = ::close(fd_);
        fd_ = -1;
        return r;
    }

  private:
    int fd_;
};

// "a FIFO", "a directory", ...: what a file that is not regular is, for messages.
const char* kind_of(mode_t mode) {
    if (S_ISDIR(mode)) return "a directory";
    if (S_ISFIFO(mode)) return "a FIFO";
    if (S_ISCHR(mode)) return "a character device";
    if (S_ISBLK(mode)) return "a block device";
    if (S_ISSOCK(mode)) return "a socket";
    return "not a regular file";
}

Status write_all(int fd, const uint8_t* p, size_t left, const std::string& what) {
    while (left > 0) {
        const ssize_t n = ::write(fd, p, left);
        if (n < 0) {
            const int err = errno;
            if (err == EINTR) continue;
            return {ErrorCode::io_error, what + ": " + errno_text(err)};
        }
        p += n;
        left -= size_t(n);
    }
    return Status::success();
}

// The umask cannot be read without setting it (which races with other threads), except
// through /proc; 022 is the usual value when /proc is not there.
mode_t current_umask() {
    std::ifstream status("/proc/self/status");
    std::string line;
    while (std::getline(status, line)) {
        if (line.rfind("Umask:", 0) == 0) {
            try {
                return mode_t(std::stoul(line.substr(6), nullptr, 8)) & 0777;
            } catch (const std::exception&) {
                break;
            }
        }
    }
    return 022;
}

// --- Temporary files the signal handler removes -------------------------------------------
// A fixed table, so that the handler touches no allocator: a slot is claimed (1), filled, then
// published (2); the handler unlinks the published ones. A run with more pending outputs than
// slots still works; the extra ones are just not cleaned up on a signal.
constexpr int kSlots = 64;
struct PendingTemp {
    std::atomic<int> state{0};
    char path[PATH_MAX];
};
PendingTemp g_pending[kSlots];

extern "C" void remove_pending_temps(int sig) {
    for (PendingTemp& p : g_pending)
        if (p.state.load(std::memory_order_acquire) == 2) ::unlink(p.path);
    // SA_RESETHAND restored the default action: the signal ends the process as it would have.
    ::raise(sig);
}

void install_signal_cleanup() {
    static std::once_flag once;
    std::call_once(once, [] {
        for (int sig : {SIGINT, SIGTERM, SIGHUP}) {
            struct sigaction old {};
            if (::sigaction(sig, nullptr, &old) != 0) continue;
            const bool is_default = !(old.sa_flags & SA_SIGINFO) && old.sa_handler == SIG_DFL;
            if (!is_default) continue;  // the program's own handler, or ignored: leave it
            struct sigaction sa {};
            sa.sa_handler = remove_pending_temps;
            sigemptyset(&sa.sa_mask);
            sa.sa_flags = SA_RESETHAND;
            ::sigaction(sig, &sa, nullptr);
        }
    });
}

int publish_temp(const std::string& path) {
    if (path.size() >= PATH_MAX) return -1;
    for (int i = 0; i < kSlots; ++i) {
        int expected = 0;
        if (g_pending[i].state.compare_exchange_strong(expected, 1)) {
            std::memcpy(g_pending[i].path, path.c_str(), path.size() + 1);
            g_pending[i].state.store(2, std::memory_order_release);
            return i;
        }
    }
    return -1;
}

void retire_temp(int slot) {
    if (slot >= 0) g_pending[slot].state.store(0, std::memory_order_release);
}

// --- Stale temporary files -----------------------------------------------------------------
constexpr char kTempPrefix[] = ".tessera-";
constexpr std::time_t kStaleSeconds = 600;

// Removes .tessera-<pid>-XXXXXX files in `dir` whose process no longer exists and that are
// older than kStaleSeconds.
void sweep_stale_temps(const std::string& dir) {
    DIR* d = ::opendir(dir.c_str());
    if (!d) return;
    const pid_t self = ::getpid();
    while (const dirent* e = ::readdir(d)) {
        const char* name = e->d_name;
        const size_t prefix = sizeof kTempPrefix - 1;
        if (std::strncmp(name, kTempPrefix, prefix) != 0) continue;
        char* end = nullptr;
        errno = 0;
        const long pid = std::strtol(name + prefix, &end, 10);
        if (errno || pid <= 0 || end == name + prefix || *end != '-' || std::strlen(end) != 7)
            continue;
        if (pid_t(pid) == self || ::kill(pid_t(pid), 0) == 0 || errno != ESRCH) continue;
        const std::string file = dir + "/" + name;
        struct stat st;
        // Ten minutes old at least: a process in another PID namespace writing into a shared
        // folder has a number that does not exist here, and its file must not go mid-write.
        if (::lstat(file.c_str(), &st) == 0 && S_ISREG(st.st_mode) &&
            st.st_mtime < std::time(nullptr) - kStaleSeconds)
            ::unlink(file.c_str());
    }
    ::closedir(d);
}

// Follows symbolic links at `path` to the file they name (which need not exist).
Result<std::string> follow_links(const std::string& path) {
    namespace fs = std::filesystem;
    fs::path p(path);
    for (int hops = 0; hops < 40; ++hops) {
        struct stat st;
        if (::lstat(p.c_str(), &st) != 0 || !S_ISLNK(st.st_mode)) return p.string();
        std::error_code ec;
        const fs::path to = fs::read_symlink(p, ec);
        if (ec) {
            return {ErrorCode::io_error, "cannot follow the symbolic link " +
                                             in_quotes(p.string()) + ": " + ec.message()};
        }
        p = to.is_absolute() ? to : p.parent_path() / to;
    }
    return {ErrorCode::io_error, in_quotes(path) + ": too many levels of symbolic links"};
}

}  // namespace

Result<std::vector<uint8_t>> read_file(const std::string& path) { return read_file(path, {}); }

Result<std::vector<uint8_t>> read_file(const std::string& path,
                                       const std::function<Status(uint64_t size)>& check_size) {
    // O_NONBLOCK: opening a FIFO must not wait for a writer; it is refused below anyway.
    FileDescriptor fd(::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK | O_NOCTTY));
    if (fd.get() < 0) {
        const int err = errno;
        return Status{ErrorCode::io_error,
                      "cannot open " + in_quotes(path) + ": " + errno_text(err)};
    }
    struct stat st;
    if (::fstat(fd.get(), &st) != 0) {
        const int err = errno;
        return Status{ErrorCode::io_error,
                      "cannot read " + in_quotes(path) + ": " + errno_text(err)};
    }
    if (!S_ISREG(st.st_mode)) {
        return Status{ErrorCode::io_error, "cannot read " + in_quotes(path) + ": it is " +
                                               kind_of(st.st_mode) + ", not a regular file"};
    }
    if (uint64_t(st.st_size) > kMaxReadBytes) {
        return Status{ErrorCode::bad_format, in_quotes(path) + " is " + std::to_string(st.st_size) +
                                                 " bytes, larger than 2 GiB"};
    }
    if (check_size) {
        if (Status s = check_size(uint64_t(st.st_size)); !s.ok()) return s;
    }
    std::vector<uint8_t> bytes;
    try {
        // One byte more than the size: a file that grew while being read is read to its end
        // (up to the limit), not cut.
        bytes.resize(size_t(st.st_size) + 1);
        size_t used = 0;
        for (;;) {
            if (used == bytes.size()) {
                if (used > kMaxReadBytes)
                    return Status{ErrorCode::bad_format,
                                  in_quotes(path) + " grew past 2 GiB while it was read"};
                bytes.resize(std::min<size_t>(used * 2, kMaxReadBytes + 1));
            }
            const ssize_t n = ::read(fd.get(), bytes.data() + used, bytes.size() - used);
            if (n < 0) {
                const int err = errno;
                if (err == EINTR) continue;
                return Status{ErrorCode::io_error,
                              "cannot read " + in_quotes(path) + ": " + errno_text(err)};
            }
            if (n == 0) break;
            used += size_t(n);
        }
        bytes.resize(used);
    } catch (const std::bad_alloc&) {
        return Status{ErrorCode::out_of_memory,
                      "cannot allocate memory to read " + in_quotes(path)};
    }
    return bytes;
}

OutputFiles::~OutputFiles() {
    for (Output& o : outputs_) discard(o);
}

void OutputFiles::discard(Output& o) {
    if (!o.temp.empty()) ::unlink(o.temp.c_str());
    retire_temp(o.slot);
    o.slot = -1;
    o.temp.clear();
}

Status OutputFiles::stage(const std::string& path, std::span<const uint8_t> bytes,
                          const std::string& what) {
    const std::span<const uint8_t> whole[1] = {bytes};
    return stage(path, FilePieces(whole), what);
}

Status OutputFiles::stage(const std::string& path, FilePieces pieces, const std::string& what) {
    namespace fs = std::filesystem;
    Output o;
    o.path = path;
    o.label = what.empty() ? in_quotes(path) : what + " " + in_quotes(path);
    const auto refused = [&](ErrorCode code, const std::string& why) -> Status {
        return {code, "cannot write " + o.label + ": " + why};
    };
    if (path.empty()) return {ErrorCode::invalid_argument, "cannot write a file to an empty path"};
    Result<std::string> target = follow_links(path);
    if (!target.ok()) return refused(ErrorCode::io_error, target.status().message());
    o.target = *target;
    const fs::path target_path(o.target);
    o.name = target_path.filename().string();
    if (o.name.empty() || o.name == "." || o.name == "..")
        return refused(ErrorCode::invalid_argument, "it does not name a file");
    const std::string dir =
        target_path.parent_path().empty() ? "." : target_path.parent_path().string();

    struct stat st;
    mode_t mode = 0;
    if (::stat(o.target.c_str(), &st) == 0) {
        if (S_ISCHR(st.st_mode) || S_ISFIFO(st.st_mode)) {
            o.through = true;
            try {
                for (const std::span<const uint8_t> piece : pieces)
                    o.through_bytes.insert(o.through_bytes.end(), piece.begin(), piece.end());
            } catch (const std::bad_alloc&) {
                return refused(ErrorCode::out_of_memory, "out of memory");
            }
        } else if (!S_ISREG(st.st_mode)) {
            return refused(ErrorCode::io_error, std::string("it is ") + kind_of(st.st_mode) +
                                                    ", which is never replaced");
        }
        o.exists = true;
        o.dev = st.st_dev;
        o.ino = st.st_ino;
        mode = st.st_mode & 07777;
    } else {
        const int err = errno;
        if (err != ENOENT) return refused(ErrorCode::io_error, errno_text(err));
        struct stat dir_st;
        if (::stat(dir.c_str(), &dir_st) != 0) {
            const int derr = errno;
            return refused(ErrorCode::io_error,
                           "its folder " + in_quotes(dir) + ": " + errno_text(derr));
        }
        if (!S_ISDIR(dir_st.st_mode))
            return refused(ErrorCode::io_error, in_quotes(dir) + " is not a directory");
        o.dev = dir_st.st_dev;
        o.ino = dir_st.st_ino;
        mode = 0666 & ~current_umask();
    }
    for (const Output& other : outputs_) {
        // Two outputs written through to one device (--out /dev/null --stats /dev/null) lose
        // nothing; one file replaced twice loses one of them.
        if (o.through && other.through) continue;
        if (other.exists == o.exists && other.dev == o.dev && other.ino == o.ino &&
            (o.exists || other.name == o.name)) {
            return refused(ErrorCode::invalid_argument,
                           "it is the same file as " + other.label + "; one would be lost");
        }
    }
    if (o.through) {
        try {
            outputs_.push_back(std::move(o));
        } catch (const std::bad_alloc&) {
            return refused(ErrorCode::out_of_memory, "out of memory");
        }
        return Status::success();
    }

    install_signal_cleanup();
    sweep_stale_temps(dir);
    // Same folder as the target, so that the rename is atomic (same file system); a short name
    // of its own, so that a target name of NAME_MAX bytes still leaves room.
    std::string temp = dir + "/" + kTempPrefix + std::to_string(::getpid()) + "-XXXXXX";
    FileDescriptor fd(::mkostemp(temp.data(), O_CLOEXEC));
    if (fd.get() < 0) {
        const int err = errno;
        return refused(ErrorCode::io_error, "cannot create a temporary file in " + in_quotes(dir) +
                                                ": " + errno_text(err));
    }
    o.temp = temp;
    o.slot = publish_temp(temp);
    auto fail = [&](const std::string& what_failed, int err) -> Status {
        if (fd.get() >= 0) fd.close();
        discard(o);
        return refused(ErrorCode::io_error, what_failed + ": " + errno_text(err));
    };
    // mkstemp makes the file 0600; give it the permissions a plain open() would have.
    if (::fchmod(fd.get(), mode) != 0)
        return fail("cannot set the permissions of " + in_quotes(temp), errno);
    for (const std::span<const uint8_t> piece : pieces) {
        if (Status s =
                write_all(fd.get(), piece.data(), piece.size(), "cannot write " + in_quotes(temp));
            !s.ok()) {
            fd.close();
            discard(o);
            return refused(ErrorCode::io_error, s.message());
        }
    }
    if (::fsync(fd.get()) != 0) return fail("cannot flush " + in_quotes(temp), errno);
    if (fd.close() != 0) return fail("cannot close " + in_quotes(temp), errno);
    try {
        outputs_.push_back(std::move(o));
    } catch (const std::bad_alloc&) {
        discard(o);
        return refused(ErrorCode::out_of_memory, "out of memory");
    }
    return Status::success();
}

Status OutputFiles::check_not_input(const std::string& input, const std::string& what) const {
    struct stat st;
    if (::stat(input.c_str(), &st) != 0) return Status::success();  // gone: nothing to destroy
    for (const Output& o : outputs_) {
        if (o.exists && o.dev == st.st_dev && o.ino == st.st_ino) {
            return {ErrorCode::invalid_argument, "cannot write " + o.label + ": it is " + what +
                                                     " " + in_quotes(input) +
                                                     ", which this run reads"};
        }
    }
    return Status::success();
}

Status OutputFiles::commit() {
    // Devices and FIFOs first: they cannot be undone, so they go before anything is replaced.
    for (Output& o : outputs_) {
        if (!o.through) continue;
        // O_NONBLOCK: a FIFO without a reader is an error (ENXIO), not a wait forever.
        FileDescriptor fd(::open(o.target.c_str(), O_WRONLY | O_CLOEXEC | O_NONBLOCK | O_NOCTTY));
        if (fd.get() < 0) {
            const int err = errno;
            return {ErrorCode::io_error,
                    "cannot write " + o.label + ": " +
                        (err == ENXIO ? "the FIFO has no reader" : errno_text(err))};
        }
        const int flags = ::fcntl(fd.get(), F_GETFL);
        if (flags >= 0) ::fcntl(fd.get(), F_SETFL, flags & ~O_NONBLOCK);
        if (Status s = write_all(fd.get(), o.through_bytes.data(), o.through_bytes.size(),
                                 "cannot write " + o.label);
            !s.ok())
            return s;
        if (fd.close() != 0) {
            const int err = errno;
            return {ErrorCode::io_error, "cannot write " + o.label + ": " + errno_text(err)};
        }
        o.through_bytes.clear();
        o.through_bytes.shrink_to_fit();
    }
    for (Output& o : outputs_) {
        if (o.through) continue;
        if (::rename(o.temp.c_str(), o.target.c_str()) != 0) {
            const int err = errno;
            return {ErrorCode::io_error, "cannot write " + o.label + ": cannot rename " +
                                             in_quotes(o.temp) + " to it: " + errno_text(err)};
        }
        retire_temp(o.slot);
        o.slot = -1;
        o.temp.clear();
    }
    outputs_.clear();
    return Status::success();
}

Status write_file(const std::string& path, std::span<const uint8_t> bytes) {
    const std::span<const uint8_t> whole[1] = {bytes};
    return write_file(path, FilePieces(whole));
}

Status write_file(const std::string& path, FilePieces pieces) {
    OutputFiles out;
    if (Status s = out.stage(path, pieces); !s.ok()) return s;
    return out.commit();
}

}  // namespace tessera::io
