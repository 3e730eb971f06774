// "Nothing lost, nothing clobbered": what `-o PATH` and standard output do with every kind of
// path (docs/robustness.md, "Output files"). Each refusal is checked to happen before any work:
// the scene named is a file that does not exist, so a refusal that came after loading would
// show the loader's message instead of the output's.
#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include <thread>

#include "cli_run.hpp"

namespace animcurve::cli_test {
namespace {

const std::string kScene = kSamples + "pendulum.json";
const std::string kNoScene = "/nonexistent/scene.json";

struct FileInfo {
  bool exists = false;
  mode_t type = 0, mode = 0;
  ino_t inode = 0;
  uid_t uid = 0;
  nlink_t links = 0;
};
FileInfo lstat_of(const std::string& path) {
  struct stat st {};
  FileInfo info;
  if (::lstat(path.c_str(), &st) != 0) return info;
  info.exists = true;
  info.type = st.st_mode & S_IFMT;
  info.mode = st.st_mode & 07777;
  info.inode = st.st_ino;
  info.uid = st.st_uid;
  info.links = st.st_nlink;
  return info;
}

// The CSV eval prints for the pendulum at 10 fps, from the command itself writing to standard
// output (the reference for what a file must hold).
std::string expected_csv() {
  const CliRun r = run_cli({"eval", kScene, "--fps", "10"});
  EXPECT_EQ(r.exit, 0) << r.err;
  EXPECT_GT(r.out.size(), 100u);
  return r.out;
}

bool no_temporary_files(const TempDir& dir) {
  for (const std::string& name : dir.entries()) {
    if (name.find(".animcurve-tmp-") != std::string::npos) return false;
  }
  return true;
}

// Refused before the work: exit 2, the output's reason, no word from the loader.
void expect_refused_before_work(const CliRun& r, const std::string& reason) {
  EXPECT_EQ(r.exit, 2) << r.err;
  EXPECT_NE(r.err.find("animcurve: error: -o "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(reason), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("nonexistent"), std::string::npos) << "refused after loading:\n" << r.err;
}

CliRun run_shell(const std::string& command) {
  TempDir io;
  const std::string full = "timeout 60 sh -c " + shell_quote(command) + " </dev/null >" +
                           shell_quote(io / "stdout") + " 2>" + shell_quote(io / "stderr");
  const int status = std::system(full.c_str());
  CliRun r;
  r.exit = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  r.out = read_text(io / "stdout");
  r.err = read_text(io / "stderr");
  return r;
}

// A scene of `channels` smooth channels of 8 keys each, 10 s long.
std::string many_channels(int channels) {
  std::string text =
      "{\"animcurve\": 1, \"name\": \"many\", \"duration\": 10, \"fps\": 30,\n"
      " \"channels\": [\n";
  for (int c = 0; c < channels; ++c) {
    text += c ? ",\n" : "";
    text +=
        "  {\"name\": \"c" + std::to_string(c) + "\", \"curve\": \"catmull-rom\", \"points\": [";
    for (int k = 0; k < 8; ++k) {
      text += (k ? ", [" : "[") + std::to_string(k * 10.0 / 7) + ", " +
              std::to_string((c * 7 + k * 13) % 29) + "]";
    }
    text += "]}";
  }
  return text + "]}\n";
}

TEST(CliOutputSafety, NewFileIsWrittenCompleteWithTheUmaskMode) {
  TempDir dir;
  const CliRun r = run_cli({"eval", kScene, "--fps", "10", "-o", dir / "new.csv"});
  ASSERT_EQ(r.exit, 0) << r.err;
  EXPECT_EQ(read_text(dir / "new.csv"), expected_csv());
  const mode_t mask = ::umask(0);
  ::umask(mask);
  EXPECT_EQ(lstat_of(dir / "new.csv").mode, 0666 & ~mask);
  EXPECT_TRUE(no_temporary_files(dir));
}

TEST(CliOutputSafety, ExistingFileIsReplacedAtomicallyAndKeepsMode600) {
  TempDir dir;
  const std::string file = dir / "private.csv";
  write_text(file, "old\n");
  ASSERT_EQ(::chmod(file.c_str(), 0600), 0);
  const FileInfo before = lstat_of(file);
  const CliRun r = run_cli({"eval", kScene, "--fps", "10", "-o", file});
  ASSERT_EQ(r.exit, 0) << r.err;
  EXPECT_EQ(read_text(file), expected_csv());
  const FileInfo after = lstat_of(file);
  EXPECT_EQ(after.mode, 0600u);
  EXPECT_EQ(after.uid, before.uid);
  EXPECT_NE(after.inode, before.inode) << "replaced by a rename, not rewritten in place";
  EXPECT_TRUE(no_temporary_files(dir));
}

TEST(CliOutputSafety, FileWithoutWriteBitsIsRefusedUnlessForced) {
  TempDir dir;
  const std::string file = dir / "locked.csv";
  write_text(file, "old\n");
  ASSERT_EQ(::chmod(file.c_str(), 0444), 0);
  // Refused before any work, as root too (root may write anything, the mode says "don't").
  const CliRun refused = run_cli({"eval", kNoScene, "-o", file});
  expect_refused_before_work(refused, "read-only (mode 444); --force replaces it");
  EXPECT_EQ(read_text(file), "old\n");
  const CliRun plot_refused = run_cli({"plot", kNoScene, "--format", "svg", "-o", file});
  expect_refused_before_work(plot_refused, "--force");

  const CliRun forced = run_cli({"eval", kScene, "--fps", "10", "-o", file, "--force"});
  ASSERT_EQ(forced.exit, 0) << forced.err;
  EXPECT_EQ(read_text(file), expected_csv());
  EXPECT_EQ(lstat_of(file).mode, 0444u);
  const CliRun plot_forced = run_cli({"plot", kScene, "--format", "svg", "-o", file, "--force"});
  ASSERT_EQ(plot_forced.exit, 0) << plot_forced.err;
  EXPECT_EQ(read_text(file).rfind("<svg", 0) == 0 || read_text(file).rfind("<?xml", 0) == 0, true);
  EXPECT_EQ(lstat_of(file).mode, 0444u);
  EXPECT_TRUE(no_temporary_files(dir));
}

TEST(CliOutputSafety, ForceIsDocumentedInTheHelpOfEverySubcommandWithOutput) {
  for (const char* sub : {"eval", "plot"}) {
    const CliRun r = run_cli({sub, "--help"});
    EXPECT_EQ(r.exit, 0);
    EXPECT_NE(r.out.find("--force"), std::string::npos) << sub << ":\n" << r.out;
  }
}

TEST(CliOutputSafety, SymlinkStaysALinkAndItsTargetIsWritten) {
  TempDir dir;
  write_text(dir / "target.csv", "old\n");
  ASSERT_EQ(::symlink("target.csv", (dir / "link.csv").c_str()), 0);
  const CliRun r = run_cli({"eval", kScene, "--fps", "10", "-o", dir / "link.csv"});
  ASSERT_EQ(r.exit, 0) << r.err;
  EXPECT_EQ(lstat_of(dir / "link.csv").type, static_cast<mode_t>(S_IFLNK));
  EXPECT_EQ(read_text(dir / "target.csv"), expected_csv());
  EXPECT_TRUE(no_temporary_files(dir));
}

TEST(CliOutputSafety, DanglingSymlinkCreatesItsTargetWhenTheDirectoryExists) {
  TempDir dir;
  ASSERT_EQ(::mkdir((dir / "sub").c_str(), 0755), 0);
  ASSERT_EQ(::symlink("sub/made.csv", (dir / "link.csv").c_str()), 0);
  const CliRun r = run_cli({"eval", kScene, "--fps", "10", "-o", dir / "link.csv"});
  ASSERT_EQ(r.exit, 0) << r.err;
  EXPECT_EQ(lstat_of(dir / "link.csv").type, static_cast<mode_t>(S_IFLNK));
  EXPECT_EQ(lstat_of(dir / "sub/made.csv").type, static_cast<mode_t>(S_IFREG));
  EXPECT_EQ(read_text(dir / "link.csv"), expected_csv());

  // A dangling link into a directory that does not exist is refused before the work.
  ASSERT_EQ(::symlink("nowhere/x.csv", (dir / "lost.csv").c_str()), 0);
  const CliRun lost = run_cli({"eval", kNoScene, "-o", dir / "lost.csv"});
  expect_refused_before_work(lost, "does not exist");
  EXPECT_EQ(lstat_of(dir / "lost.csv").type, static_cast<mode_t>(S_IFLNK));
}

TEST(CliOutputSafety, HardLinkedFileIsRefusedOrWithForceWrittenInPlace) {
  TempDir dir;
  const std::string a = dir / "a.csv", b = dir / "b.csv";
  write_text(a, "old\n");
  ASSERT_EQ(::link(a.c_str(), b.c_str()), 0);
  const CliRun refused = run_cli({"eval", kNoScene, "-o", a});
  expect_refused_before_work(refused, "2 hard links");
  EXPECT_EQ(read_text(a), "old\n");

  // --force writes in place: both names see the new content, still one file. A longer old
  // content is cut to the new length.
  write_text(a, std::string(20000, 'x'));
  const CliRun forced = run_cli({"eval", kScene, "--fps", "10", "-o", a, "--force"});
  ASSERT_EQ(forced.exit, 0) << forced.err;
  EXPECT_EQ(read_text(a), expected_csv());
  EXPECT_EQ(read_text(b), expected_csv());
  EXPECT_EQ(lstat_of(a).inode, lstat_of(b).inode);
  EXPECT_EQ(lstat_of(a).links, 2u);
  EXPECT_TRUE(no_temporary_files(dir));
}

TEST(CliOutputSafety, DirectoryIsRefusedEvenWithForce) {
  TempDir dir;
  ASSERT_EQ(::mkdir((dir / "d").c_str(), 0755), 0);
  for (bool force : {false, true}) {
    std::vector<std::string> args = {"eval", kNoScene, "-o", dir / "d"};
    if (force) args.push_back("--force");
    expect_refused_before_work(run_cli(args), "is a directory");
    EXPECT_EQ(lstat_of(dir / "d").type, static_cast<mode_t>(S_IFDIR));
  }
  EXPECT_EQ(dir.entries(), std::vector<std::string>{"d"});
}

TEST(CliOutputSafety, MissingDirectoryIsRefusedBeforeWork) {
  TempDir dir;
  expect_refused_before_work(run_cli({"eval", kNoScene, "-o", dir / "no/such/out.csv"}),
                             "does not exist");
  expect_refused_before_work(run_cli({"plot", kNoScene, "-o", dir / "no/out.svg"}),
                             "does not exist");
  EXPECT_TRUE(dir.entries().empty());
}

TEST(CliOutputSafety, DevNullAndDevStdoutAreWrittenAsStreams) {
  const CliRun null = run_cli({"eval", kScene, "--fps", "10", "-o", "/dev/null"});
  EXPECT_EQ(null.exit, 0) << null.err;
  EXPECT_TRUE(null.out.empty());
  EXPECT_EQ(lstat_of("/dev/null").type, static_cast<mode_t>(S_IFCHR));
  const CliRun out = run_cli({"eval", kScene, "--fps", "10", "-o", "/dev/stdout"});
  EXPECT_EQ(out.exit, 0) << out.err;
  EXPECT_EQ(out.out, expected_csv());
}

TEST(CliOutputSafety, FullDeviceGivesExit2WithAMessageAndStaysADevice) {
  // A device node of our own when root may make one, else the system's /dev/full.
  TempDir dir;
  std::string full = "/dev/full";
  if (::geteuid() == 0 && ::mknod((dir / "full").c_str(), S_IFCHR | 0666, makedev(1, 7)) == 0) {
    full = dir / "full";
  } else {
    std::cout << "not root: writing the system's /dev/full\n";
  }
  const CliRun r = run_cli({"eval", kScene, "--fps", "10", "-o", full});
  EXPECT_EQ(r.exit, 2);
  EXPECT_NE(r.err.find("animcurve: error: -o " + full + ": cannot write: No space left on device"),
            std::string::npos)
      << r.err;
  EXPECT_EQ(lstat_of(full).type, static_cast<mode_t>(S_IFCHR));
  const CliRun forced = run_cli({"plot", kScene, "-o", full, "--force"});
  EXPECT_EQ(forced.exit, 2);
  EXPECT_EQ(lstat_of(full).type, static_cast<mode_t>(S_IFCHR)) << "never replaced";
}

TEST(CliOutputSafety, StandardOutputOnAFullDiskGivesExit2WithAMessage) {
  for (const std::string sub : {"check", "eval"}) {
    const CliRun r = run_shell(shell_quote(ANIMCURVE_CLI) + " " + sub + " " + shell_quote(kScene) +
                               " >/dev/full");
    EXPECT_EQ(r.exit, 2) << sub;
    EXPECT_NE(r.err.find("animcurve: error: cannot write to standard output: No space left on "
                         "device"),
              std::string::npos)
        << sub << ": " << r.err;
  }
}

TEST(CliOutputSafety, ReaderClosingThePipeEarlyEndsTheCommandQuietlyWithExit0) {
  TempDir dir;
  write_text(dir / "many.json", many_channels(200));
  // eval of 200 channels × 30001 frames would print ~60 MB; head takes one line.
  const std::string command = "{ " + shell_quote(ANIMCURVE_CLI) + " eval " +
                              shell_quote(dir / "many.json") + " --fps 3000 2>" +
                              shell_quote(dir / "err") + "; echo $? >" + shell_quote(dir / "rc") +
                              "; } | head -1";
  const auto start = std::chrono::steady_clock::now();
  const CliRun r = run_shell(command);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_EQ(r.exit, 0);
  EXPECT_EQ(r.out.rfind("time,c0,c1,", 0), 0u) << r.out.substr(0, 100);
  EXPECT_EQ(read_text(dir / "rc"), "0\n");
  EXPECT_EQ(read_text(dir / "err"), "");
  EXPECT_LT(seconds, 30.0) << "the command kept working after the reader left";
}

// Starts animcurve with `args` (stdout and stderr to files in `dir`) and returns its pid.
pid_t spawn_cli(const std::vector<std::string>& args, const TempDir& dir) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    const int out = ::open((dir / "stdout").c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int err = ::open((dir / "stderr").c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    ::dup2(out, 1);
    ::dup2(err, 2);
    std::vector<char*> argv;
    std::string program = ANIMCURVE_CLI;
    argv.push_back(program.data());
    std::vector<std::string> copy = args;
    for (std::string& a : copy) argv.push_back(a.data());
    argv.push_back(nullptr);
    ::execv(program.c_str(), argv.data());
    ::_exit(127);
  }
  return pid;
}

TEST(CliOutputSafety, TerminatingSignalsRemoveTheTemporaryFileAndExit128PlusSignal) {
  TempDir dir;
  write_text(dir / "many.json", many_channels(500));
  const std::string out = dir / "out.csv";
  for (int sig : {SIGTERM, SIGINT, SIGHUP}) {
    SCOPED_TRACE(sig);
    write_text(out, "old\n");
    // 500 channels × 39991 frames: some seconds of work.
    const pid_t pid =
        spawn_cli({"eval", dir / "many.json", "--fps", "3999", "--end", "10", "-o", out}, dir);
    ASSERT_GT(pid, 0);
    bool temp_seen = false;
    for (int i = 0; i < 500 && !temp_seen; ++i) {
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
      temp_seen = !no_temporary_files(dir);
    }
    EXPECT_TRUE(temp_seen) << "the temporary file never appeared";
    std::this_thread::sleep_for(std::chrono::milliseconds(300));  // well into the work
    ASSERT_EQ(::kill(pid, sig), 0);
    int status = 0;
    ASSERT_EQ(::waitpid(pid, &status, 0), pid);
    const int code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    EXPECT_EQ(code, 128 + sig) << read_text(dir / "stderr");
    EXPECT_TRUE(no_temporary_files(dir));
    EXPECT_EQ(read_text(out), "old\n") << "the file is as it was";
  }
}

TEST(CliOutputSafety, LeftoverOfADeadProcessIsRemovedAndReportedALiveOnesIsKept) {
  TempDir dir;
  const pid_t dead = ::fork();
  if (dead == 0) ::_exit(0);
  ASSERT_GT(dead, 0);
  ASSERT_EQ(::waitpid(dead, nullptr, 0), dead);
  const std::string dead_name = ".out.csv.animcurve-tmp-" + std::to_string(dead) + "-a1b2c3";
  // This test process is alive: its "temporary file" belongs to a concurrent writer.
  const std::string live_name = ".out.csv.animcurve-tmp-" + std::to_string(::getpid()) + "-z9y8x7";
  write_text(dir / dead_name, "partial");
  write_text(dir / live_name, "in progress");
  const CliRun r = run_cli({"eval", kScene, "--fps", "10", "-o", dir / "out.csv"});
  ASSERT_EQ(r.exit, 0) << r.err;
  EXPECT_NE(r.err.find("animcurve: removed leftover temporary file " + (dir / dead_name) +
                       " of process " + std::to_string(dead)),
            std::string::npos)
      << r.err;
  EXPECT_FALSE(lstat_of(dir / dead_name).exists);
  EXPECT_EQ(read_text(dir / live_name), "in progress");
  EXPECT_EQ(read_text(dir / "out.csv"), expected_csv());
}

TEST(CliOutputSafety, UnprivilegedUserMayNotReplaceARootOwnedReadOnlyFileWithoutForce) {
  if (::geteuid() != 0) {
    // Not root: the user cannot make a file of another owner; a 444 file of their own is
    // covered by FileWithoutWriteBitsIsRefusedUnlessForced.
    GTEST_SKIP() << "needs root to create a root-owned file and run as nobody";
  }
  if (std::system("command -v setpriv >/dev/null 2>&1") != 0) {
    GTEST_SKIP() << "setpriv is not installed";
  }
  // What nobody runs and reads is copied into a directory of its own: the checkout may lie in
  // a directory other users cannot enter (a home directory of mode 700, a mktemp -d folder).
  TempDir bin;
  ASSERT_EQ(::chmod(bin.path().c_str(), 0755), 0);
  const std::string cli = bin / "animcurve", scene = bin / "pendulum.json";
  std::filesystem::copy_file(ANIMCURVE_CLI, cli);
  std::filesystem::copy_file(kScene, scene);
  ASSERT_EQ(::chmod(cli.c_str(), 0755), 0);
  ASSERT_EQ(::chmod(scene.c_str(), 0644), 0);
  TempDir dir;
  ASSERT_EQ(::chmod(dir.path().c_str(), 0777), 0);  // world-writable, not sticky
  const std::string file = dir / "root.csv";
  write_text(file, "old\n");
  ASSERT_EQ(::chmod(file.c_str(), 0444), 0);
  const std::string as_nobody =
      "setpriv --reuid=nobody --regid=nogroup --clear-groups " + shell_quote(cli) + " eval ";
  const CliRun refused = run_shell(as_nobody + shell_quote(kNoScene) + " -o " + shell_quote(file));
  expect_refused_before_work(refused, "read-only (mode 444)");
  EXPECT_EQ(read_text(file), "old\n");

  // A root-owned 644 file: the bits allow writing but not to nobody.
  ASSERT_EQ(::chmod(file.c_str(), 0644), 0);
  const CliRun other = run_shell(as_nobody + shell_quote(kNoScene) + " -o " + shell_quote(file));
  expect_refused_before_work(other, "you may not write it");
  EXPECT_EQ(read_text(file), "old\n");
  EXPECT_EQ(lstat_of(file).uid, 0u);

  // --force replaces it (the directory allows it); nobody cannot give the file to root, so
  // the new file is nobody's, with the old mode.
  const CliRun forced =
      run_shell(as_nobody + shell_quote(scene) + " --fps 10 -o " + shell_quote(file) + " --force");
  ASSERT_EQ(forced.exit, 0) << forced.err;
  EXPECT_EQ(read_text(file), expected_csv());
  EXPECT_EQ(lstat_of(file).mode, 0644u);
  EXPECT_NE(lstat_of(file).uid, 0u);
  EXPECT_TRUE(no_temporary_files(dir));

  // In a sticky directory (as /tmp) another user's file cannot be renamed over: refused
  // before the work, even with --force.
  ASSERT_EQ(::chmod(dir.path().c_str(), 01777), 0);
  std::filesystem::remove(file);
  write_text(file, "old\n");
  const CliRun sticky =
      run_shell(as_nobody + shell_quote(kNoScene) + " -o " + shell_quote(file) + " --force");
  expect_refused_before_work(sticky, "is sticky");
  EXPECT_EQ(read_text(file), "old\n");

  // A directory nobody may not write: refused before the work.
  TempDir closed;
  const CliRun no_dir =
      run_shell(as_nobody + shell_quote(kNoScene) + " -o " + shell_quote(closed / "x.csv"));
  expect_refused_before_work(no_dir, "Permission denied");
}

}  // namespace
}  // namespace animcurve::cli_test
