// The bad-input suite: every scene of tests/data/bad/expected.json (committed or generated
// from its recipe) is refused with the message, the place and the kind the manifest names,
// through the same path a program takes: load_scene_file / load_scene_text, then
// build_channels.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <fstream>
#include <iterator>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <animcurve/io/scene.hpp>

namespace animcurve {
namespace {

const std::string kBad = std::string(ANIMCURVE_SOURCE_DIR) + "/tests/data/bad/";

std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

nlohmann::json manifest() { return nlohmann::json::parse(read_file(kBad + "expected.json")); }

// The errors of loading then building, as a program sees them.
std::vector<SceneError> errors_of(const SceneLoad& load, const std::string& file) {
  if (!load.ok()) return load.errors;
  return build_channels(*load.scene, file).errors;
}

std::string text_of_recipe(const nlohmann::json& g) {
  std::string text = g.at("prefix").get<std::string>();
  const std::string repeat = g.at("repeat").get<std::string>();
  const std::size_t count = g.at("count").get<std::size_t>();
  text.reserve(text.size() + repeat.size() * count + 64);
  for (std::size_t i = 0; i < count; ++i) text += repeat;
  return text + g.at("suffix").get<std::string>();
}

bool is_line_column(const std::string& where, std::size_t& line, std::size_t& column) {
  const std::size_t colon = where.find(':');
  if (where.empty() || where[0] == '/' || colon == std::string::npos) return false;
  line = std::stoul(where.substr(0, colon));
  column = std::stoul(where.substr(colon + 1));
  return true;
}

bool valid_utf8(const std::string& s) {
  try {
    (void)nlohmann::json(s).dump();  // strict: throws on invalid UTF-8
    return true;
  } catch (const nlohmann::json::exception&) {
    return false;
  }
}

TEST(BadInput, ManifestHasAtLeastFortyCasesAndEveryCommittedFileIsListed) {
  const nlohmann::json m = manifest();
  EXPECT_GE(m.size(), 40u);
  for (const auto& [name, entry] : m.items()) {
    EXPECT_EQ(entry.at("exit").get<int>(), 2) << name;
    EXPECT_FALSE(entry.at("message").get<std::string>().empty()) << name;
    const std::string kind = entry.at("kind").get<std::string>();
    EXPECT_NE(std::find(std::begin(kErrorKindNames), std::end(kErrorKindNames), kind),
              std::end(kErrorKindNames))
        << name << ": no ErrorKind is named " << kind;
    if (!entry.contains("generate")) {
      std::ifstream probe(kBad + name, std::ios::binary);
      EXPECT_TRUE(probe.good()) << name << " is listed but not committed";
    }
  }
}

TEST(BadInput, EveryCaseIsRefusedWithItsMessageAtItsPlaceAndOfItsKind) {
  const nlohmann::json m = manifest();
  for (const auto& [name, entry] : m.items()) {
    SCOPED_TRACE(name);
    const std::string message = entry.at("message").get<std::string>();
    const std::string where = entry.at("where").get<std::string>();
    const std::string kind = entry.at("kind").get<std::string>();
    const std::string file = kBad + name;
    const SceneLoad load = entry.contains("generate")
                               ? load_scene_text(text_of_recipe(entry.at("generate")), file)
                               : load_scene_file(file);
    const std::vector<SceneError> errors = errors_of(load, file);
    ASSERT_FALSE(errors.empty()) << "accepted";

    std::size_t line = 0, column = 0;
    const bool by_line = is_line_column(where, line, column);
    bool found = false;
    for (const SceneError& e : errors) {
      // Every message names the file, stays short and prints as valid UTF-8.
      EXPECT_EQ(e.file, file);
      EXPECT_EQ(e.format().rfind(file, 0), 0u) << e.format();
      EXPECT_LT(e.message.size(), 600u) << e.message.substr(0, 600);
      EXPECT_TRUE(valid_utf8(e.message)) << e.message;
      const bool place =
          by_line ? (e.line == line && e.column == column) : (e.line == 0 && e.pointer == where);
      if (place && e.message.find(message) != std::string::npos && to_string(e.kind) == kind) {
        found = true;
      }
    }
    std::string all;
    for (const SceneError& e : errors) {
      all += "\n  [" + std::string(to_string(e.kind)) + "] " + e.format().substr(kBad.size());
    }
    EXPECT_TRUE(found) << "expected " << kind << " \"" << message << "\" at \"" << where
                       << "\", got:" << all;
  }
}

// Each kind names what failed for a program to act on: the corpus and an unreadable file
// between them produce every one, so none is declared and never used.
TEST(BadInput, EveryErrorKindIsProducedByAtLeastOneBadInput) {
  const nlohmann::json m = manifest();
  std::set<std::string> produced;
  for (const auto& [name, entry] : m.items()) produced.insert(entry.at("kind").get<std::string>());
  const SceneLoad absent = load_scene_file(kBad + "no_such_file.json");
  ASSERT_EQ(absent.errors.size(), 1u);
  EXPECT_EQ(absent.errors[0].kind, ErrorKind::io);
  EXPECT_NE(absent.errors[0].message.find("cannot open the file"), std::string::npos);
  const SceneLoad directory = load_scene_file(kBad);
  ASSERT_EQ(directory.errors.size(), 1u);
  EXPECT_EQ(directory.errors[0].kind, ErrorKind::io);
  produced.insert(std::string(to_string(absent.errors[0].kind)));
  for (const std::string_view name : kErrorKindNames) {
    EXPECT_TRUE(produced.count(std::string(name))) << "no bad input produces " << name;
  }
}

TEST(BadInput, ErrorKindNamesAreTheEnumeratorsInOrder) {
  // The names Python and reports show are the enumerators' own (spelled out here, not read
  // from the table they test).
  EXPECT_EQ(to_string(ErrorKind::syntax), "syntax");
  EXPECT_EQ(to_string(ErrorKind::unknown_name), "unknown_name");
  EXPECT_EQ(to_string(ErrorKind::regression), "regression");
  EXPECT_EQ(to_string(ErrorKind::unsupported), "unsupported");
  EXPECT_EQ(to_string(ErrorKind::limit), "limit");
  EXPECT_EQ(to_string(ErrorKind::io), "io");
  EXPECT_EQ(std::size(kErrorKindNames), 13u);
}

TEST(BadInput, ErrorsAreCappedAtMaxErrorsWithOneNoteThatItStopped) {
  const std::string file = kBad + "many_errors.json";
  const SceneLoad load = load_scene_file(file);
  ASSERT_FALSE(load.ok());
  // 60 channels with an unknown curve each: 50 reported, then the note.
  ASSERT_EQ(load.errors.size(), 51u);
  for (std::size_t i = 0; i < 50; ++i) {
    EXPECT_EQ(load.errors[i].pointer, "/channels/" + std::to_string(i) + "/curve");
  }
  EXPECT_NE(load.errors.back().message.find("stopping after 50 errors"), std::string::npos);
  EXPECT_EQ(load.errors.back().kind, ErrorKind::limit);
  for (std::size_t i = 0; i < 50; ++i) EXPECT_EQ(load.errors[i].kind, ErrorKind::unknown_name);

  LoadLimits few;
  few.max_errors = 3;
  EXPECT_EQ(load_scene_file(file, few).errors.size(), 4u);
}

TEST(BadInput, TheFileReaderRefusesAFileOverTheSizeLimitWithoutParsingIt) {
  LoadLimits small;
  small.max_file_bytes = 100;
  const std::string file = kBad + "unterminated_long_string.json";
  const SceneLoad load = load_scene_file(file, small);
  ASSERT_EQ(load.errors.size(), 1u);
  EXPECT_NE(load.errors[0].message.find("larger than the limit of 100 bytes"), std::string::npos);
  EXPECT_EQ(load.errors[0].line, 0u);
}

TEST(BadInput, LimitsAreAdjustable) {
  const std::string text = R"({"animcurve": 1, "duration": 1, "channels": [
    {"name": "a", "curve": "linear", "points": [[0, 0], [0.5, 1], [0.9, 0]]},
    {"name": "b", "curve": "step", "points": [[0, [[[1]]]]]}]})";
  LoadLimits limits;
  limits.max_points = 2;
  limits.max_channels = 5;
  SceneLoad load = load_scene_text(text, "s.json", limits);
  ASSERT_FALSE(load.errors.empty());
  EXPECT_EQ(load.errors[0].pointer, "/channels/0/points");
  EXPECT_NE(load.errors[0].message.find("3 points exceed the limit of 2"), std::string::npos);

  limits = {};
  limits.max_channels = 1;
  load = load_scene_text(text, "s.json", limits);
  ASSERT_EQ(load.errors.size(), 1u);
  EXPECT_EQ(load.errors[0].pointer, "/channels");

  // Depth: the scene is level 1, so [[[1]]] inside a point reaches level 7.
  limits = {};
  limits.max_depth = 6;
  load = load_scene_text(text, "s.json", limits);
  ASSERT_EQ(load.errors.size(), 1u);
  EXPECT_EQ(load.errors[0].line, 3u);
  const std::size_t at = text.find("[[[1") + 1;  // the second '[' opens level 7
  EXPECT_EQ(load.errors[0].column, at - (text.rfind('\n', at) + 1) + 1);
  EXPECT_NE(load.errors[0].message.find("nesting deeper than 6 levels"), std::string::npos);

  limits.max_depth = 8;
  load = load_scene_text(text, "s.json", limits);
  ASSERT_FALSE(load.errors.empty());
  EXPECT_EQ(load.errors[0].pointer, "/channels/1/points/0/1");
}

}  // namespace
}  // namespace animcurve
