// Where the `animcurve` command writes its results, so that nothing is lost and nothing is
// clobbered (docs/robustness.md, "Output files"):
//  - `-o FILE` for a regular file (or a symlink to one) writes a temporary file beside it,
//    fsyncs it and renames it over the file: readers see the old file or the complete new one.
//    The replaced file's mode, owner and group are kept where the user may set them.
//  - devices, FIFOs and the process's own descriptors (/dev/stdout, /dev/fd/N) are written as
//    streams; directories, sockets and paths the user may not write are refused before any
//    work is done.
//  - SIGINT, SIGTERM and SIGHUP remove the temporary file; a later run removes the leftovers
//    of processes that no longer exist.
//  - a write error ends the command with exit 2 and a message; a reader that closes the pipe
//    early ends it quietly with exit 0.
#pragma once

#include <optional>
#include <span>
#include <string>
#include <string_view>

namespace animcurve::cli {

// A format a subcommand writes: the name --format takes, how messages call it, and the file
// extensions that ask for it (lower case, with the dot).
struct OutputFormat {
  std::string_view name;
  std::string_view description;
  std::span<const std::string_view> extensions;
};

// The format `command` writes to `path` (docs/robustness.md, "Output files"): `chosen` (the
// --format given, "" for none) when given; else the format whose extension the file name has
// (case-insensitively); else — standard output, a device, a name without an extension — the
// first. A file name whose extension names none of `formats` while no --format was given is
// refused: the message names the formats the command writes, and nullopt is returned.
std::optional<std::string_view> choose_output_format(std::string_view command,
                                                     const std::string& path,
                                                     std::span<const OutputFormat> formats,
                                                     std::string_view chosen);

// Thrown by Output::write when the output cannot take more (after the message was printed):
// the command stops with `status` (2, or 0 when a pipe's reader went away).
struct OutputStopped {
  int status;
};

// The stage a command is in, named in the out-of-memory message ("out of memory while
// <stage>"). Stored in a fixed buffer: setting and printing it never allocates.
void set_stage(std::string_view what);
void set_stage(std::string_view what, std::string_view object);
// Prints "animcurve: error: out of memory while <stage>" without allocating.
void print_out_of_memory();

// For the lifetime of a command: SIGPIPE ignored, SIGINT/SIGTERM/SIGHUP remove the temporary
// output file and end the process with that signal, std::cout goes to a buffer whose write
// errors are recorded. finish() flushes standard output and turns its errors into the status.
class CommandGuard {
 public:
  CommandGuard();
  CommandGuard(const CommandGuard&) = delete;
  CommandGuard& operator=(const CommandGuard&) = delete;
  ~CommandGuard();

  // The status to exit with: `status`, or 2 after a write error on standard output (with its
  // message), or 0 when standard output is a pipe whose reader closed it.
  int finish(int status);
};

// One output: standard output, a stream (device, FIFO, inherited descriptor) written
// directly, or a regular file replaced atomically by commit(). Destroyed uncommitted (an
// error, an exception) it removes its temporary file, leaving FILE as it was.
class Output {
 public:
  Output() = default;
  Output(const Output&) = delete;
  Output& operator=(const Output&) = delete;
  ~Output();

  // Checks that `path` (empty or "-": standard output) may be written and opens it; call it
  // before the work. Prints the reason and returns false when it refuses. `force` allows
  // replacing a file without write permission, and writing a hard-linked file in place.
  bool open(const std::string& path, bool force = false);
  // Throws OutputStopped after a write error.
  void write(std::string_view text);
  // Flushes, fsyncs and renames into place. Prints the error and returns false on failure;
  // returns true when a pipe's reader went away (the quiet stop).
  bool commit();

 private:
  enum class Kind { none, standard_output, stream, replace, in_place };
  bool flush_buffer();
  [[noreturn]] void stop();
  void report_write_error(const char* doing);

  Kind kind_ = Kind::none;
  int fd_ = -1;
  int error_ = 0;          // errno of the failed write, 0 while fine
  std::string path_;       // as given, for messages
  std::string target_;     // the file renamed over (a symlink's target)
  std::string temp_path_;  // the temporary file while it exists
  std::string buffer_;
};

}  // namespace animcurve::cli
