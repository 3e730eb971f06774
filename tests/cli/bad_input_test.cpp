// The bad-input suite through the command: for every scene of tests/data/bad/expected.json,
// each subcommand exits 2 with the manifest's message at its place ("FILE:LINE:COLUMN: ..." or
// "FILE: /pointer: ..."), writes nothing, and does not hang (a generous timeout, not a
// performance threshold).
#include <sstream>

#include "cli_run.hpp"

namespace animcurve::cli_test {
namespace {

const std::string kBad = kSource + "/tests/data/bad/";

std::string recipe_text(const nlohmann::json& g) {
  std::string text = g.at("prefix").get<std::string>();
  const std::string repeat = g.at("repeat").get<std::string>();
  const std::size_t count = g.at("count").get<std::size_t>();
  for (std::size_t i = 0; i < count; ++i) text += repeat;
  return text + g.at("suffix").get<std::string>();
}

// The stderr line that carries the location and the message, if any.
bool has_located_message(const std::string& err, const std::string& file, const std::string& where,
                         const std::string& message) {
  std::string prefix;
  if (where.empty()) {
    prefix = file + ": ";
  } else if (where[0] == '/') {
    prefix = file + ": " + where + ": ";
  } else {
    prefix = file + ":" + where + ": ";  // LINE:COLUMN
  }
  std::istringstream lines(err);
  for (std::string line; std::getline(lines, line);) {
    if (line.rfind(prefix, 0) == 0 && line.find(message, prefix.size()) != std::string::npos) {
      return true;
    }
  }
  return false;
}

TEST(CliBadInput, EverySubcommandRefusesEveryBadSceneWithItsLocatedMessage) {
  const nlohmann::json manifest = nlohmann::json::parse(read_text(kBad + "expected.json"));
  ASSERT_GE(manifest.size(), 40u);
  TempDir dir;
  for (const auto& [name, entry] : manifest.items()) {
    std::string file = kBad + name;
    if (entry.contains("generate")) {
      file = dir / name;
      write_text(file, recipe_text(entry.at("generate")));
    }
    const std::string message = entry.at("message").get<std::string>();
    const std::string where = entry.at("where").get<std::string>();
    const int expected_exit = entry.at("exit").get<int>();
    const std::string svg = dir / "out.svg";
    const std::vector<std::vector<std::string>> commands = {
        {"eval", file},
        {"eval", file, "--format", "json", "-o", dir / "out.json"},
        {"check", file},
        {"check", file, "--loop", "--strict", "--format", "json"},
        {"plot", file, "-o", svg},
    };
    for (const auto& args : commands) {
      SCOPED_TRACE(name + ": " + ::testing::PrintToString(args));
      const CliRun r = run_cli(args);
      EXPECT_EQ(r.exit, expected_exit) << r.err;
      EXPECT_TRUE(has_located_message(r.err, file, where, message))
          << "expected \"" << message << "\" at \"" << where << "\", got:\n"
          << r.err;
      EXPECT_LT(r.seconds, 30.0) << "hang guard";
      EXPECT_EQ(r.err.find("internal error"), std::string::npos) << r.err;
    }
    EXPECT_FALSE(std::filesystem::exists(svg)) << name;
    EXPECT_FALSE(std::filesystem::exists(dir / "out.json")) << name;
    if (entry.contains("generate")) std::filesystem::remove(file);
    EXPECT_TRUE(dir.entries().empty()) << name << ": something was left behind";
  }
}

TEST(CliBadInput, StandardInputErrorsNameStdin) {
  const std::string text = read_text(kBad + "truncated.json");
  const CliRun r = run_cli_input({"check", "-"}, text);
  EXPECT_EQ(r.exit, 2);
  EXPECT_EQ(r.err.rfind("<stdin>:", 0), 0u) << r.err;
}

}  // namespace
}  // namespace animcurve::cli_test
