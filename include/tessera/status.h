// Error reporting used by every Tessera API that can fail.
//
// Tessera never throws across its API and never aborts on bad input: a call that can fail
// returns a Status (or a Result<T> when it also produces a value), which carries an error code
// for programs and a message that names what was wrong for people. Both are [[nodiscard]], so
// an ignored error is a compiler warning.
#pragma once

#include <optional>
#include <string>
#include <utility>

namespace tessera {

enum class ErrorCode {
    ok = 0,
    invalid_argument,  // a parameter is out of its documented range (size, count, enum)
    out_of_range,      // an index or offset points outside the buffer it refers to
    mismatch,          // two arguments disagree (buffer sizes, target sizes)
    io_error,          // a file could not be opened, read or written
    bad_format,        // a file's contents are malformed or unsupported
    out_of_memory,     // an allocation failed
};

const char* error_code_name(ErrorCode code);

class [[nodiscard]] Status {
  public:
    Status() = default;
    Status(ErrorCode code, std::string message) : code_(code), message_(std::move(message)) {}

    static Status success() { return {}; }

    bool ok() const { return code_ == ErrorCode::ok; }
    explicit operator bool() const { return ok(); }
    ErrorCode code() const { return code_; }
    const std::string& message() const { return message_; }

  private:
    ErrorCode code_ = ErrorCode::ok;
    std::string message_;
};

namespace detail {
// Prints "tessera: value() of a failed Result: <code>: <message>" to stderr and aborts.
[[noreturn]] void value_of_failed_result(const Status& status);
}  // namespace detail

// A value or the Status that explains why there is none.
template <class T>
class [[nodiscard]] Result {
  public:
    Result(T value) : value_(std::move(value)) {}
    Result(Status status) : status_(std::move(status)) {}
    Result(ErrorCode code, std::string message) : status_(code, std::move(message)) {}

    bool ok() const { return status_.ok(); }
    explicit operator bool() const { return ok(); }
    const Status& status() const { return status_; }

    // The value; on an error the program stops with the status's message on stderr (a bug in
    // the caller, who should have checked ok(), never a read of a value that is not there).
    T& value() & { return *checked(); }
    const T& value() const& { return *checked(); }
    T&& value() && { return std::move(*checked()); }
    T* operator->() { return checked(); }
    const T* operator->() const { return checked(); }
    T& operator*() & { return *checked(); }
    const T& operator*() const& { return *checked(); }

  private:
    T* checked() {
        if (!value_) detail::value_of_failed_result(status_);
        return &*value_;
    }
    const T* checked() const {
        if (!value_) detail::value_of_failed_result(status_);
        return &*value_;
    }
    Status status_;
    std::optional<T> value_;
};

}  // namespace tessera
