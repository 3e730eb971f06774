// `animcurve eval` end to end: CSV and JSON on every sample, checked value by value against
// Channel::value of the same file loaded through the library; frames, --times, --channels,
// standard input, output files.
#include <cmath>

#include "cli_run.hpp"

namespace animcurve::cli_test {
namespace {

const std::vector<std::string> kSampleNames = {"walk_cycle", "bouncing_ball", "pendulum",
                                               "curve_gallery", "regression_demo"};

// The frames of a scene: k/fps from 0 to the duration, both ends included.
std::size_t frame_count(double start, double end, double fps) {
  return static_cast<std::size_t>(std::floor((end - start) * fps + 1e-9)) + 1;
}

void expect_no_non_finite(const std::string& text) {
  for (const char* bad : {"nan", "NaN", "inf", "Inf"}) {
    EXPECT_EQ(text.find(bad), std::string::npos) << "output contains " << bad;
  }
}

// Checks a CSV table: header "time,<names>", then per row the values of the named channels.
void expect_csv_matches(const std::string& csv, const Reference& ref,
                        const std::vector<std::string>& names,
                        const std::vector<double>& times) {
  const auto rows = parse_csv(csv);
  ASSERT_EQ(rows.size(), times.size() + 1);
  ASSERT_EQ(rows[0].size(), names.size() + 1);
  EXPECT_EQ(rows[0][0], "time");
  for (std::size_t k = 0; k < names.size(); ++k) EXPECT_EQ(rows[0][k + 1], names[k]);
  for (std::size_t f = 0; f < times.size(); ++f) {
    const auto& row = rows[f + 1];
    ASSERT_EQ(row.size(), names.size() + 1) << "row " << f;
    const double t = to_number(row[0]);
    EXPECT_NEAR(t, times[f], 1e-12 * std::max(1.0, std::abs(times[f])));
    for (std::size_t k = 0; k < names.size(); ++k) {
      const Channel* c = find_channel(ref, names[k]);
      ASSERT_NE(c, nullptr);
      const double expected = c->value(t);
      EXPECT_NEAR(to_number(row[k + 1]), expected, float_tolerance(*c, expected))
          << names[k] << " at t = " << row[0];
    }
  }
}

std::vector<std::string> names_of(const Reference& r) {
  std::vector<std::string> names;
  for (const Channel& c : r.channels) names.push_back(c.name());
  return names;
}

std::vector<double> default_frames(const Reference& r) {
  std::vector<double> times;
  const std::size_t n = frame_count(0, r.scene.duration, r.scene.fps);
  for (std::size_t k = 0; k < n; ++k) times.push_back(static_cast<double>(k) / r.scene.fps);
  return times;
}

TEST(CliEval, CsvOfEverySampleMatchesTheLibraryAtEveryFrame) {
  for (const std::string& name : kSampleNames) {
    SCOPED_TRACE(name);
    const std::string path = kSamples + name + ".json";
    const Reference ref = load_reference(path);
    const CliRun r = run_cli({"eval", path});
    ASSERT_EQ(r.exit, 0) << r.err;
    EXPECT_TRUE(r.err.empty()) << r.err;
    expect_no_non_finite(r.out);
    expect_csv_matches(r.out, ref, names_of(ref), default_frames(ref));
  }
}

TEST(CliEval, JsonOfEverySampleMatchesTheLibraryAtEveryFrame) {
  for (const std::string& name : kSampleNames) {
    SCOPED_TRACE(name);
    const std::string path = kSamples + name + ".json";
    const Reference ref = load_reference(path);
    const CliRun r = run_cli({"eval", path, "--format", "json"});
    ASSERT_EQ(r.exit, 0) << r.err;
    expect_no_non_finite(r.out);
    const nlohmann::json j = nlohmann::json::parse(r.out);
    const std::vector<double> frames = default_frames(ref);
    const std::vector<double> times = j.at("times").get<std::vector<double>>();
    ASSERT_EQ(times.size(), frames.size());
    for (std::size_t f = 0; f < times.size(); ++f) EXPECT_NEAR(times[f], frames[f], 1e-12);
    ASSERT_EQ(j.at("channels").size(), ref.channels.size());
    for (std::size_t k = 0; k < ref.channels.size(); ++k) {
      const auto& entry = j.at("channels")[k];
      const Channel& c = ref.channels[k];
      EXPECT_EQ(entry.at("name").get<std::string>(), c.name());
      const std::vector<double> values = entry.at("values").get<std::vector<double>>();
      ASSERT_EQ(values.size(), times.size());
      for (std::size_t f = 0; f < times.size(); ++f) {
        const double expected = c.value(times[f]);
        EXPECT_NEAR(values[f], expected, float_tolerance(c, expected))
            << c.name() << " at t = " << times[f];
      }
    }
  }
}

TEST(CliEval, ValuesRoundTripTheSamplersFloats) {
  // Every printed value reads back to a float exactly (shortest round-trip form), so printing
  // it again as a float gives the same text.
  const CliRun r = run_cli({"eval", kSamples + "pendulum.json"});
  ASSERT_EQ(r.exit, 0) << r.err;
  const auto rows = parse_csv(r.out);
  for (std::size_t f = 1; f < rows.size(); ++f) {
    for (std::size_t k = 1; k < rows[f].size(); ++k) {
      const float v = std::stof(rows[f][k]);
      char again[64];
      std::snprintf(again, sizeof again, "%.9g", static_cast<double>(v));
      EXPECT_EQ(std::stof(again), v);
      EXPECT_LE(rows[f][k].size(), 16u) << rows[f][k] << " is longer than a float needs";
    }
  }
}

TEST(CliEval, TimesAreEvaluatedInTheGivenOrderIncludingOutsideTheKeys) {
  const std::string path = kSamples + "bouncing_ball.json";
  const Reference ref = load_reference(path);
  const std::vector<double> times = {2.5, -1, 0.45, 0.1, 1e3, 1.1175};
  const CliRun r = run_cli({"eval", path, "--times", "2.5,-1,0.45,0.1,1e3,1.1175"});
  ASSERT_EQ(r.exit, 0) << r.err;
  expect_csv_matches(r.out, ref, names_of(ref), times);
  // Far after the keys, cycle-offset keeps turning: -90 degrees per 0.6 s.
  const auto rows = parse_csv(r.out);
  EXPECT_NEAR(to_number(rows[5][4]), -90.0 * 1e3 / 0.6, 1e-2 * 1e3);
}

TEST(CliEval, ChannelsPicksAndOrdersColumns) {
  const std::string path = kSamples + "walk_cycle.json";
  const Reference ref = load_reference(path);
  const std::vector<std::string> names = {"foot_l.contact", "hips.translate_y"};
  const CliRun r = run_cli({"eval", path, "--channels", "foot_l.contact,hips.translate_y"});
  ASSERT_EQ(r.exit, 0) << r.err;
  expect_csv_matches(r.out, ref, names, default_frames(ref));

  const CliRun j = run_cli({"eval", path, "--channels", "thigh_l.rotate_x", "--format", "json"});
  ASSERT_EQ(j.exit, 0) << j.err;
  const nlohmann::json parsed = nlohmann::json::parse(j.out);
  ASSERT_EQ(parsed.at("channels").size(), 1u);
  EXPECT_EQ(parsed["channels"][0].at("name"), "thigh_l.rotate_x");
}

TEST(CliEval, UnknownChannelIsAUsageErrorThatNamesIt) {
  const CliRun r = run_cli({"eval", kSamples + "walk_cycle.json", "--channels", "hips.rotate_z,tail"});
  EXPECT_EQ(r.exit, 2);
  EXPECT_NE(r.err.find("'tail'"), std::string::npos) << r.err;
  EXPECT_TRUE(r.out.empty());
}

TEST(CliEval, StartEndAndFpsGiveTheFramesBothEndsIncluded) {
  const std::string path = kSamples + "pendulum.json";
  const Reference ref = load_reference(path);
  struct Case {
    std::vector<std::string> args;
    double start, end, fps;
  };
  const std::vector<Case> cases = {
      {{}, 0, 2, 30},
      {{"--fps", "10"}, 0, 2, 10},
      {{"--start", "0.5", "--end", "1.5", "--fps", "10"}, 0.5, 1.5, 10},
      {{"--end", "1.05", "--fps", "10"}, 0, 1.05, 10},  // 1.05 is not a frame: last is 1.0
      {{"--start", "-1", "--end", "-0.5", "--fps", "4"}, -1, -0.5, 4},
      {{"--start", "3", "--end", "3"}, 3, 3, 30},  // one frame
      {{"--fps", "24", "--end", "1"}, 0, 1, 24},
  };
  for (const Case& c : cases) {
    std::vector<std::string> args = {"eval", path};
    args.insert(args.end(), c.args.begin(), c.args.end());
    const CliRun r = run_cli(args);
    ASSERT_EQ(r.exit, 0) << r.err;
    std::vector<double> times;
    for (std::size_t k = 0; k < frame_count(c.start, c.end, c.fps); ++k) {
      times.push_back(c.start + static_cast<double>(k) / c.fps);
    }
    SCOPED_TRACE(::testing::PrintToString(c.args));
    expect_csv_matches(r.out, ref, names_of(ref), times);
  }
}

TEST(CliEval, BadRangesAndTimesAreUsageErrors) {
  const std::string path = kSamples + "pendulum.json";
  const std::vector<std::vector<std::string>> cases = {
      {"--fps", "0"},          {"--fps", "-30"},      {"--fps", "nan"},
      {"--start", "inf"},      {"--end", "1e999"},    {"--start", "2", "--end", "1"},
      {"--fps", "1e12"},       {"--times", "0,nan"},  {"--times", "0,x"},
      {"--times", "1", "--fps", "10"},                {"--format", "xml"},
  };
  for (const auto& extra : cases) {
    std::vector<std::string> args = {"eval", path};
    args.insert(args.end(), extra.begin(), extra.end());
    const CliRun r = run_cli(args);
    EXPECT_EQ(r.exit, 2) << ::testing::PrintToString(extra) << "\n" << r.out;
    EXPECT_FALSE(r.err.empty()) << ::testing::PrintToString(extra);
    EXPECT_TRUE(r.out.empty()) << ::testing::PrintToString(extra);
  }
}

TEST(CliEval, StandardInputGivesTheSameOutputAsTheFile) {
  const std::string path = kSamples + "walk_cycle.json";
  const CliRun from_file = run_cli({"eval", path, "--format", "json"});
  const CliRun from_stdin = run_cli_input({"eval", "-", "--format", "json"}, read_text(path));
  ASSERT_EQ(from_file.exit, 0) << from_file.err;
  ASSERT_EQ(from_stdin.exit, 0) << from_stdin.err;
  EXPECT_EQ(from_stdin.out, from_file.out);

  const CliRun bad = run_cli_input({"eval", "-"}, "{\"animcurve\": 1, \"duration\": 1}");
  EXPECT_EQ(bad.exit, 2);
  EXPECT_NE(bad.err.find("<stdin>"), std::string::npos) << bad.err;
}

TEST(CliEval, NamesAreQuotedInCsvAndEscapedInJson) {
  const std::string path = kData + "odd_names.json";
  const Reference ref = load_reference(path);
  const CliRun csv = run_cli({"eval", path});
  ASSERT_EQ(csv.exit, 0) << csv.err;
  expect_csv_matches(csv.out, ref, names_of(ref), default_frames(ref));
  const CliRun json = run_cli({"eval", path, "--format", "json"});
  ASSERT_EQ(json.exit, 0) << json.err;
  const nlohmann::json j = nlohmann::json::parse(json.out);
  for (std::size_t k = 0; k < ref.channels.size(); ++k) {
    EXPECT_EQ(j["channels"][k]["name"].get<std::string>(), ref.channels[k].name());
  }
}

TEST(CliEval, OutputFileHoldsExactlyWhatStandardOutputWould) {
  TempDir dir;
  const std::string path = kSamples + "curve_gallery.json";
  const CliRun to_stdout = run_cli({"eval", path});
  const CliRun to_file = run_cli({"eval", path, "-o", dir / "values.csv"});
  ASSERT_EQ(to_file.exit, 0) << to_file.err;
  EXPECT_TRUE(to_file.out.empty());
  EXPECT_EQ(read_text(dir / "values.csv"), to_stdout.out);
  EXPECT_EQ(dir.entries(), std::vector<std::string>{"values.csv"});  // no temporary left
}

}  // namespace
}  // namespace animcurve::cli_test
