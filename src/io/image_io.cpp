#include "tessera/io/image_io.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <climits>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <new>
#include <system_error>

#include "image_codecs.h"

namespace tessera::io {

namespace {

using detail::in_quotes;

std::string errno_text(int err) { return std::generic_category().message(err); }

// The first bytes of data that is neither format, for the message.
std::string leading_bytes(const uint8_t* p, size_t n) {
    static const char digits[] = "0123456789abcdef";
    std::string text;
    for (size_t i = 0; i < std::min<size_t>(n, 4); ++i) {
        if (i) text += ' ';
        text += digits[p[i] >> 4];
        text += digits[p[i] & 15];
    }
    return text;
}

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

Status read_file(const std::string& path, std::vector<uint8_t>& bytes) {
    FileDescriptor fd(::open(path.c_str(), O_RDONLY | O_CLOEXEC));
    if (fd.get() < 0) {
        const int err = errno;
        return {ErrorCode::io_error, "cannot open " + in_quotes(path) + ": " + errno_text(err)};
    }
    struct stat st;
    if (::fstat(fd.get(), &st) != 0) {
        const int err = errno;
        return {ErrorCode::io_error, "cannot read " + in_quotes(path) + ": " + errno_text(err)};
    }
    if (S_ISDIR(st.st_mode)) {
        return {ErrorCode::io_error, "cannot read " + in_quotes(path) + ": " + errno_text(EISDIR)};
    }
    // No file this library reads (an image of at most 8192x8192, a scene) needs more; the limit
    // also stops an endless special file (a pipe, /dev/zero) from eating all memory.
    constexpr size_t kMaxBytes = size_t(INT_MAX);
    try {
        if (S_ISREG(st.st_mode) && st.st_size > 0) {
            bytes.reserve(std::min(size_t(st.st_size), kMaxBytes + 1));
        }
        size_t used = 0;
        for (;;) {
            if (bytes.size() - used < 65536) bytes.resize(std::max<size_t>(used * 2, used + 65536));
            const ssize_t n = ::read(fd.get(), bytes.data() + used, bytes.size() - used);
            if (n < 0) {
                const int err = errno;
                if (err == EINTR) continue;
                return {ErrorCode::io_error,
                        "cannot read " + in_quotes(path) + ": " + errno_text(err)};
            }
            if (n == 0) break;
            used += size_t(n);
            if (used > kMaxBytes) {
                return {ErrorCode::bad_format,
                        in_quotes(path) + " is larger than 2 GiB, too large to decode"};
            }
        }
        bytes.resize(used);
    } catch (const std::bad_alloc&) {
        return {ErrorCode::out_of_memory, "cannot allocate memory to read " + in_quotes(path)};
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

}  // namespace

Result<ColorImage> load_image_from_memory(const void* data, size_t size, const std::string& name) {
    if (size == 0) return {ErrorCode::bad_format, in_quotes(name) + " is empty"};
    if (data == nullptr) {
        return {ErrorCode::invalid_argument, "the data of " + in_quotes(name) +
                                                 " is a null pointer (" + std::to_string(size) +
                                                 " bytes)"};
    }
    // The format is the signature at byte 0, nothing else: no sniffing past leading bytes.
    const auto* bytes = static_cast<const uint8_t*>(data);
    if (detail::has_png_signature(bytes, size)) return detail::decode_png(bytes, size, name);
    if (detail::has_jpeg_signature(bytes, size)) return detail::decode_jpeg(bytes, size, name);
    return {ErrorCode::bad_format, in_quotes(name) + " is not a PNG or JPEG file (it starts with " +
                                       leading_bytes(bytes, size) + ")"};
}

const char* image_mime_type(std::span<const uint8_t> bytes) {
    if (detail::has_png_signature(bytes.data(), bytes.size())) return "image/png";
    if (detail::has_jpeg_signature(bytes.data(), bytes.size())) return "image/jpeg";
    return nullptr;
}

Result<ColorImage> load_image(const std::string& path) {
    std::vector<uint8_t> bytes;
    if (Status s = read_file(path, bytes); !s.ok()) return s;
    return load_image_from_memory(bytes.data(), bytes.size(), path);
}

Result<std::vector<uint8_t>> encode_png(const ColorImage& image) {
    if (image.empty()) return {ErrorCode::invalid_argument, "cannot encode an empty image as PNG"};
    return detail::encode_png(image);
}

Status save_png(const ColorImage& image, const std::string& path) {
    if (path.empty()) return {ErrorCode::invalid_argument, "cannot save a PNG to an empty path"};
    Result<std::vector<uint8_t>> png = encode_png(image);
    if (!png.ok())
        return {png.status().code(),
                "cannot save " + in_quotes(path) + ": " + png.status().message()};
    return write_file(path, *png);
}

Result<std::vector<uint8_t>> read_file(const std::string& path) {
    std::vector<uint8_t> bytes;
    if (Status s = read_file(path, bytes); !s.ok()) return s;
    return bytes;
}

Status write_file(const std::string& path, std::span<const uint8_t> bytes) {
    namespace fs = std::filesystem;
    if (path.empty()) return {ErrorCode::invalid_argument, "cannot write a file to an empty path"};
    const fs::path target(path);
    const std::string file_name = target.filename().string();
    if (file_name.empty() || file_name == "." || file_name == "..") {
        return {ErrorCode::invalid_argument, in_quotes(path) + " does not name a file"};
    }

    // Same directory as the target, so that the rename is atomic (same file system).
    std::string temp = (target.parent_path() / ("." + file_name + ".tmp.XXXXXX")).string();
    const std::string dir = target.parent_path().empty() ? "." : target.parent_path().string();
    FileDescriptor fd(::mkostemp(temp.data(), O_CLOEXEC));
    if (fd.get() < 0) {
        const int err = errno;
        return {ErrorCode::io_error, "cannot save " + in_quotes(path) +
                                         ": cannot create a temporary file in " + in_quotes(dir) +
                                         ": " + errno_text(err)};
    }
    auto fail = [&](const std::string& what, int err) -> Status {
        if (fd.get() >= 0) fd.close();
        ::unlink(temp.c_str());
        return {ErrorCode::io_error,
                "cannot save " + in_quotes(path) + ": " + what + ": " + errno_text(err)};
    };

    // mkstemp makes the file 0600; give it the permissions a plain open() would have.
    struct stat existing;
    const mode_t mode = ::stat(path.c_str(), &existing) == 0 && S_ISREG(existing.st_mode)
                            ? (existing.st_mode & 07777)
                            : (0666 & ~current_umask());
    if (::fchmod(fd.get(), mode) != 0) {
        const int err = errno;
        return fail("cannot set the permissions of " + in_quotes(temp), err);
    }

    const uint8_t* p = bytes.data();
    size_t left = bytes.size();
    while (left > 0) {
        const ssize_t n = ::write(fd.get(), p, left);
        if (n < 0) {
            const int err = errno;
            if (err == EINTR) continue;
            return fail("cannot write " + in_quotes(temp), err);
        }
        p += n;
        left -= size_t(n);
    }
    if (::fsync(fd.get()) != 0) {
        const int err = errno;
        return fail("cannot flush " + in_quotes(temp), err);
    }
    if (fd.close() != 0) {
        const int err = errno;
        return fail("cannot close " + in_quotes(temp), err);
    }
    if (::rename(temp.c_str(), path.c_str()) != 0) {
        const int err = errno;
        return fail("cannot rename " + in_quotes(temp) + " to it", err);
    }
    return Status::success();
}

}  // namespace tessera::io
