// Every example in every --help runs: the examples are read out of the help texts and run by
// the shell in a directory holding a copy of the repository's samples/, as a user who copies
// them from the repository root would. Each exits 0, or the status its comment documents
// ("# exit status N: ...").
#include <regex>

#include "cli_run.hpp"

namespace animcurve::cli_test {
namespace {

struct Example {
  std::string help;     // the help it comes from, e.g. "animcurve plot --help"
  std::string command;  // the shell command line, comment included
  int status = 0;       // documented exit status
};

std::string trim(const std::string& s) {
  const std::size_t begin = s.find_first_not_of(" \t");
  if (begin == std::string::npos) return {};
  return s.substr(begin, s.find_last_not_of(" \t") - begin + 1);
}

// The indented lines after "Examples:" that run animcurve.
std::vector<Example> examples_in(const std::string& help_name, const std::string& text) {
  std::vector<Example> found;
  std::istringstream lines(text);
  std::string line;
  bool inside = false;
  while (std::getline(lines, line)) {
    if (trim(line) == "Examples:") {
      inside = true;
      continue;
    }
    if (!inside) continue;
    if (line.empty() || (line[0] != ' ' && line[0] != '\t')) {
      inside = false;
      continue;
    }
    const std::string command = trim(line);
    if (command.rfind("animcurve ", 0) != 0 && command.find("| animcurve ") == std::string::npos) {
      continue;
    }
    Example e{help_name, command, 0};
    static const std::regex documented(R"(#.*exit status (\d+))");
    std::smatch m;
    if (std::regex_search(command, m, documented)) e.status = std::stoi(m[1]);
    found.push_back(e);
  }
  return found;
}

// Every help but edit's, whose examples start a server that runs until it is stopped (the
// editor's tests run it: edit_server_test.cpp, tests/browser/edit_test.mjs).
std::vector<Example> all_examples() {
  std::vector<Example> all;
  const std::vector<std::vector<std::string>> helps = {
      {"--help"},         {"eval", "--help"},   {"check", "--help"},  {"plot", "--help"},
      {"view", "--help"}, {"export", "--help"}, {"import", "--help"}, {"bake", "--help"}};
  for (const auto& args : helps) {
    const CliRun r = run_cli(args);
    EXPECT_EQ(r.exit, 0) << ::testing::PrintToString(args);
    std::string name = "animcurve";
    for (const std::string& a : args) name += " " + a;
    const std::vector<Example> found = examples_in(name, r.out);
    EXPECT_FALSE(found.empty()) << name << " shows no example:\n" << r.out;
    all.insert(all.end(), found.begin(), found.end());
  }
  return all;
}

TEST(CliHelpExamples, TheHelpTextsHoldExamplesForEverySubcommand) {
  const std::vector<Example> examples = all_examples();
  for (const char* sub : {"eval", "check", "plot", "view", "export", "import", "bake"}) {
    const std::string needle = std::string("animcurve ") + sub + " ";
    EXPECT_TRUE(std::any_of(examples.begin(), examples.end(), [&](const Example& e) {
      return e.help == needle + "--help" && e.command.find(needle) != std::string::npos;
    })) << sub;
  }
  // A documented non-zero status is read as such (check on a scene that pops as a loop).
  EXPECT_TRUE(std::any_of(examples.begin(), examples.end(),
                          [](const Example& e) { return e.status == 1; }));
}

TEST(CliHelpExamples, EveryExampleRunsWithItsDocumentedExitStatus) {
  const std::vector<Example> examples = all_examples();
  ASSERT_GE(examples.size(), 8u);
  for (const Example& e : examples) {
    SCOPED_TRACE(e.help + ": " + e.command);
    // A fresh working directory per example: a copy of samples/ and `animcurve` on the PATH.
    TempDir work;
    std::filesystem::copy(kSamples, work / "samples", std::filesystem::copy_options::recursive);
    std::filesystem::create_directory(work / "bin");
    std::filesystem::create_symlink(ANIMCURVE_CLI, work / "bin/animcurve");
    const std::string command =
        "cd " + shell_quote(work.path().string()) + " && PATH=" + shell_quote(work / "bin") +
        ":\"$PATH\" timeout 60 sh -c " + shell_quote(e.command) + " </dev/null >" +
        shell_quote(work / "stdout") + " 2>" + shell_quote(work / "stderr");
    const int status = std::system(command.c_str());
    ASSERT_TRUE(WIFEXITED(status));
    const std::string err = read_text(work / "stderr");
    EXPECT_EQ(WEXITSTATUS(status), e.status) << err;
    if (e.status == 0) {
      EXPECT_EQ(err, "");
    }
    EXPECT_EQ(err.find("not found"), std::string::npos) << err;
    // What the example writes with -o is there and not empty.
    static const std::regex output(R"(-o\s+(\S+))");
    std::smatch m;
    if (e.status == 0 && std::regex_search(e.command, m, output)) {
      const std::filesystem::path written = work.path() / m[1].str();
      ASSERT_TRUE(std::filesystem::exists(written)) << written;
      EXPECT_GT(std::filesystem::file_size(written), 0u) << written;
    } else if (e.status == 0) {
      EXPECT_FALSE(read_text(work / "stdout").empty());
    }
  }
}

}  // namespace
}  // namespace animcurve::cli_test
