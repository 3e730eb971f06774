// The complete scenes docs/scene-format.md shows are scenes a reader can copy: `animcurve check`
// accepts each (exit 0: it loads, builds and, where it loops, does not pop) and `eval` evaluates
// it.
#include <algorithm>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "cli_run.hpp"

namespace animcurve::cli_test {
namespace {

struct Example {
  std::size_t line = 0;  // where its ```json fence is
  std::string text;
};

// Every ```json block of the document that is a whole scene (an object naming the format
// version); fragments are left out.
std::vector<Example> complete_examples(const std::string& doc) {
  std::vector<Example> out;
  for (std::size_t at = doc.find("```json\n"); at != std::string::npos;
       at = doc.find("```json\n", at + 1)) {
    const std::size_t begin = at + 8;
    const std::size_t end = doc.find("```", begin);
    if (end == std::string::npos) break;
    const std::string block = doc.substr(begin, end - begin);
    if (!nlohmann::json::accept(block)) continue;
    const nlohmann::json j = nlohmann::json::parse(block);
    if (!j.is_object() || !j.contains("animcurve")) continue;
    const auto line = static_cast<std::size_t>(
        std::count(doc.begin(), doc.begin() + static_cast<std::ptrdiff_t>(at), '\n') + 1);
    out.push_back({line, block});
  }
  return out;
}

TEST(CliDocExamples, EveryCompleteSceneOfTheFormatDocumentChecksCleanAndEvaluates) {
  const std::string doc = read_text(std::string(ANIMCURVE_SOURCE_DIR) + "/docs/scene-format.md");
  const std::vector<Example> examples = complete_examples(doc);
  ASSERT_GE(examples.size(), 3u);
  TempDir dir;
  for (const Example& e : examples) {
    SCOPED_TRACE("the example at docs/scene-format.md:" + std::to_string(e.line));
    const std::string file = dir / ("example-" + std::to_string(e.line) + ".json");
    write_text(file, e.text);
    const CliRun check = run_cli({"check", file});
    EXPECT_EQ(check.exit, 0) << check.out << check.err;
    const CliRun eval = run_cli({"eval", file, "--fps", "10"});
    EXPECT_EQ(eval.exit, 0) << eval.err;
    EXPECT_GT(std::count(eval.out.begin(), eval.out.end(), '\n'), 2) << eval.out;
  }
}

}  // namespace
}  // namespace animcurve::cli_test
