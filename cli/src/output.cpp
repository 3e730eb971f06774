// The command's outputs: checks before the work, atomic replacement of regular files, streams,
// signal-safe removal of temporary files, and write errors turned into messages and statuses.
#include "output.hpp"

#include <dirent.h>
#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <unistd.h>

#include <cerrno>
#include <climits>
#include <cstdlib>
#include <cctype>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <optional>
#include <streambuf>
#include <vector>

#include "cli.hpp"

namespace animcurve::cli {

namespace {

// ---- what the signal handler and the out-of-memory message may touch ------------------

// The temporary file to remove when a signal ends the process; valid while g_temp_active.
char g_temp[PATH_MAX + 1];
volatile sig_atomic_t g_temp_active = 0;

char g_stage[512] = "starting";

void copy_into(char* buffer, std::size_t size, std::string_view a, std::string_view b = {}) {
  // memcpy needs valid pointers even for zero bytes (an empty string_view's data() is null).
  const std::size_t na = std::min(a.size(), size - 1);
  if (na > 0) std::memcpy(buffer, a.data(), na);
  const std::size_t nb = std::min(b.size(), size - 1 - na);
  if (nb > 0) std::memcpy(buffer + na, b.data(), nb);
  buffer[na + nb] = '\0';
}

void register_temp(const std::string& path) {
  if (g_temp_active || path.size() > PATH_MAX) return;
  copy_into(g_temp, sizeof g_temp, path);
  g_temp_active = 1;
}

void unregister_temp(const std::string& path) {
  if (g_temp_active && path == g_temp) g_temp_active = 0;
}

extern "C" void on_terminating_signal(int sig) {
  const int saved = errno;
  if (g_temp_active) ::unlink(g_temp);
  // SA_RESETHAND restored the default action and SA_NODEFER leaves the signal unblocked:
  // raising it again ends the process the way the signal would have.
  ::raise(sig);
  errno = saved;
  ::_exit(128 + sig);
}

// Writes all of [data, data + size) to fd; returns 0 or the errno of the failure.
int write_all(int fd, const char* data, std::size_t size) {
  while (size > 0) {
    const ssize_t n = ::write(fd, data, size);
    if (n < 0) {
      if (errno == EINTR) continue;
      return errno;
    }
    if (n == 0) return EIO;
    data += n;
    size -= static_cast<std::size_t>(n);
  }
  return 0;
}

// std::cout's buffer while a command runs: writes to descriptor 1 and remembers the first
// error, so that a full disk or a closed pipe is noticed however the text was written.
class StdoutBuffer final : public std::streambuf {
 public:
  StdoutBuffer() { setp(data_, data_ + sizeof data_); }
  int error = 0;          // errno of the first failed write
  bool reported = false;  // its message was printed

  bool flush() {
    const std::size_t n = static_cast<std::size_t>(pptr() - pbase());
    if (n > 0 && error == 0) error = write_all(1, pbase(), n);
    setp(data_, data_ + sizeof data_);
    return error == 0;
  }

 protected:
  int_type overflow(int_type c) override {
    if (!flush()) return traits_type::eof();
    if (!traits_type::eq_int_type(c, traits_type::eof())) {
      *pptr() = traits_type::to_char_type(c);
      pbump(1);
    }
    return traits_type::not_eof(c);
  }
  std::streamsize xsputn(const char* s, std::streamsize n) override {
    if (error != 0) return 0;
    if (n <= 0) return 0;
    if (n <= epptr() - pptr()) {
      std::memcpy(pptr(), s, static_cast<std::size_t>(n));
      pbump(static_cast<int>(n));
      return n;
    }
    if (!flush()) return 0;
    if (n < static_cast<std::streamsize>(sizeof data_)) {
      std::memcpy(pptr(), s, static_cast<std::size_t>(n));
      pbump(static_cast<int>(n));
      return n;
    }
    error = write_all(1, s, static_cast<std::size_t>(n));
    return error == 0 ? n : 0;
  }
  int sync() override { return flush() ? 0 : -1; }

 private:
  char data_[1 << 16];
};

StdoutBuffer& stdout_buffer() {
  static StdoutBuffer buffer;
  return buffer;
}

// Prints the standard-output error once; returns the status it calls for.
int report_stdout_error() {
  StdoutBuffer& b = stdout_buffer();
  if (b.error == EPIPE) return kExitOk;  // the reader has what it wanted
  if (!b.reported) {
    b.reported = true;
    print_error(std::string("cannot write to standard output: ") + std::strerror(b.error));
  }
  return kExitInvalid;
}

std::streambuf* g_previous_cout = nullptr;

// ---- paths --------------------------------------------------------------------------

// "dir/" of a path ("" for a bare name) and its last component.
std::string dir_of(const std::string& path) {
  const std::size_t slash = path.find_last_of('/');
  return slash == std::string::npos ? std::string() : path.substr(0, slash + 1);
}
std::string base_of(const std::string& path) {
  const std::size_t slash = path.find_last_of('/');
  return slash == std::string::npos ? path : path.substr(slash + 1);
}

// The process's own descriptors named as files: /dev/stdout, /dev/stderr, /dev/fd/N,
// /proc/self/fd/N.
std::optional<int> descriptor_of(const std::string& path) {
  if (path == "/dev/stdout") return 1;
  if (path == "/dev/stderr") return 2;
  for (const char* prefix : {"/dev/fd/", "/proc/self/fd/"}) {
    const std::size_t n = std::strlen(prefix);
    if (path.compare(0, n, prefix) != 0 || path.size() == n || path.size() > n + 6) continue;
    int fd = 0;
    for (std::size_t i = n; i < path.size(); ++i) {
      if (path[i] < '0' || path[i] > '9') return std::nullopt;
      fd = fd * 10 + (path[i] - '0');
    }
    return fd;
  }
  return std::nullopt;
}

// The path a chain of symlinks ends at (it may not exist: a dangling link), or nothing with
// errno set (a loop, an unreadable link).
std::optional<std::string> follow_links(std::string path) {
  for (int hops = 0; hops < 40; ++hops) {
    struct stat st {};
    if (::lstat(path.c_str(), &st) != 0) {
      if (errno == ENOENT) return path;
      return std::nullopt;
    }
    if (!S_ISLNK(st.st_mode)) return path;
    std::vector<char> buffer(PATH_MAX + 1);
    const ssize_t n = ::readlink(path.c_str(), buffer.data(), buffer.size());
    if (n < 0) return std::nullopt;
    if (static_cast<std::size_t>(n) >= buffer.size() || n == 0) {
      errno = ENAMETOOLONG;
      return std::nullopt;
    }
    const std::string link(buffer.data(), static_cast<std::size_t>(n));
    path = link[0] == '/' ? link : dir_of(path) + link;
  }
  errno = ELOOP;
  return std::nullopt;
}

std::string mode_text(mode_t mode) {
  char text[8];
  std::snprintf(text, sizeof text, "%03o", static_cast<unsigned>(mode & 07777));
  return text;
}

// The temporary files of this path are ".NAME.animcurve-tmp-PID-XXXXXX" in its directory
// (NAME cut short so the whole name stays within NAME_MAX).
std::string temp_prefix(const std::string& base) {
  return "." + base.substr(0, 200) + ".animcurve-tmp-";
}

// Removes the temporary files that processes which no longer exist left beside the output
// (a crash, SIGKILL, a power cut), reporting each; a live writer's file is left alone.
void remove_leftovers(const std::string& dir, const std::string& prefix) {
  DIR* d = ::opendir(dir.empty() ? "." : dir.c_str());
  if (d == nullptr) return;
  while (const dirent* entry = ::readdir(d)) {
    const std::string_view name = entry->d_name;
    if (name.substr(0, prefix.size()) != prefix) continue;
    const std::string_view rest = name.substr(prefix.size());
    const std::size_t dash = rest.find('-');
    if (dash == 0 || dash == std::string_view::npos || dash > 9 || rest.size() != dash + 7) {
      continue;
    }
    long pid = 0;
    bool digits = true;
    for (char c : rest.substr(0, dash)) {
      digits = digits && c >= '0' && c <= '9';
      pid = pid * 10 + (c - '0');
    }
    if (!digits || pid <= 0) continue;
    // This process has not created its file yet: one with its id is an earlier process's.
    const bool gone =
        pid == ::getpid() || (::kill(static_cast<pid_t>(pid), 0) != 0 && errno == ESRCH);
    if (!gone) continue;
    struct stat st {};
    if (::fstatat(::dirfd(d), entry->d_name, &st, AT_SYMLINK_NOFOLLOW) != 0 ||
        !S_ISREG(st.st_mode)) {
      continue;
    }
    if (::unlinkat(::dirfd(d), entry->d_name, 0) == 0) {
      std::cerr << "animcurve: removed leftover temporary file " << dir << name << " of process "
                << pid << '\n';
    }
  }
  ::closedir(d);
}

constexpr std::size_t kBufferBytes = 1 << 16;

}  // namespace

// ---- stages and the guard -------------------------------------------------------------

void set_stage(std::string_view what) { copy_into(g_stage, sizeof g_stage, what); }
void set_stage(std::string_view what, std::string_view object) {
  copy_into(g_stage, sizeof g_stage, what, object);
}

void print_out_of_memory() {
  static const char head[] = "animcurve: error: out of memory while ";
  std::cerr.flush();
  [[maybe_unused]] ssize_t n = ::write(2, head, sizeof head - 1);
  n = ::write(2, g_stage, std::strlen(g_stage));
  n = ::write(2, "\n", 1);
}

CommandGuard::CommandGuard() {
  ::signal(SIGPIPE, SIG_IGN);
  for (int sig : {SIGINT, SIGTERM, SIGHUP}) {
    struct sigaction old {};
    ::sigaction(sig, nullptr, &old);
    if (old.sa_handler == SIG_IGN) continue;  // nohup, a background job: stay ignored
    struct sigaction action {};
    action.sa_handler = on_terminating_signal;
    sigemptyset(&action.sa_mask);
    action.sa_flags = SA_RESETHAND | SA_NODEFER;
    ::sigaction(sig, &action, nullptr);
  }
  g_previous_cout = std::cout.rdbuf(&stdout_buffer());
}

CommandGuard::~CommandGuard() {
  stdout_buffer().flush();
  std::cout.rdbuf(g_previous_cout);
}

int CommandGuard::finish(int status) {
  std::cout.flush();
  if (!stdout_buffer().flush()) return report_stdout_error();
  return status;
}

// ---- Output -------------------------------------------------------------------------

Output::~Output() {
  if (fd_ >= 0) ::close(fd_);
  if (!temp_path_.empty()) {
    unregister_temp(temp_path_);
    ::unlink(temp_path_.c_str());
  }
}

bool Output::open(const std::string& path, bool force) {
  if (path.empty() || path == "-") {
    kind_ = Kind::standard_output;
    return true;
  }
  path_ = path;
  const auto refuse = [&](const std::string& why) {
    print_error("-o " + path + ": " + why);
    return false;
  };
  const auto open_stream = [&](const std::string& file, int flags) {
    if (::access(file.c_str(), W_OK) != 0) {
      return refuse(std::string("cannot write to it: ") + std::strerror(errno));
    }
    fd_ = ::open(file.c_str(), O_WRONLY | O_NOCTTY | O_CLOEXEC | flags);
    if (fd_ < 0) return refuse(std::string("cannot open it: ") + std::strerror(errno));
    kind_ = Kind::stream;
    return true;
  };

  // A descriptor this process inherited (-o /dev/stdout): written as it is, as the shell's
  // redirection set it up (appending, a pipe, a terminal).
  if (const std::optional<int> fd = descriptor_of(path)) {
    const int flags = ::fcntl(*fd, F_GETFL);
    if (flags < 0) return refuse("descriptor " + std::to_string(*fd) + " is not open");
    if ((flags & O_ACCMODE) == O_RDONLY) {
      return refuse("descriptor " + std::to_string(*fd) + " is open for reading only");
    }
    fd_ = ::fcntl(*fd, F_DUPFD_CLOEXEC, 3);
    if (fd_ < 0) return refuse(std::strerror(errno));
    kind_ = Kind::stream;
    return true;
  }

  struct stat st {};
  const bool exists = ::stat(path.c_str(), &st) == 0;  // follows symlinks
  if (!exists && errno != ENOENT) return refuse(std::strerror(errno));
  if (exists) {
    if (S_ISDIR(st.st_mode)) return refuse("is a directory; give a file name");
    if (S_ISSOCK(st.st_mode)) return refuse("is a socket; animcurve cannot write to it");
    // Devices and FIFOs are written as streams, never replaced.
    if (!S_ISREG(st.st_mode)) return open_stream(path, 0);
  }

  const std::optional<std::string> followed = follow_links(path);
  if (!followed) return refuse(std::strerror(errno));
  target_ = *followed;
  if (exists) {
    struct stat at {};
    if (::stat(target_.c_str(), &at) != 0 || at.st_dev != st.st_dev || at.st_ino != st.st_ino) {
      // A link the kernel resolves by itself (/proc/PID/fd/N): write through it.
      return open_stream(path, O_TRUNC);
    }
  }
  const std::string dir = dir_of(target_);
  const std::string base = base_of(target_);
  if (base.empty() || base == "." || base == "..") return refuse("not a file name");
  const std::string shown_dir = dir.empty()      ? std::string(".")
                                : dir.size() > 1 ? dir.substr(0, dir.size() - 1)
                                                 : dir;
  struct stat dst {};
  if (::stat(shown_dir.c_str(), &dst) != 0) {
    if (errno == ENOENT || errno == ENOTDIR) {
      return refuse("the directory " + shown_dir + " does not exist");
    }
    return refuse("cannot reach the directory " + shown_dir + ": " + std::strerror(errno));
  }
  if (!S_ISDIR(dst.st_mode)) return refuse(shown_dir + " is not a directory");

  if (exists) {
    if ((st.st_mode & 0222) == 0 && !force) {
      return refuse("the file is read-only (mode " + mode_text(st.st_mode) +
                    "); --force replaces it");
    }
    if (::access(target_.c_str(), W_OK) != 0) {
      if (errno == EROFS) return refuse(std::string("cannot write to it: ") + std::strerror(errno));
      if (!force) {
        return refuse(std::string("you may not write it (") + std::strerror(errno) + ", mode " +
                      mode_text(st.st_mode) + ", owner uid " + std::to_string(st.st_uid) +
                      "); --force replaces it");
      }
    }
    if (st.st_nlink > 1) {
      if (!force) {
        return refuse("the file has " + std::to_string(st.st_nlink) +
                      " hard links: replacing it would separate it from them and writing it "
                      "in place is not atomic; --force writes it in place");
      }
      // Written in place: the old content stays until the first 64 KiB of output are ready;
      // commit() cuts the file to the new length.
      fd_ = ::open(target_.c_str(), O_WRONLY | O_NOCTTY | O_CLOEXEC);
      if (fd_ < 0) return refuse(std::string("cannot write it in place: ") + std::strerror(errno));
      kind_ = Kind::in_place;
      return true;
    }
  }
  if (::access(shown_dir.c_str(), W_OK | X_OK) != 0) {
    return refuse("cannot create a file in " + shown_dir + ": " + std::strerror(errno));
  }
  if (exists && (dst.st_mode & S_ISVTX) && ::geteuid() != 0 && st.st_uid != ::geteuid() &&
      dst.st_uid != ::geteuid()) {
    return refuse("the directory " + shown_dir +
                  " is sticky and the file belongs to another user: it cannot be replaced");
  }

  const std::string prefix = temp_prefix(base);
  remove_leftovers(dir, prefix);
  std::string name = dir + prefix + std::to_string(::getpid()) + "-XXXXXX";
  std::vector<char> chars(name.begin(), name.end());
  chars.push_back('\0');
  fd_ = ::mkostemp(chars.data(), O_CLOEXEC);
  if (fd_ < 0) return refuse("cannot create a file in " + shown_dir + ": " + std::strerror(errno));
  temp_path_ = chars.data();
  register_temp(temp_path_);
  if (exists) {
    // Keep the owner and group where the user may set them (root: always; others: a group
    // they belong to), then the permission bits.
    if (::fchown(fd_, st.st_uid, st.st_gid) != 0) {
      [[maybe_unused]] const int ignored = ::fchown(fd_, static_cast<uid_t>(-1), st.st_gid);
    }
    ::fchmod(fd_, st.st_mode & 01777);
  } else {
    // mkstemp makes the file private; give it the permissions a plain create would.
    const mode_t mask = ::umask(0);
    ::umask(mask);
    ::fchmod(fd_, 0666 & ~mask);
  }
  kind_ = Kind::replace;
  return true;
}

bool Output::flush_buffer() {
  if (error_ == 0 && !buffer_.empty()) error_ = write_all(fd_, buffer_.data(), buffer_.size());
  buffer_.clear();
  return error_ == 0;
}

void Output::report_write_error(const char* doing) {
  if (error_ == EPIPE) return;
  print_error("-o " + path_ + ": " + doing + ": " + std::strerror(error_));
  if (kind_ == Kind::in_place) print_error("-o " + path_ + ": the file is left incomplete");
}

void Output::stop() {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
  throw OutputStopped{error_ == EPIPE ? kExitOk : kExitInvalid};
}

void Output::write(std::string_view text) {
  if (kind_ == Kind::standard_output) {
    StdoutBuffer& b = stdout_buffer();
    b.sputn(text.data(), static_cast<std::streamsize>(text.size()));
    if (b.error != 0) throw OutputStopped{report_stdout_error()};
    return;
  }
  if (fd_ < 0) return;
  buffer_ += text;
  if (buffer_.size() >= kBufferBytes && !flush_buffer()) {
    report_write_error("cannot write");
    stop();
  }
}

bool Output::commit() {
  set_stage("writing output");
  switch (kind_) {
    case Kind::none: return false;
    case Kind::standard_output:
      std::cout.flush();
      return stdout_buffer().flush() || report_stdout_error() == kExitOk;
    case Kind::stream:
    case Kind::in_place:
    case Kind::replace: break;
  }
  const auto fail = [&](const char* doing) {
    report_write_error(doing);
    if (fd_ >= 0) ::close(fd_);
    fd_ = -1;
    return error_ == EPIPE;
  };
  if (!flush_buffer()) return fail("cannot write");
  if (kind_ == Kind::in_place) {
    const off_t end = ::lseek(fd_, 0, SEEK_CUR);
    if (end < 0 || ::ftruncate(fd_, end) != 0) {
      error_ = errno;
      return fail("cannot cut the file to its new length");
    }
  }
  if (kind_ != Kind::stream && ::fsync(fd_) != 0) {
    error_ = errno;
    return fail("cannot write");
  }
  const int fd = fd_;
  fd_ = -1;
  if (::close(fd) != 0 && kind_ != Kind::stream) {
    error_ = errno;
    return fail("cannot write");
  }
  if (kind_ != Kind::replace) return true;
  if (::rename(temp_path_.c_str(), target_.c_str()) != 0) {
    error_ = errno;
    return fail("cannot rename the finished file into place");
  }
  unregister_temp(temp_path_);
  temp_path_.clear();
  // Make the rename itself durable.
  const std::string dir = dir_of(target_);
  const int dir_fd = ::open(dir.empty() ? "." : dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dir_fd >= 0) {
    ::fsync(dir_fd);
    ::close(dir_fd);
  }
  return true;
}

std::optional<std::string_view> choose_output_format(std::string_view command,
                                                     const std::string& path,
                                                     std::span<const OutputFormat> formats,
                                                     std::string_view chosen) {
  if (!chosen.empty()) return chosen;
  const bool stream = path.empty() || path == "-" || path.rfind("/dev/", 0) == 0;
  std::string extension = stream ? std::string() : std::filesystem::path(path).extension().string();
  if (extension.empty()) return formats.front().name;
  for (char& c : extension) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  for (const OutputFormat& f : formats) {
    for (std::string_view e : f.extensions) {
      if (e == extension) return f.name;
    }
  }
  std::string can, names;
  for (std::size_t i = 0; i < formats.size(); ++i) {
    const OutputFormat& f = formats[i];
    can += i == 0 ? "" : i + 1 == formats.size() ? " or " : ", ";
    can += std::string(f.description) + " (";
    for (std::size_t k = 0; k < f.extensions.size(); ++k) {
      can += (k == 0 ? "" : ", ") + std::string(f.extensions[k]);
    }
    can += ")";
    names += (i == 0 ? "" : "|") + std::string(f.name);
  }
  print_error("-o " + path + ": " + std::string(command) + " writes " + can + ", not '" +
              extension + "'; name the file so, or choose the format with --format " + names);
  return std::nullopt;
}

}  // namespace animcurve::cli
