#include "tessera/io/image_io.h"

#include <fcntl.h>
#include <stb_image.h>
#include <stb_image_write.h>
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

#include "jpeg_tables_check.h"
#include "png_chunks_check.h"

namespace tessera::io {

namespace {

std::string in_quotes(const std::string& name) { return "'" + name + "'"; }

std::string errno_text(int err) { return std::generic_category().message(err); }

std::string size_text(int width, int height) {
    return std::to_string(width) + "x" + std::to_string(height);
}

// stb's reasons are terse codes, and one of them can even be empty (an unknown PNG chunk whose
// type starts with a zero byte, as at the end of a truncated file).
std::string stb_reason() {
    const char* reason = stbi_failure_reason();
    if (reason == nullptr || *reason == '\0') return "corrupt or truncated data";
    const std::string r = reason;
    if (r == "outofdata") return "outofdata (the data ends too early)";
    return r;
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
    // stb takes an int length, so anything longer cannot be decoded anyway; the limit also
    // stops an endless special file (a pipe, /dev/zero) from eating all memory.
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

uint32_t big_endian(const uint8_t* p, int bytes) {
    uint32_t v = 0;
    for (int i = 0; i < bytes; ++i) v = (v << 8) | p[i];
    return v;
}

// The size a PNG or JPEG header claims, read here because stbi_info tries every format in turn
// and so reports a PNG it refuses as too large as an "unknown image type". Returns false when
// the data is neither or the header is not where it should be (stb then has its say).
bool header_size(const uint8_t* p, size_t n, uint32_t& width, uint32_t& height,
                 const char*& format) {
    static const uint8_t png_signature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
    if (n >= 8 && std::memcmp(p, png_signature, 8) == 0) {
        format = "PNG";
        if (n < 24 || std::memcmp(p + 12, "IHDR", 4) != 0) return false;
        width = big_endian(p + 16, 4);
        height = big_endian(p + 20, 4);
        return true;
    }
    if (n >= 3 && p[0] == 0xff && p[1] == 0xd8 && p[2] == 0xff) {
        format = "JPEG";
        size_t i = 2;
        while (i + 4 <= n) {
            if (p[i] != 0xff) return false;
            const uint8_t marker = p[i + 1];
            if (marker == 0xff) {  // fill byte
                ++i;
                continue;
            }
            if (marker == 0x01 || (marker >= 0xd0 && marker <= 0xd7)) {  // no length
                i += 2;
                continue;
            }
            const size_t length = big_endian(p + i + 2, 2);
            const bool sof = marker >= 0xc0 && marker <= 0xcf && marker != 0xc4 && marker != 0xc8 &&
                             marker != 0xcc;
            if (sof) {
                if (i + 9 > n) return false;
                height = big_endian(p + i + 5, 2);
                width = big_endian(p + i + 7, 2);
                return true;
            }
            if (marker == 0xd9 || marker == 0xda || length < 2) return false;
            i += 2 + length;
        }
    }
    return false;
}

struct PngSink {
    std::vector<uint8_t>* bytes;
    bool failed = false;
};

// Called from C code: nothing may propagate out of it.
void append_png(void* context, void* data, int size) {
    PngSink& sink = *static_cast<PngSink*>(context);
    if (sink.failed || size <= 0) return;
    try {
        const uint8_t* p = static_cast<const uint8_t*>(data);
        sink.bytes->insert(sink.bytes->end(), p, p + size);
    } catch (...) {
        sink.failed = true;
    }
}

}  // namespace

Result<ColorImage> load_image_from_memory(const void* data, size_t size, const std::string& name) {
    if (size == 0) return {ErrorCode::bad_format, in_quotes(name) + " is empty"};
    if (data == nullptr) {
        return {ErrorCode::invalid_argument, "the data of " + in_quotes(name) +
                                                 " is a null pointer (" + std::to_string(size) +
                                                 " bytes)"};
    }
    if (size > size_t(INT_MAX)) {
        return {ErrorCode::bad_format,
                in_quotes(name) + " is larger than 2 GiB, too large to decode"};
    }
    const auto* bytes = static_cast<const stbi_uc*>(data);
    const int length = int(size);
    const auto too_large = [&](uint64_t w, uint64_t h) -> Status {
        return {ErrorCode::bad_format, in_quotes(name) + " is " + std::to_string(w) + "x" +
                                           std::to_string(h) + ", larger than " +
                                           size_text(kMaxImageSize, kMaxImageSize)};
    };
    // The header alone first: an absurd size must be refused before the decoder allocates.
    uint32_t claimed_w = 0, claimed_h = 0;
    const char* format = nullptr;
    const bool known = header_size(bytes, size, claimed_w, claimed_h, format);
    if (known && (claimed_w > uint32_t(kMaxImageSize) || claimed_h > uint32_t(kMaxImageSize))) {
        return too_large(claimed_w, claimed_h);
    }
    // stb would decode these to uninitialised memory (jpeg_tables_check.h).
    if (format && std::strcmp(format, "JPEG") == 0) {
        if (const std::string why = detail::jpeg_undefined_data(bytes, size); !why.empty())
            return {ErrorCode::bad_format, in_quotes(name) + " is a corrupt JPEG: " + why};
    }
    // stb would first allocate what a chunk claims (png_chunks_check.h).
    if (format && std::strcmp(format, "PNG") == 0) {
        if (const std::string why = detail::png_chunk_past_end(bytes, size); !why.empty())
            return {ErrorCode::bad_format, in_quotes(name) + " is truncated: " + why};
    }
    int width = 0, height = 0, channels = 0;
    if (!stbi_info_from_memory(bytes, length, &width, &height, &channels)) {
        std::string message = in_quotes(name) + " is not an image stb can read: " + stb_reason();
        if (format) message += std::string(" (it starts like a ") + format + " file)";
        return {ErrorCode::bad_format, message};
    }
    if (width > kMaxImageSize || height > kMaxImageSize) return too_large(width, height);
    if (width < 1 || height < 1) {
        return {ErrorCode::bad_format,
                in_quotes(name) + " claims an empty size " + size_text(width, height)};
    }
    int w = 0, h = 0;
    stbi_uc* pixels = stbi_load_from_memory(bytes, length, &w, &h, &channels, 4);
    if (pixels == nullptr) {
        const std::string reason = stb_reason();
        return {
            reason == "outofmem" ? ErrorCode::out_of_memory : ErrorCode::bad_format,
            "cannot decode " + in_quotes(name) + " (" + size_text(width, height) + "): " + reason};
    }
    struct Free {
        stbi_uc* p;
        ~Free() { stbi_image_free(p); }
    } free_pixels{pixels};
    if (w != width || h != height) {
        return {ErrorCode::bad_format, in_quotes(name) + " decoded as " + size_text(w, h) +
                                           " although its header says " + size_text(width, height)};
    }
    Result<ColorImage> image = ColorImage::create(w, h);
    if (!image.ok()) return image.status();
    std::memcpy(image->pixels().data(), pixels, size_t(w) * size_t(h) * 4);
    return image;
}

Result<ColorImage> load_image(const std::string& path) {
    std::vector<uint8_t> bytes;
    if (Status s = read_file(path, bytes); !s.ok()) return s;
    return load_image_from_memory(bytes.data(), bytes.size(), path);
}

Result<std::vector<uint8_t>> encode_png(const ColorImage& image) {
    if (image.empty()) return {ErrorCode::invalid_argument, "cannot encode an empty image as PNG"};
    std::vector<uint8_t> png;
    PngSink sink{&png};
    const int ok = stbi_write_png_to_func(append_png, &sink, image.width(), image.height(), 4,
                                          image.pixels().data(), image.width() * 4);
    if (!ok || sink.failed || png.empty()) {
        return {ErrorCode::out_of_memory, "cannot encode a " +
                                              size_text(image.width(), image.height()) +
                                              " image as PNG: out of memory"};
    }
    return png;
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
