// `animcurve eval` end to end: CSV and JSON on every sample, checked value by value against
// Channel::value of the same file loaded through the library (bit for bit), and with --runtime
// against the float Sampler (bit for bit); frames, --times, --channels, standard input, output
// files.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include <animcurve/channels/sampler.hpp>

#include "shortest_text.hpp"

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

// A printed number read back exactly: the whole text must be the number.
double read_double(const std::string& text) {
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  EXPECT_TRUE(!text.empty() && *end == '\0') << "not a number: '" << text << "'";
  return v;
}
float read_float(const std::string& text) {
  char* end = nullptr;
  const float v = std::strtof(text.c_str(), &end);
  EXPECT_TRUE(!text.empty() && *end == '\0') << "not a number: '" << text << "'";
  return v;
}

// True when the text is the shortest that reads back to x (fewest characters, as
// std::to_chars writes it).
template <typename T>
bool is_shortest(const std::string& text, T x) {
  return text == test::shortest_text(x);
}

enum class Values { exact, runtime };

// The float Sampler's values of the named channels at `times`, row-major, sampled in order.
std::vector<float> sampler_values(const Reference& ref, const std::vector<std::string>& names,
                                  const std::vector<double>& times) {
  std::vector<std::uint32_t> subset;
  for (const std::string& name : names) {
    const Channel* c = find_channel(ref, name);
    EXPECT_NE(c, nullptr) << name;
    if (c) subset.push_back(static_cast<std::uint32_t>(c - ref.channels.data()));
  }
  const Sampler sampler = SamplerBuilder::build(ref.channels);
  SamplerCursor cursor = sampler.make_cursor();
  std::vector<float> values(times.size() * subset.size());
  for (std::size_t f = 0; f < times.size(); ++f) {
    sampler.sample(times[f], cursor, subset,
                   std::span<float>(values.data() + f * subset.size(), subset.size()));
  }
  return values;
}

// Checks one printed value: by default exactly the channel's double value in its shortest
// text; with --runtime exactly the Sampler's float in its shortest text.
void expect_value(const std::string& text, Values mode, const Channel& c, double t, float runtime) {
  if (mode == Values::exact) {
    const double expected = c.value(t);
    EXPECT_EQ(read_double(text), expected) << c.name() << " at t = " << t;
    EXPECT_TRUE(is_shortest(text, expected)) << text << " is longer than the double needs";
  } else {
    EXPECT_EQ(read_float(text), runtime) << c.name() << " at t = " << t;
    EXPECT_TRUE(is_shortest(text, runtime)) << text << " is longer than the float needs";
  }
}

// Checks a CSV table: header "time,<names>", then per row the time (exactly, shortest) and the
// values of the named channels.
void expect_csv_matches(const std::string& csv, const Reference& ref,
                        const std::vector<std::string>& names, const std::vector<double>& times,
                        Values mode = Values::exact) {
  const auto rows = parse_csv(csv);
  ASSERT_EQ(rows.size(), times.size() + 1);
  ASSERT_EQ(rows[0].size(), names.size() + 1);
  EXPECT_EQ(rows[0][0], "time");
  for (std::size_t k = 0; k < names.size(); ++k) EXPECT_EQ(rows[0][k + 1], names[k]);
  const std::vector<float> runtime =
      mode == Values::runtime ? sampler_values(ref, names, times) : std::vector<float>();
  for (std::size_t f = 0; f < times.size(); ++f) {
    const auto& row = rows[f + 1];
    ASSERT_EQ(row.size(), names.size() + 1) << "row " << f;
    EXPECT_EQ(read_double(row[0]), times[f]) << "row " << f;
    EXPECT_TRUE(is_shortest(row[0], times[f])) << row[0];
    for (std::size_t k = 0; k < names.size(); ++k) {
      const Channel* c = find_channel(ref, names[k]);
      ASSERT_NE(c, nullptr);
      expect_value(row[k + 1], mode, *c, times[f],
                   mode == Values::runtime ? runtime[f * names.size() + k] : 0.0f);
    }
  }
}

// The numbers of the first JSON array after `after`, as printed (eval's arrays hold numbers
// only).
std::vector<std::string> json_numbers(const std::string& text, std::size_t after) {
  std::vector<std::string> out;
  std::size_t at = text.find('[', after);
  if (at == std::string::npos) return out;
  ++at;
  const std::size_t end = text.find(']', at);
  while (at < end) {
    std::size_t comma = text.find(',', at);
    if (comma == std::string::npos || comma > end) comma = end;
    std::string item = text.substr(at, comma - at);
    item.erase(0, item.find_first_not_of(' '));
    item.erase(item.find_last_not_of(' ') + 1);
    out.push_back(item);
    at = comma + 1;
  }
  return out;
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

// Checks eval's JSON: valid JSON with the frames' times and, per channel, its values printed as
// expect_value requires.
void expect_json_matches(const std::string& text, const Reference& ref,
                         const std::vector<double>& frames, Values mode) {
  expect_no_non_finite(text);
  const nlohmann::json j = nlohmann::json::parse(text);
  const std::vector<std::string> times = json_numbers(text, text.find("\"times\""));
  ASSERT_EQ(times.size(), frames.size());
  ASSERT_EQ(j.at("times").size(), frames.size());
  for (std::size_t f = 0; f < times.size(); ++f) {
    EXPECT_EQ(read_double(times[f]), frames[f]);
    EXPECT_EQ(j["times"][f].get<double>(), frames[f]);
  }
  ASSERT_EQ(j.at("channels").size(), ref.channels.size());
  const std::vector<float> runtime =
      mode == Values::runtime ? sampler_values(ref, names_of(ref), frames) : std::vector<float>();
  std::size_t from = text.find("\"channels\"");
  for (std::size_t k = 0; k < ref.channels.size(); ++k) {
    const auto& entry = j.at("channels")[k];
    const Channel& c = ref.channels[k];
    EXPECT_EQ(entry.at("name").get<std::string>(), c.name());
    from = text.find("\"values\"", from + 1);
    ASSERT_NE(from, std::string::npos);
    const std::vector<std::string> values = json_numbers(text, from);
    ASSERT_EQ(values.size(), frames.size());
    ASSERT_EQ(entry.at("values").size(), frames.size());
    for (std::size_t f = 0; f < frames.size(); ++f) {
      expect_value(values[f], mode, c, frames[f],
                   mode == Values::runtime ? runtime[f * ref.channels.size() + k] : 0.0f);
      // A JSON reader gets the same number.
      EXPECT_EQ(entry["values"][f].get<double>(), read_double(values[f]));
    }
  }
}

TEST(CliEval, JsonOfEverySampleMatchesTheLibraryAtEveryFrame) {
  for (const std::string& name : kSampleNames) {
    SCOPED_TRACE(name);
    const std::string path = kSamples + name + ".json";
    const Reference ref = load_reference(path);
    const CliRun r = run_cli({"eval", path, "--format", "json"});
    ASSERT_EQ(r.exit, 0) << r.err;
    expect_json_matches(r.out, ref, default_frames(ref), Values::exact);
  }
}

TEST(CliEval, RuntimePrintsTheSamplersFloatsForEverySample) {
  for (const std::string& name : kSampleNames) {
    SCOPED_TRACE(name);
    const std::string path = kSamples + name + ".json";
    const Reference ref = load_reference(path);
    const CliRun csv = run_cli({"eval", path, "--runtime"});
    ASSERT_EQ(csv.exit, 0) << csv.err;
    EXPECT_TRUE(csv.err.empty()) << csv.err;
    expect_no_non_finite(csv.out);
    expect_csv_matches(csv.out, ref, names_of(ref), default_frames(ref), Values::runtime);
    const CliRun json = run_cli({"eval", path, "--runtime", "--format", "json"});
    ASSERT_EQ(json.exit, 0) << json.err;
    expect_json_matches(json.out, ref, default_frames(ref), Values::runtime);
  }
}

TEST(CliEval, AKeyPrintsAsItsValueByDefaultAndAsTheSamplersFloatWithRuntime) {
  // walk_cycle.json keys thigh_l.rotate_x at [0, 25].
  const std::string path = kSamples + "walk_cycle.json";
  const std::vector<std::string> args = {"eval", path,         "--times",
                                         "0",    "--channels", "thigh_l.rotate_x"};
  const CliRun exact = run_cli(args);
  ASSERT_EQ(exact.exit, 0) << exact.err;
  EXPECT_EQ(exact.out, "time,thigh_l.rotate_x\n0,25\n");

  std::vector<std::string> runtime_args = args;
  runtime_args.push_back("--runtime");
  const CliRun runtime = run_cli(runtime_args);
  ASSERT_EQ(runtime.exit, 0) << runtime.err;
  const Reference ref = load_reference(path);
  const float expected = sampler_values(ref, {"thigh_l.rotate_x"}, {0.0})[0];
  const auto rows = parse_csv(runtime.out);
  ASSERT_EQ(rows.size(), 2u);
  ASSERT_EQ(rows[1].size(), 2u);
  EXPECT_EQ(rows[1][0], "0");
  EXPECT_EQ(read_float(rows[1][1]), expected);
  EXPECT_NEAR(read_float(rows[1][1]), 25.0, 1e-3);
}

TEST(CliEval, HelpSaysWhichValuesArePrinted) {
  const CliRun r = run_cli({"eval", "--help"});
  ASSERT_EQ(r.exit, 0) << r.err;
  EXPECT_NE(r.out.find("exact double"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("--runtime"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("float runtime Sampler"), std::string::npos) << r.out;
}

TEST(CliEval, PendulumFramesAreTheChannelsExactValues) {
  // The first frame is at the keys (pendulum.json: rod.rotate_z and its hermite copy at
  // [0, 30], bob.lift at [0, 0.134]); the others carry every digit a double needs.
  const std::string path = kSamples + "pendulum.json";
  const Reference ref = load_reference(path);
  const CliRun r = run_cli({"eval", path, "--end", "0.1", "--fps", "20"});
  ASSERT_EQ(r.exit, 0) << r.err;
  expect_csv_matches(r.out, ref, names_of(ref), {0.0, 0.05, 0.1});
  const auto rows = parse_csv(r.out);
  ASSERT_EQ(rows.size(), 4u);
  EXPECT_EQ(rows[1], (std::vector<std::string>{"0", "30", "30", "0.134"}));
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
  const CliRun r =
      run_cli({"eval", kSamples + "walk_cycle.json", "--channels", "hips.rotate_z,tail"});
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
      {"--fps", "0"},      {"--fps", "-30"},
      {"--fps", "nan"},    {"--start", "inf"},
      {"--end", "1e999"},  {"--start", "2", "--end", "1"},
      {"--fps", "1e12"},   {"--times", "0,nan"},
      {"--times", "0,x"},  {"--times", "1", "--fps", "10"},
      {"--format", "xml"},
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

// --times is a list of numbers: an empty list, an empty item or one that is not a number is
// refused with a message that names it, never evaluated as t = 0 or silently dropped.
TEST(CliEval, TimesMustBeAListOfNumbers) {
  const std::string path = kSamples + "pendulum.json";
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"", "animcurve: error: --times '': no times given (--times T1,T2,...)\n"},
      {" ", "animcurve: error: --times ' ': no times given (--times T1,T2,...)\n"},
      {"1,,2", "animcurve: error: --times '1,,2': time 2 is empty\n"},
      {",1", "animcurve: error: --times ',1': time 1 is empty\n"},
      {"1,", "animcurve: error: --times '1,': time 2 is empty\n"},
      {"abc", "animcurve: error: --times 'abc': 'abc' is not a number\n"},
      {"0.5,1x", "animcurve: error: --times '0.5,1x': '1x' is not a number\n"},
      {"1;2", "animcurve: error: --times '1;2': '1;2' is not a number\n"},
      {"0,inf", "animcurve: error: --times '0,inf': 'inf' is not a finite number\n"},
  };
  for (const auto& [times, message] : cases) {
    SCOPED_TRACE(times);
    const CliRun r = run_cli({"eval", path, "--times", times});
    EXPECT_EQ(r.exit, 2);
    EXPECT_EQ(r.err, message);
    EXPECT_EQ(r.out, "");
  }
}

TEST(CliEval, TimesMayHaveSpacesASignAndBeRepeated) {
  const std::string path = kSamples + "pendulum.json";
  const Reference ref = load_reference(path);
  const CliRun spaced = run_cli({"eval", path, "--times", " 0.5, +1 ,-0.25"});
  ASSERT_EQ(spaced.exit, 0) << spaced.err;
  expect_csv_matches(spaced.out, ref, names_of(ref), {0.5, 1.0, -0.25});
  const CliRun repeated = run_cli({"eval", path, "--times", "0.5", "--times", "1,2"});
  ASSERT_EQ(repeated.exit, 0) << repeated.err;
  expect_csv_matches(repeated.out, ref, names_of(ref), {0.5, 1.0, 2.0});
}

// The frame count in the message is the number of frames k/fps, k = 0, 1, ..., that lie in
// [start, end]: floor((end − start)·fps) + 1.
TEST(CliEval, TheFrameLimitMessageGivesTheExactFrameCount) {
  const std::string path = kSamples + "pendulum.json";
  const std::vector<std::pair<std::vector<std::string>, std::string>> cases = {
      // 2 s at 1e9 fps: k = 0 ... 2e9.
      {{"--fps", "1e9", "--end", "2"}, "is 2000000001 frames; at most 10000000 "},
      // Half a frame more: still the same frames.
      {{"--fps", "1e9", "--end", "2.0000000005"}, "is 2000000001 frames; at most 10000000 "},
      // One frame over the limit.
      {{"--fps", "1e7", "--end", "1"}, "is 10000001 frames; at most 10000000 "},
      // 0.5 s from --start 1.5 at 3e7 fps: k = 0 ... 1.5e7.
      {{"--fps", "3e7", "--start", "1.5", "--end", "2"}, "is 15000001 frames; at most 10000000 "},
  };
  for (const auto& [extra, count] : cases) {
    SCOPED_TRACE(::testing::PrintToString(extra));
    std::vector<std::string> args = {"eval", path};
    args.insert(args.end(), extra.begin(), extra.end());
    const CliRun r = run_cli(args);
    EXPECT_EQ(r.exit, 2);
    EXPECT_EQ(r.err.rfind("animcurve: error: --start ", 0), 0u) << r.err;
    EXPECT_NE(r.err.find(count), std::string::npos) << r.err;
    EXPECT_EQ(r.out, "");
  }
}

// A long range gains no frame past its end: at 30 fps, --end 166666.66653 lies 0.0041 frames
// before frame 5,000,000 (at 166666.666…), more than the thousandth of a frame that the rounding
// tolerance allows, though within 1e-9 of the span. The frames are k = 0 … 4,999,999.
TEST(CliEval, ALongRangeGainsNoFramePastItsEnd) {
  const double end = 166666.66653, fps = 30;
  ASSERT_GT(5e6 / fps - end, 1e-3 / fps);                // frame 5,000,000 is past the tolerance
  ASSERT_LT(5e6 / fps - end, 1e-9 * (end * fps) / fps);  // but within 1e-9 of the span
  const std::string path = kSamples + "pendulum.json";
  TempDir dir;
  const CliRun r = run_cli({"eval", path, "--fps", "30", "--end", "166666.66653", "--channels",
                            "bob.lift", "-o", dir / "frames.csv"});
  ASSERT_EQ(r.exit, 0) << r.err;
  const std::string csv = read_text(dir / "frames.csv");
  // A header and one row per frame.
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 5'000'001);
  const std::size_t last_row = csv.rfind('\n', csv.size() - 2) + 1;
  const std::string last_time = csv.substr(last_row, csv.find(',', last_row) - last_row);
  EXPECT_EQ(read_double(last_time), 4'999'999 / fps);
  EXPECT_LE(read_double(last_time), end);
}

// The same rule where the count is refused: three times that range is 15,000,000 frames (not
// 15,000,001), as Python's Scene.frames says too (python/tests/test_scene.py).
TEST(CliEval, TheFrameLimitCountsNoFramePastTheEnd) {
  const CliRun r =
      run_cli({"eval", kSamples + "pendulum.json", "--fps", "30", "--end", "499999.99959"});
  EXPECT_EQ(r.exit, 2);
  EXPECT_NE(r.err.find("is 15000000 frames; at most 10000000 "), std::string::npos) << r.err;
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

namespace animcurve {
namespace {

using namespace cli_test;

// Keys 1 s apart at t = 1e15, where double resolves time to 0.125 s: the float runtime cannot
// meet its bound there (fit_error reports it), so --runtime says so on stderr, still printing
// its values, while the exact path gives the exact 0.75 (1e15 + 0.75 is a double).
TEST(CliEval, RuntimeBeyondItsBoundWarnsAndTheExactValueStaysExact) {
  TempDir dir;
  write_text(dir / "far.json", R"({"animcurve": 1, "duration": 1, "channels": [
    {"name": "ramp", "curve": "linear", "points": [[1e15, 0], [1000000000000001, 1]]}]})");
  const CliRun exact = run_cli({"eval", dir / "far.json", "--times=1000000000000000.75"});
  EXPECT_EQ(exact.exit, 0) << exact.err;
  EXPECT_EQ(exact.out, "time,ramp\n1000000000000000.8,0.75\n");
  EXPECT_EQ(exact.err, "");
  const CliRun runtime =
      run_cli({"eval", dir / "far.json", "--times=1000000000000000.75", "--runtime"});
  EXPECT_EQ(runtime.exit, 0) << runtime.err;
  EXPECT_EQ(runtime.err.rfind("animcurve: warning: --runtime: the float runtime misses the "
                              "exact values by up to ",
                              0),
            0u)
      << runtime.err;
  // Inside the domain there is no warning.
  const CliRun near =
      run_cli({"eval", std::string(ANIMCURVE_SOURCE_DIR) + "/samples/walk_cycle.json", "--runtime",
               "--fps", "10"});
  EXPECT_EQ(near.exit, 0);
  EXPECT_EQ(near.err, "");
}

}  // namespace
}  // namespace animcurve
