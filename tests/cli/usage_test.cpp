// The command line itself: --version, --help on every subcommand, usage errors exit 2, and -o
// files that appear complete or not at all.
#include "cli_run.hpp"

namespace animcurve::cli_test {
namespace {

TEST(CliUsage, VersionPrintsTheNameAndAVersionNumber) {
  const CliRun r = run_cli({"--version"});
  EXPECT_EQ(r.exit, 0);
  ASSERT_EQ(r.out.rfind("animcurve ", 0), 0u) << r.out;
  EXPECT_TRUE(std::isdigit(static_cast<unsigned char>(r.out.at(10)))) << r.out;
}

TEST(CliUsage, EverySubcommandHasHelpWithAnExample) {
  const CliRun top = run_cli({"--help"});
  EXPECT_EQ(top.exit, 0);
  for (const char* sub : {"eval", "check", "plot"}) {
    EXPECT_NE(top.out.find(sub), std::string::npos) << sub;
    const CliRun r = run_cli({sub, "--help"});
    EXPECT_EQ(r.exit, 0) << sub;
    EXPECT_NE(r.out.find("Example"), std::string::npos) << sub;
    EXPECT_NE(r.out.find(std::string("animcurve ") + sub), std::string::npos) << sub;
    EXPECT_NE(r.out.find("SCENE"), std::string::npos) << sub;
  }
  // Defaults are shown.
  EXPECT_NE(run_cli({"eval", "--help"}).out.find("csv"), std::string::npos);
  EXPECT_NE(run_cli({"plot", "--help"}).out.find("900"), std::string::npos);
}

TEST(CliUsage, UsageErrorsExitTwoWithAMessage) {
  const std::string scene = kSamples + "pendulum.json";
  const std::vector<std::vector<std::string>> cases = {
      {},
      {"frobnicate"},
      {"eval"},
      {"eval", scene, "--no-such-option"},
      {"check", scene, "--format", "yaml"},
      {"plot", scene, "-o", "x.svg", "--width", "10"},
      {"eval", scene, "extra-argument"},
      {"eval", "/no/such/file.json"},
  };
  for (const auto& args : cases) {
    const CliRun r = run_cli(args);
    EXPECT_EQ(r.exit, 2) << ::testing::PrintToString(args);
    EXPECT_FALSE(r.err.empty()) << ::testing::PrintToString(args);
  }
}

TEST(CliUsage, AnUnknownSubcommandIsNamedWithTheNearestOne) {
  const CliRun evl = run_cli({"evl", kSamples + "pendulum.json"});
  EXPECT_EQ(evl.exit, 2);
  EXPECT_EQ(evl.err, "animcurve: error: unknown subcommand 'evl'; did you mean 'eval'?\n");
  EXPECT_EQ(evl.out, "");
  EXPECT_EQ(run_cli({"chek"}).err,
            "animcurve: error: unknown subcommand 'chek'; did you mean 'check'?\n");
  EXPECT_EQ(run_cli({"plots"}).err,
            "animcurve: error: unknown subcommand 'plots'; did you mean 'plot'?\n");
  // Nothing near: the subcommands are listed instead.
  const CliRun far = run_cli({"frobnicate"});
  EXPECT_EQ(far.exit, 2);
  EXPECT_EQ(far.err.rfind("animcurve: error: unknown subcommand 'frobnicate'", 0), 0u) << far.err;
  for (const char* sub : {"eval", "check", "plot"}) {
    EXPECT_NE(far.err.find(sub), std::string::npos) << far.err;
  }
  EXPECT_EQ(far.err.find("did you mean"), std::string::npos) << far.err;
}

TEST(CliUsage, AnUnknownOptionIsNamedWithTheNearestOneOfItsSubcommand) {
  const std::string scene = kSamples + "pendulum.json";
  // A transposition, a missing letter, the =VALUE form, after a negative value.
  for (const auto& [args, want] : std::vector<std::pair<std::vector<std::string>, std::string>>{
           {{"eval", scene, "--fsp", "10"}, "unknown option '--fsp'; did you mean '--fps'?"},
           {{"eval", scene, "--fsp=10"}, "unknown option '--fsp'; did you mean '--fps'?"},
           {{"eval", scene, "--start", "-1", "--chanels", "x"},
            "unknown option '--chanels'; did you mean '--channels'?"},
           {{"check", scene, "--lop"}, "unknown option '--lop'; did you mean '--loop'?"},
           {{"plot", scene, "-o", "/nonexistent/x.svg", "--overlya"},
            "unknown option '--overlya'; did you mean '--overlay'?"},
           // Nothing near, and one-letter options (every letter is one from the others).
           {{"eval", scene, "--zzzzzz"}, "unknown option '--zzzzzz' (see 'animcurve eval --help')"},
           {{"eval", scene, "-x"}, "unknown option '-x' (see 'animcurve eval --help')"},
           // Not options: listed in the order given.
           {{"eval", scene, "extra", "more"},
            "unexpected arguments 'extra', 'more' (see 'animcurve eval --help')"},
       }) {
    const CliRun r = run_cli(args);
    EXPECT_EQ(r.exit, 2) << ::testing::PrintToString(args);
    EXPECT_EQ(r.err, "animcurve: error: " + want + "\n") << ::testing::PrintToString(args);
    EXPECT_EQ(r.out, "");
  }
}

// Usage errors, CLI11's own included, are one line each in the command's error form.
TEST(CliUsage, EveryUsageErrorStartsWithTheCommandsErrorPrefix) {
  const std::string scene = kSamples + "pendulum.json";
  const std::vector<std::vector<std::string>> cases = {
      {},
      {"--no-such-option"},
      {"eval"},
      {"eval", scene, "--no-such-option"},
      {"eval", scene, "--fps", "abc"},
      {"eval", scene, "--fps"},
      {"eval", scene, "extra-argument"},
      {"check", scene, "--format", "yaml"},
      {"plot", scene},
      {"plot", scene, "-o", "x.svg", "--width", "10"},
      {"eval", scene, "--times", ""},
      {"eval", scene, "--channels", "nope"},
  };
  for (const auto& args : cases) {
    SCOPED_TRACE(::testing::PrintToString(args));
    const CliRun r = run_cli(args);
    EXPECT_EQ(r.exit, 2);
    EXPECT_EQ(r.out, "");
    ASSERT_FALSE(r.err.empty());
    std::istringstream lines(r.err);
    std::string line;
    while (std::getline(lines, line)) {
      EXPECT_EQ(line.rfind("animcurve: error: ", 0), 0u) << r.err;
    }
  }
  // A subcommand's CLI11 error points at that subcommand's help.
  EXPECT_NE(run_cli({"eval"}).err.find("SCENE is required"), std::string::npos);
  EXPECT_NE(run_cli({"eval"}).err.find("animcurve eval --help"), std::string::npos);
}

TEST(CliUsage, HelpAndVersionStillPrintOnStandardOutputAndExitZero) {
  for (const std::vector<std::string>& args :
       std::vector<std::vector<std::string>>{{"--help"},
                                             {"-h"},
                                             {"--version"},
                                             {"eval", "--help"},
                                             {"check", "-h"},
                                             {"plot", "--help"}}) {
    SCOPED_TRACE(::testing::PrintToString(args));
    const CliRun r = run_cli(args);
    EXPECT_EQ(r.exit, 0);
    EXPECT_EQ(r.err, "");
    EXPECT_FALSE(r.out.empty());
    EXPECT_EQ(r.out.find("animcurve: error:"), std::string::npos);
  }
}

TEST(CliUsage, AFailedEvalLeavesNoFileAndKeepsAnExistingOne) {
  TempDir dir;
  write_text(dir / "bad.json", "{\"animcurve\": 1, \"duration\": 1, \"channels\": [{}]}");
  const CliRun r = run_cli({"eval", dir / "bad.json", "-o", dir / "out.csv"});
  EXPECT_EQ(r.exit, 2);
  EXPECT_EQ(dir.entries(), std::vector<std::string>{"bad.json"});

  write_text(dir / "old.csv", "previous contents");
  const CliRun again =
      run_cli({"eval", kSamples + "pendulum.json", "--fps", "0", "-o", dir / "old.csv"});
  EXPECT_EQ(again.exit, 2);
  EXPECT_EQ(read_text(dir / "old.csv"), "previous contents");
  EXPECT_EQ(dir.entries().size(), 2u);
}

TEST(CliUsage, ASuccessfulEvalReplacesAnExistingFileWhole) {
  TempDir dir;
  write_text(dir / "out.json", std::string(100000, 'x'));
  const CliRun r =
      run_cli({"eval", kSamples + "pendulum.json", "--format", "json", "-o", dir / "out.json"});
  ASSERT_EQ(r.exit, 0) << r.err;
  const nlohmann::json parsed =
      nlohmann::json::parse(read_text(dir / "out.json"), nullptr, /*allow_exceptions=*/false);
  EXPECT_FALSE(parsed.is_discarded());
  EXPECT_EQ(parsed.at("channels").size(), 3u);
  EXPECT_EQ(dir.entries(), std::vector<std::string>{"out.json"});
}

}  // namespace
}  // namespace animcurve::cli_test
