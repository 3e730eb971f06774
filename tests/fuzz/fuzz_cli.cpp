// Fuzz target: the `animcurve` command's option parsing and output writing, in-process. The
// bytes become argv: split on NUL, and a token of one byte 0x01–0x1f stands for a word of the
// command's vocabulary (subcommands, options, formats, the scene files below, output names),
// so most inputs are well-formed command lines with odd values. `run_command` then runs as
// main() would. Asserted: it returns an exit status of 0, 1 or 2, never throws, crashes, hangs
// or leaks (ASan), and leaves no temporary output file behind.
//
// Confinement: the process works in a temporary directory created once, holding a small fixed
// set of scene files; a command line naming any path with a '/' is skipped, so reads and
// writes stay inside it, and every file a run writes there is removed after it. Standard input
// is /dev/null ("-" reads an empty scene) and standard output goes to /dev/null. CommandGuard's
// signal dispositions (SIGPIPE ignored, SIGINT/SIGTERM/SIGHUP handlers) are put back after each
// run, so libFuzzer's own handlers stay in place.
#include <fcntl.h>
#include <signal.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <set>
#include <string>
#include <string_view>
#include <vector>

#include "cli.hpp"

namespace {

namespace fs = std::filesystem;

// Scenes: a plain one, a loop with every curve type, a key-form one (format 2), an invalid one.
constexpr std::array<std::pair<const char*, const char*>, 4> kScenes{{
    {"a.json", R"({"animcurve": 1, "duration": 1, "fps": 10, "channels": [
      {"name": "x", "curve": "linear", "points": [[0, 0], [0.5, 1], [1, 0]]},
      {"name": "y", "curve": "bezier", "points": [[0, 0], [0.2, 2], [0.8, -1], [1, 1]],
       "pre": "linear", "post": "cycle-offset"}]})"},
    {"loop.json", R"({"animcurve": 1, "duration": 2, "fps": 5, "loop": true, "channels": [
      {"name": "s", "curve": "step", "points": [[0, 1], [1, 2]], "wrap": true},
      {"name": "b", "curve": "b-spline", "points": [[0, 0], [0.5, 1], [1, 0], [1.5, 2]], "wrap": true},
      {"name": "c", "curve": "catmull-rom", "points": [[0, 0], [0.7, 1], [1.2, -1]], "wrap": true},
      {"name": "n", "curve": "c2-interpolating", "points": [[0, 0], [1, 3]], "pre": "oscillate"},
      {"name": "h", "curve": "hermite", "points": [[0, 0], [1, 1], [2, 0]], "slopes": "monotone"},
      {"name": "big", "curve": "linear", "points": [[0, 1e38], [1, -1e38]]}]})"},
    {"keys.json", R"({"animcurve": 2, "duration": 1, "fps": 24, "channels": [
      {"name": "k", "keys": [
        {"t": 0, "v": 0, "interp": "bezier", "out": "auto-clamped"},
        {"t": 0.5, "v": 1, "interp": "bounce", "ease": "out"},
        {"t": 0.75, "v": 2, "interp": "held-next"},
        {"t": 1, "v": 0}]}]})"},
    {"bad.json", R"({"animcurve": 1, "duration": 1, "channels": [
      {"name": "a", "curve": "linear", "points": [[0, 0], [0.5, 1], [0.25, 2]]}]})"},
}};

// Words of the command line a one-byte token stands for (byte 1 is kWords[0], …).
constexpr std::string_view kWords[] = {
    "eval",      "check",    "plot",     "--fps",   "--start",   "--end",   "--times", "--channels",
    "--format",  "csv",      "json",     "text",    "--runtime", "-o",      "--force", "--loop",
    "--strict",  "--width",  "--height", "--help",  "--version", "-",       "a.json",  "loop.json",
    "keys.json", "bad.json", "out.csv",  "out.svg", "x,y",       "0,0.5,1", "10"};

// Options whose value sets how much work a run does: a value beyond these is skipped (a scene
// of a few seconds at 1e3 fps is thousands of frames; the command's own limits are far larger
// and would only make the fuzzer slow).
bool too_much_work(const std::vector<std::string>& args) {
  for (std::size_t i = 0; i + 1 < args.size(); ++i) {
    const std::string& a = args[i];
    if (a == "--fps" || a == "--start" || a == "--end") {
      const double v = std::strtod(args[i + 1].c_str(), nullptr);
      if (!(std::abs(v) <= 1e3)) return true;
    }
    if ((a == "--width" || a == "--height") && std::strtod(args[i + 1].c_str(), nullptr) > 4000)
      return true;
  }
  return false;
}

std::set<std::string>& fixed_files() {
  static std::set<std::string> names;
  return names;
}

// The working directory, made once: the scenes written, standard input and output redirected.
void setup() {
  static bool done = false;
  if (done) return;
  done = true;
  char dir[] = "/tmp/animcurve-fuzz-cli-XXXXXX";
  if (::mkdtemp(dir) == nullptr || ::chdir(dir) != 0) {
    std::perror("fuzz_cli: cannot make its working directory");
    std::abort();
  }
  for (const auto& [name, text] : kScenes) {
    std::ofstream(name) << text;
    fixed_files().insert(name);
  }
  const int null = ::open("/dev/null", O_RDWR);
  if (null < 0 || ::dup2(null, 0) < 0 || ::dup2(null, 1) < 0) {
    std::perror("fuzz_cli: cannot redirect standard input and output");
    std::abort();
  }
  ::close(null);
}

struct SavedSignals {
  static constexpr int kSignals[] = {SIGPIPE, SIGINT, SIGTERM, SIGHUP};
  struct sigaction old[4] = {};
  SavedSignals() {
    for (int i = 0; i < 4; ++i) ::sigaction(kSignals[i], nullptr, &old[i]);
  }
  ~SavedSignals() {
    for (int i = 0; i < 4; ++i) ::sigaction(kSignals[i], &old[i], nullptr);
  }
};

void run(std::string_view input) {
  std::vector<std::string> args{"animcurve"};
  std::size_t begin = 0;
  while (begin <= input.size() && args.size() < 24) {
    std::size_t end = input.find('\0', begin);
    if (end == std::string_view::npos) end = input.size();
    std::string token(input.substr(begin, end - begin));
    const auto byte = token.size() == 1 ? static_cast<unsigned char>(token[0]) : 0u;
    if (byte >= 1 && byte <= std::size(kWords)) token = kWords[byte - 1];
    args.push_back(std::move(token));
    begin = end + 1;
  }
  for (const std::string& a : args) {
    if (a.find('/') != std::string::npos) return;  // paths stay inside the working directory
    // `edit` serves until a signal stops it: its command line is the unit tests' (EditServer).
    if (a == "edit") return;
  }
  if (too_much_work(args)) return;

  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  int status = -1;
  {
    const SavedSignals saved;
    status = animcurve::cli::run_command(static_cast<int>(args.size()), argv.data());
  }
  if (status != 0 && status != 1 && status != 2) {
    std::fprintf(stderr, "fuzz violation: exit status %d\n", status);
    std::abort();
  }
  // Leave the directory as it was; a temporary output file left behind is a finding.
  std::error_code ec;
  for (const fs::directory_entry& e : fs::directory_iterator(".", ec)) {
    const std::string name = e.path().filename().string();
    if (fixed_files().count(name) != 0) continue;
    // The writer's temporary files are ".NAME.animcurve-tmp-PID-XXXXXX", PID this process's
    // (output.cpp); an output the command line named "out.animcurve-tmp-…" is no leftover.
    static const std::string marker = ".animcurve-tmp-" + std::to_string(::getpid()) + "-";
    if (name.starts_with(".") && name.find(marker) != std::string::npos) {
      std::fprintf(stderr, "fuzz violation: a temporary output file was left behind: %s\n",
                   name.c_str());
      std::abort();
    }
    fs::remove_all(e.path(), ec);
  }
  // A fixed scene replaced by -o is written back.
  for (const auto& [name, text] : kScenes) {
    std::ifstream in(name);
    std::string now((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    if (now != text) {
      fs::remove_all(name, ec);
      std::ofstream(name) << text;
    }
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  setup();
  try {
    run(std::string_view(reinterpret_cast<const char*>(data), size));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "fuzz violation: an exception escaped run_command: %s\n", e.what());
    std::abort();
  } catch (...) {
    std::fprintf(stderr, "fuzz violation: a non-standard exception escaped run_command\n");
    std::abort();
  }
  return 0;
}
