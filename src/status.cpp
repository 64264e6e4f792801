#include "tessera/status.h"

#include <cstdio>
#include <cstdlib>

namespace tessera {

const char* error_code_name(ErrorCode code) {
    switch (code) {
        case ErrorCode::ok:
            return "ok";
        case ErrorCode::invalid_argument:
            return "invalid argument";
        case ErrorCode::out_of_range:
            return "out of range";
        case ErrorCode::mismatch:
            return "mismatch";
        case ErrorCode::io_error:
            return "I/O error";
        case ErrorCode::bad_format:
            return "bad format";
        case ErrorCode::out_of_memory:
            return "out of memory";
    }
    return "unknown error";
}

namespace detail {

void value_of_failed_result(const Status& status) {
    std::fprintf(stderr, "tessera: value() of a failed Result: %s: %s\n",
                 error_code_name(status.code()), status.message().c_str());
    std::fflush(stderr);
    std::abort();
}

}  // namespace detail

}  // namespace tessera
