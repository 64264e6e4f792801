// Files in and out, for paths a user or a scene file names: reading never blocks on a FIFO or
// streams a device forever, and writing never destroys anything (a failed write leaves every
// old file as it was; a device, pipe or symbolic link is never replaced by a regular file).
// Nothing here throws; every failure is a Status naming the file and the reason.
#pragma once

#include <sys/types.h>

#include <cstdint>
#include <functional>
#include <span>
#include <string>
#include <vector>

#include "tessera/status.h"

namespace tessera::io {

// A file's bytes given in pieces, in order (the parts an encoder made on separate threads, say),
// written one after another without being joined first.
using FilePieces = std::span<const std::span<const uint8_t>>;

// Largest file read_file reads: 2 GiB.
inline constexpr uint64_t kMaxReadBytes = (uint64_t(1) << 31) - 1;

// A whole regular file's bytes. The file is opened without blocking and checked before anything
// is read: a directory ("is a directory"), a FIFO, a device or a socket is io_error (a symbolic
// link counts as what it points to); a file over kMaxReadBytes is bad_format, from its size;
// io_error when it cannot be opened or read; out_of_memory.
Result<std::vector<uint8_t>> read_file(const std::string& path);

// read_file that asks `check_size` about the file's size before a byte is read or allocated (a
// memory budget, say); its failure is returned as it is.
Result<std::vector<uint8_t>> read_file(const std::string& path,
                                       const std::function<Status(uint64_t size)>& check_size);

// The output files of one run, put in place together. stage() writes each in full to a
// temporary file beside it; commit() then renames them all over their targets, so a run that
// fails before commit() changes nothing (the destructor removes the temporary files, and so does
// SIGINT, SIGTERM or SIGHUP when the program has no handler of its own for them). Temporary
// files are named .tessera-<pid>-XXXXXX, so any name up to NAME_MAX can be written; those left
// by a process that no longer exists (killed with SIGKILL, say), ten minutes old or more, are
// removed when a later one writes into the same folder.
//
// Where an output lands: a regular file is replaced, keeping its permissions (a new one gets
// 0666 less the umask); a symbolic link is followed, and its target replaced; a character device
// or a FIFO (/dev/null, /dev/stdout, a pipe) is written through at commit(), before any rename;
// a directory, block device or socket is refused.
class OutputFiles {
  public:
    OutputFiles() = default;
    ~OutputFiles();
    OutputFiles(const OutputFiles&) = delete;
    OutputFiles& operator=(const OutputFiles&) = delete;

    // `what` names the output in messages (say "--out"); empty: the path alone. Refused
    // (invalid_argument) when `path` is the same file as an output staged before, whatever the
    // names (compared by device and inode, or by folder and name for a new file), unless both
    // are written through (two outputs to /dev/null).
    Status stage(const std::string& path, std::span<const uint8_t> bytes,
                 const std::string& what = "");
    Status stage(const std::string& path, FilePieces pieces, const std::string& what = "");

    // invalid_argument when `input` (a file the run has read) is the same file as a staged
    // output: writing it would destroy the run's own input. `what` names the input.
    Status check_not_input(const std::string& input, const std::string& what) const;

    // Writes the devices and FIFOs through, then renames every temporary file over its target.
    // A rename that fails after others succeeded leaves those in place; with every temporary
    // file beside its target on the same file system, that only happens when the folder is
    // changed under the run.
    Status commit();

  private:
    struct Output {
        std::string path;    // as given
        std::string target;  // after following symbolic links
        std::string label;   // for messages
        std::string temp;    // the temporary file, until it is renamed
        std::vector<uint8_t> through_bytes;
        bool through = false;  // a character device or FIFO, written at commit()
        bool exists = false;   // identity: (dev, ino) of the target when it exists,
        dev_t dev = 0;         // else of its folder, with `name`
        ino_t ino = 0;
        std::string name;
        int slot = -1;  // in the table the signal handler cleans up
    };
    void discard(Output& o);
    std::vector<Output> outputs_;
};

// Writes `bytes` as the file `path`, whole or not at all: OutputFiles with one file.
Status write_file(const std::string& path, std::span<const uint8_t> bytes);
Status write_file(const std::string& path, FilePieces pieces);

}  // namespace tessera::io
