// Out of memory anywhere (loading, building, evaluating, writing) ends the command with exit 2
// and one line "animcurve: error: out of memory while <stage>", never an abort, and leaves no
// partial output file. The command runs under `ulimit -v` at several limits on a legal scene of a
// few MB made here; each limit either lets the command finish or runs it out of memory somewhere.
#include <sys/wait.h>

#include "cli_run.hpp"

#if defined(__SANITIZE_ADDRESS__)
#define ANIMCURVE_TEST_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define ANIMCURVE_TEST_ASAN 1
#endif
#endif

namespace animcurve::cli_test {
namespace {

// 2000 channels of 150 keys: about 5 MB of text.
std::string big_scene() {
  std::string text =
      "{\"animcurve\": 1, \"name\": \"big\", \"duration\": 10, \"fps\": 30,\n"
      " \"channels\": [\n";
  for (int c = 0; c < 2000; ++c) {
    text += c ? ",\n" : "";
    text +=
        "  {\"name\": \"chan" + std::to_string(c) + "\", \"curve\": \"catmull-rom\", \"points\": [";
    for (int k = 0; k < 150; ++k) {
      text += (k ? ", [" : "[") + std::to_string(k / 14.9) + ", " +
              std::to_string(((c * 31 + k * 17) % 101) * 0.5) + "]";
    }
    text += "]}";
  }
  return text + "]}\n";
}

struct LimitedRun {
  int exit = -1;
  std::string err;
};

LimitedRun run_limited(long kib, const std::string& arguments, const TempDir& dir) {
  const std::string command =
      "ulimit -v " + std::to_string(kib) + "; exec " + shell_quote(ANIMCURVE_CLI) + " " + arguments;
  const std::string full = "timeout 120 sh -c " + shell_quote(command) + " </dev/null >" +
                           shell_quote(dir / "stdout") + " 2>" + shell_quote(dir / "stderr");
  const int status = std::system(full.c_str());
  LimitedRun r;
  r.exit = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  r.err = read_text(dir / "stderr");
  return r;
}

TEST(CliOutOfMemory, EveryLimitGivesACompleteResultOrExit2WithAMessage) {
#ifdef ANIMCURVE_TEST_ASAN
  GTEST_SKIP() << "AddressSanitizer reserves terabytes of address space: ulimit -v cannot "
                  "limit its heap";
#endif
  TempDir dir;
  const std::string scene = dir / "big.json";
  write_text(scene, big_scene());
  ASSERT_GT(read_text(scene).size(), 3u << 20);
  std::string fifty;
  for (int c = 0; c < 50; ++c) fifty += (c ? "," : "") + std::string("chan") + std::to_string(c);
  const std::string out = dir / "out.data";
  const std::vector<std::string> commands = {
      "eval " + shell_quote(scene) + " --format csv -o " + shell_quote(out),
      "eval " + shell_quote(scene) + " --format json --runtime -o " + shell_quote(out),
      "check " + shell_quote(scene) + " --format json",
      "plot " + shell_quote(scene) + " --format svg --channels " + fifty + " -o " +
          shell_quote(out),
  };
  int out_of_memory = 0, finished = 0, loading = 0;
  for (const std::string& args : commands) {
    // The complete result, without a limit.
    const LimitedRun unlimited = run_limited(8 << 20, args, dir);
    ASSERT_EQ(unlimited.exit, 0) << args << "\n" << unlimited.err;
    const std::string complete =
        args.rfind("check", 0) == 0 ? read_text(dir / "stdout") : read_text(out);
    ASSERT_FALSE(complete.empty()) << args;
    for (long kib : {30000L, 50000L, 80000L, 120000L, 200000L}) {
      SCOPED_TRACE(args + " under ulimit -v " + std::to_string(kib));
      std::filesystem::remove(out);
      const LimitedRun r = run_limited(kib, args, dir);
      ASSERT_TRUE(r.exit == 0 || r.exit == 2) << "exit " << r.exit << "\n" << r.err;
      if (r.exit == 2) {
        // Every command names the stage that ran out of memory, in one line of its own: the
        // loader and the builder pass std::bad_alloc on instead of reporting it as an error of
        // the scene, so no "FILE: cannot load the scene: ..." comes before it.
        const std::string head = "animcurve: error: out of memory while ";
        const std::size_t at = r.err.rfind(head);
        ASSERT_NE(at, std::string::npos) << r.err;
        EXPECT_TRUE(at == 0 || r.err[at - 1] == '\n') << r.err;
        EXPECT_EQ(r.err.find('\n', at), r.err.size() - 1) << r.err;
        EXPECT_EQ(r.err.find(scene + ":"), std::string::npos) << r.err;
        EXPECT_EQ(r.err.find("cannot load"), std::string::npos) << r.err;
        EXPECT_EQ(r.err.find("cannot build"), std::string::npos) << r.err;
        EXPECT_EQ(r.err.find("std::bad_alloc"), std::string::npos) << r.err;
        EXPECT_EQ(r.err.find("internal error"), std::string::npos) << r.err;
        loading += r.err.find(head + "loading " + scene) != std::string::npos ||
                   r.err.find(head + "building channels") != std::string::npos;
        EXPECT_FALSE(std::filesystem::exists(out)) << "a partial output file";
        out_of_memory += r.err.find("out of memory while ") != std::string::npos;
      } else {
        ++finished;
        if (args.rfind("check", 0) != 0) {
          EXPECT_EQ(read_text(out), complete);
        }
      }
      for (const std::string& name : dir.entries()) {
        EXPECT_EQ(name.find(".animcurve-tmp-"), std::string::npos) << name;
      }
    }
  }
  // The limits span both outcomes: the out-of-memory path really ran.
  EXPECT_GT(out_of_memory, 0);
  EXPECT_GT(finished, 0);
  // Among them, running out while loading or building the scene (the loader's own bad_alloc).
  EXPECT_GT(loading, 0);
}

}  // namespace
}  // namespace animcurve::cli_test
