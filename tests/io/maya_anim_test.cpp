// Maya .anim files: the reader against curves computed here from the file's own numbers by
// Maya's conventions (a fixed tangent of angle a and weight w is the handle w·(cos a, sin a) in
// seconds and internal units on a weighted curve; an unweighted curve is the Hermite segment of
// the slopes tan a), the mapping of every tangent, infinity and unit name, the bad-input corpus
// tests/data/bad-anim/, and the round trip export_maya_anim → load_scene_file of every sample.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include <animcurve/channels/frames.hpp>
#include <animcurve/io/maya_anim.hpp>
#include <animcurve/io/scene.hpp>

namespace animcurve {
namespace {

constexpr double kPi = std::numbers::pi;
const std::string kSource = ANIMCURVE_SOURCE_DIR;

std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// A file in a fresh temporary directory, removed with it.
class TempFile {
 public:
  TempFile(const std::string& name, const std::string& text) {
    std::string pattern = (std::filesystem::temp_directory_path() / "animcurve-anim-XXXXXX");
    std::vector<char> buffer(pattern.begin(), pattern.end());
    buffer.push_back('\0');
    if (::mkdtemp(buffer.data()) == nullptr) ADD_FAILURE() << "mkdtemp failed";
    dir_ = buffer.data();
    path_ = (dir_ / name).string();
    std::ofstream(path_, std::ios::binary) << text;
  }
  ~TempFile() {
    std::error_code ec;
    std::filesystem::remove_all(dir_, ec);
  }
  const std::string& path() const { return path_; }

 private:
  std::filesystem::path dir_;
  std::string path_;
};

LoadedChannels load_text(const std::string& text) {
  TempFile file("curves.anim", text);
  return load_channels(file.path());
}

std::string header(const std::string& time_unit, const std::string& linear,
                   const std::string& angular) {
  return "animVersion 1.1;\nmayaVersion 2018;\ntimeUnit " + time_unit + ";\nlinearUnit " + linear +
         ";\nangularUnit " + angular + ";\nstartTime 0;\nendTime 24;\n";
}

std::string curve(const std::string& node_attribute, const std::string& data,
                  const std::string& keys) {
  const std::size_t dot = node_attribute.find('.');
  const std::string node = node_attribute.substr(0, dot),
                    attribute = node_attribute.substr(dot + 1);
  return "anim " + attribute + " " + attribute + " " + node + " 0 0 0;\nanimData {\n" + data +
         "  keys {\n" + keys + "  }\n}\n";
}

// The θ of a cubic Bézier in (t, θ) at time t, by bisection of its monotonic t(u).
double bezier_at(const double (&x)[4], const double (&y)[4], double t) {
  const auto at = [](const double(&p)[4], double u) {
    const double v = 1 - u;
    return v * v * v * p[0] + 3 * v * v * u * p[1] + 3 * v * u * u * p[2] + u * u * u * p[3];
  };
  double lo = 0, hi = 1;
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    (at(x, mid) < t ? lo : hi) = mid;
  }
  return at(y, 0.5 * (lo + hi));
}

double hermite_at(double t0, double t1, double v0, double v1, double s0, double s1, double t) {
  const double h = t1 - t0, s = (t - t0) / h;
  return (2 * s * s * s - 3 * s * s + 1) * v0 + (s * s * s - 2 * s * s + s) * h * s0 +
         (-2 * s * s * s + 3 * s * s) * v1 + (s * s * s - s * s) * h * s1;
}

TEST(MayaAnim, WeightedFixedTangentsAreTheBezierOfAngleAndWeight) {
  // Film (24 fps), values in metres: keys (frame 6, 0.5 m) and (frame 30, 2 m); out tangent
  // 20° weight 0.4, in tangent -35° weight 0.3. Maya's handle w(cos a, sin a) is in seconds and
  // centimetres (the internal unit), so in metres its height is w sin a / 100.
  const std::string text =
      header("film", "m", "deg") +
      curve("box.translateY", "  input time;\n  output linear;\n  weighted 1;\n",
            "    6 0.5 fixed fixed 1 0 0 0 1 20 0.4;\n    30 2 fixed fixed 1 0 0 -35 0.3 0 1;\n");
  const LoadedChannels loaded = load_text(text);
  ASSERT_TRUE(loaded.ok()) << loaded.errors.front().format();
  const Channel& c = loaded.channels.at(0);
  EXPECT_EQ(c.name(), "box.translateY");
  const double a0 = 20 * kPi / 180, a1 = -35 * kPi / 180;
  const double x[4] = {6.0 / 24, 6.0 / 24 + 0.4 * std::cos(a0), 30.0 / 24 - 0.3 * std::cos(a1),
                       30.0 / 24};
  const double y[4] = {0.5, 0.5 + 0.4 * std::sin(a0) / 100, 2 - 0.3 * std::sin(a1) / 100, 2};
  for (int k = 0; k <= 48; ++k) {
    const double t = x[0] + (x[3] - x[0]) * k / 48;
    EXPECT_NEAR(c.value(t), bezier_at(x, y, t), 1e-12 * 2) << "t = " << t;
  }
  EXPECT_EQ(loaded.scene->fps, 24);
  EXPECT_DOUBLE_EQ(loaded.scene->duration, 1.0);  // endTime 24 at film
}

TEST(MayaAnim, UnweightedFixedTangentsAreTheHermiteOfTheSlopes) {
  // NTSC (30 fps), an angular curve in degrees: the slope in degrees per second is tan a of the
  // internal (radian) slope, times 180/π. The weights are ignored.
  const std::string text =
      header("ntsc", "cm", "deg") +
      curve("arm.rotateZ", "  input time;\n  output angular;\n  weighted 0;\n",
            "    0 10 fixed fixed 1 0 0 0 7 40 9;\n    15 -20 fixed fixed 1 0 0 -60 0.1 0 1;\n");
  const LoadedChannels loaded = load_text(text);
  ASSERT_TRUE(loaded.ok()) << loaded.errors.front().format();
  const Channel& c = loaded.channels.at(0);
  const double s0 = std::tan(40 * kPi / 180) * 180 / kPi,
               s1 = std::tan(-60 * kPi / 180) * 180 / kPi;
  for (int k = 0; k <= 30; ++k) {
    const double t = 0.5 * k / 30;
    EXPECT_NEAR(c.value(t), hermite_at(0, 0.5, 10, -20, s0, s1, t), 1e-12 * 31) << "t = " << t;
  }
  EXPECT_EQ(channel_unit(*loaded.scene, "arm.rotateZ"), "degrees");
}

TEST(MayaAnim, StepStepnextLinearAndFlatAreExact) {
  const std::string text =
      header("pal", "cm", "deg") +
      curve("n.a", "  output unitless;\n",
            "    0 1 flat step 0 0 0;\n    10 4 step stepnext 0 0 0;\n    20 -2 linear linear 0 "
            "0 0;\n    30 6 linear flat 0 0 0;\n    40 6 flat flat 0 0 0;\n");
  const LoadedChannels loaded = load_text(text);
  ASSERT_TRUE(loaded.ok()) << loaded.errors.front().format();
  const Channel& c = loaded.channels.at(0);
  // pal: 25 fps, so the keys are at 0, 0.4, 0.8, 1.2 and 1.6 s.
  EXPECT_EQ(c.value(0.2), 1);           // step holds the value
  EXPECT_EQ(c.value(0.4), 4);           // stepnext: the key's own value at its time
  EXPECT_EQ(c.value(0.5), -2);          // and the next key's right after it
  EXPECT_NEAR(c.value(1.0), 2, 1e-12);  // the straight line from -2 to 6
  // linear into flat: the in side is flat (slope 0 at 1.6 s), the out side of 1.2 s linear.
  const Evaluation e = c.evaluate(1.6);
  EXPECT_EQ(e.value, 6);
  EXPECT_NEAR(c.evaluate_left(1.6).slope, 0, 1e-12);
}

TEST(MayaAnim, EveryInfinityMapsToItsExtrapolation) {
  const std::pair<std::string, Extrapolation> modes[] = {
      {"constant", Extrapolation::hold},
      {"linear", Extrapolation::linear},
      {"cycle", Extrapolation::cycle},
      {"cycleRelative", Extrapolation::cycle_offset},
      {"oscillate", Extrapolation::oscillate}};
  for (const auto& [pre, pre_mode] : modes) {
    for (const auto& [post, post_mode] : modes) {
      const std::string text =
          header("film", "cm", "deg") +
          curve("n.a", "  preInfinity " + pre + ";\n  postInfinity " + post + ";\n",
                "    0 0 linear linear 0 0 0;\n    24 3 linear linear 0 0 0;\n");
      const LoadedChannels loaded = load_text(text);
      ASSERT_TRUE(loaded.ok()) << loaded.errors.front().format();
      EXPECT_EQ(loaded.scene->channels[0].pre, pre_mode) << pre;
      EXPECT_EQ(loaded.scene->channels[0].post, post_mode) << post;
      // cycleRelative after the last key: one cycle on adds the rise 3.
      if (post == "cycleRelative") {
        EXPECT_NEAR(loaded.channels[0].value(1.5), 4.5, 1e-12);
      }
    }
  }
}

TEST(MayaAnim, TimeUnitsOfTheSpecificationAndNNfps) {
  const std::pair<std::string, double> units[] = {
      {"game", 15},      {"film", 24}, {"pal", 25},        {"ntsc", 30},
      {"show", 48},      {"palf", 50}, {"ntscf", 60},      {"hour", 1.0 / 3600},
      {"min", 1.0 / 60}, {"sec", 1},   {"millisec", 1000}, {"23.976fps", 23.976},
      {"120fps", 120}};
  for (const auto& [name, fps] : units) {
    const std::string text =
        header(name, "cm", "deg") +
        curve("n.a", "", "    0 0 linear linear 0 0 0;\n    12 1 linear linear 0 0 0;\n");
    const LoadedChannels loaded = load_text(text);
    ASSERT_TRUE(loaded.ok()) << name << ": " << loaded.errors.front().format();
    EXPECT_DOUBLE_EQ(loaded.scene->fps, fps) << name;
    EXPECT_DOUBLE_EQ(loaded.channels[0].end(), 12 / fps) << name;
    EXPECT_DOUBLE_EQ(loaded.scene->duration, 24 / fps) << name;
  }
}

TEST(MayaAnim, TangentTypesMapToTheKeyFormRulesAndApproximationsAreNoted) {
  const std::string text =
      header("film", "cm", "deg") +
      curve("n.a", "",
            "    0 0 spline auto 0 0 0;\n    10 5 clamped plateau 0 0 0;\n    20 2 slow fast 0 0 "
            "0;\n    30 9 auto spline 0 0 0;\n");
  TempFile file("curves.anim", text);
  const SceneLoad load = load_scene_file(file.path());
  ASSERT_TRUE(load.ok()) << load.errors.front().format();
  const std::vector<Key>& keys = load.scene->channels[0].keys;
  EXPECT_EQ(keys[0].in.rule, TangentRule::spline);
  EXPECT_EQ(keys[0].out.rule, TangentRule::auto_ease);  // Maya's auto is AnimX's auto-ease
  EXPECT_EQ(keys[1].in.rule, TangentRule::spline);      // clamped: approximated
  EXPECT_EQ(keys[1].out.rule, TangentRule::auto_ease);  // plateau: approximated
  EXPECT_EQ(keys[2].in.rule, TangentRule::spline);      // slow, fast: approximated
  EXPECT_EQ(keys[3].out.rule, TangentRule::spline);
  ASSERT_EQ(load.notes.size(), 4u);  // clamped, fast, plateau, slow: one note each
  for (const std::string& note : load.notes) {
    EXPECT_EQ(note.rfind(file.path() + ":", 0), 0u) << note;
    EXPECT_NE(note.find("approximated"), std::string::npos) << note;
  }
}

TEST(MayaAnim, EveryFileOfTheBadCorpusIsRefusedWithItsLocatedMessage) {
  const std::string dir = kSource + "/tests/data/bad-anim/";
  const nlohmann::json manifest = nlohmann::json::parse(read_file(dir + "expected.json"));
  EXPECT_GE(manifest.size(), 20u);
  for (const auto& [name, entry] : manifest.items()) {
    SCOPED_TRACE(name);
    const SceneLoad load = load_scene_file(dir + name);
    ASSERT_FALSE(load.ok());
    ASSERT_EQ(load.errors.size(), 1u);
    const SceneError& e = load.errors[0];
    const std::string where = entry.at("where").get<std::string>();
    EXPECT_EQ(std::to_string(e.line) + ":" + std::to_string(e.column), where) << e.format();
    EXPECT_NE(e.message.find(entry.at("message").get<std::string>()), std::string::npos)
        << e.format();
    EXPECT_EQ(to_string(e.kind), entry.at("kind").get<std::string>()) << e.format();
  }
  // Every committed file is listed.
  for (const auto& f : std::filesystem::directory_iterator(dir)) {
    const std::string name = f.path().filename().string();
    if (f.path().extension() == ".anim") {
      EXPECT_TRUE(manifest.contains(name)) << name;
    }
  }
}

TEST(MayaAnim, TheLoadLimitsApplyToCurvesAndKeys) {
  const std::string text = header("film", "cm", "deg") +
                           curve("n.a", "",
                                 "    0 0 linear linear 0 0 0;\n    1 1 linear linear 0 0 0;\n    "
                                 "2 0 flat flat 0 0 0;\n") +
                           curve("n.b", "", "    0 0 linear linear 0 0 0;\n");
  TempFile file("limits.anim", text);
  LoadLimits keys;
  keys.max_points = 2;
  const SceneLoad a = load_scene_file(file.path(), keys);
  ASSERT_EQ(a.errors.size(), 1u);
  EXPECT_EQ(a.errors[0].kind, ErrorKind::limit);
  EXPECT_EQ(a.errors[0].line, 13u);  // the third key of n.a (7 header lines, anim, animData, keys)
  LoadLimits curves;
  curves.max_channels = 1;
  const SceneLoad b = load_scene_file(file.path(), curves);
  ASSERT_EQ(b.errors.size(), 1u);
  EXPECT_EQ(b.errors[0].kind, ErrorKind::limit);
  EXPECT_EQ(b.errors[0].line, 16u);  // the anim line of n.b
  EXPECT_TRUE(load_scene_file(file.path()).ok());
}

// A fuzz finding: a name the reader accepts ('#' inside a word) was refused by the writer.
TEST(MayaAnim, RegressionAHashInsideANameIsWrittenAndOneAtItsStartSkipped) {
  const std::string scene_text = R"({"animcurve": 1, "duration": 1, "channels": [
    {"name": "n.a#b", "curve": "linear", "points": [[0, 0], [1, 1]]},
    {"name": "n.#c", "curve": "linear", "points": [[0, 0], [1, 1]]}]})";
  TempFile file("s.json", scene_text);
  const LoadedChannels loaded = load_channels(file.path());
  ASSERT_TRUE(loaded.ok());
  const MayaAnimExport written = export_maya_anim(*loaded.scene, loaded.channels);
  ASSERT_TRUE(written.ok());
  ASSERT_EQ(written.channels.size(), 1u);
  ASSERT_EQ(written.skipped.size(), 1u);
  EXPECT_EQ(written.skipped[0].rfind("n.#c", 0), 0u);
  const LoadedChannels back = load_text(written.text);
  ASSERT_TRUE(back.ok()) << back.errors.front().format();
  EXPECT_EQ(back.channels[0].name(), "n.a#b");
}

// The value range of a channel over its keys, for relative comparisons.
double range_of(const Channel& c) {
  double lo = INFINITY, hi = -INFINITY;
  for (const Knot& k : c.knots()) {
    lo = std::min({lo, k.value, k.value_in});
    hi = std::max({hi, k.value, k.value_in});
  }
  return hi > lo ? hi - lo : 0.0;
}

TEST(MayaAnim, EverySampleRoundTripsAtEveryFrame) {
  std::size_t exact = 0, baked = 0;
  for (const auto& entry : std::filesystem::directory_iterator(kSource + "/samples")) {
    if (entry.path().extension() != ".json") continue;
    SCOPED_TRACE(entry.path().string());
    const LoadedChannels original = load_channels(entry.path().string());
    ASSERT_TRUE(original.ok());
    MayaAnimExportOptions options;
    options.tolerance = 1e-6;
    const MayaAnimExport written = export_maya_anim(*original.scene, original.channels, options);
    ASSERT_TRUE(written.ok()) << written.errors.front().message;
    const LoadedChannels back = load_text(written.text);
    ASSERT_TRUE(back.ok()) << back.errors.front().format() << "\n" << written.text;
    EXPECT_EQ(back.scene->fps, original.scene->fps);
    EXPECT_NEAR(back.scene->duration, original.scene->duration, 1e-12 * original.scene->duration);
    ASSERT_EQ(back.channels.size(), written.channels.size());
    for (std::size_t i = 0; i < written.channels.size(); ++i) {
      const MayaAnimChannelReport& r = written.channels[i];
      SCOPED_TRACE(r.name);
      const Channel& read = back.channels[i];
      EXPECT_EQ(read.name(), r.curve);
      const Channel& exact_channel = original.channels[*original.index_of(r.name)];
      if (!r.dual_values.empty()) continue;  // reported: .anim has no dual values
      // Every frame of three lengths around the scene: the infinities are written too.
      const double length = original.scene->duration;
      const double bound = (r.exact ? 1e-12 : options.tolerance) * (1 + range_of(exact_channel)) +
                           (r.exact ? 0.0 : 1e-12);
      for (double t : frame_times(-length, 2 * length, original.scene->fps)) {
        ASSERT_NEAR(read.value(t), exact_channel.value(t), bound) << "t = " << t;
      }
      (r.exact ? exact : baked) += 1;
    }
  }
  EXPECT_GT(exact, 30u);
  EXPECT_GT(baked, 0u);  // dcc_curves.json's easing
}

TEST(MayaAnim, ExportWritesTheHandlesAsAngleAndWeight) {
  // One bezier curve: keys (0, 0) and (2, 4) with handles (0.5, 1) and (1.5, 5); at 10 fps.
  const std::string scene_text = R"({"animcurve": 1, "duration": 2, "fps": 10, "channels": [
    {"name": "a.b", "curve": "bezier", "points": [[0, 0], [0.5, 1], [1.5, 5], [2, 4]]}]})";
  TempFile file("s.json", scene_text);
  const LoadedChannels loaded = load_channels(file.path());
  ASSERT_TRUE(loaded.ok());
  const MayaAnimExport written = export_maya_anim(*loaded.scene, loaded.channels);
  ASSERT_TRUE(written.ok());
  // The key lines: "0 0 fixed fixed 0 0 0 INANGLE INWEIGHT OUTANGLE OUTWEIGHT;".
  std::istringstream lines(written.text);
  std::vector<std::vector<double>> numbers;
  for (std::string line; std::getline(lines, line);) {
    if (line.find("fixed fixed") == std::string::npos) continue;
    std::istringstream fields(line.substr(0, line.find(';')));
    std::vector<double> row;
    std::string word;
    while (fields >> word) {
      if (word != "fixed") row.push_back(std::stod(word));
    }
    numbers.push_back(row);
  }
  ASSERT_EQ(numbers.size(), 2u);
  EXPECT_EQ(numbers[0][0], 0);
  EXPECT_EQ(numbers[1][0], 20);  // frames at 10 fps
  const double out_angle = std::atan2(1.0, 0.5) * 180 / kPi, out_weight = std::hypot(0.5, 1.0);
  const double in_angle = std::atan2(4.0 - 5.0, 2.0 - 1.5) * 180 / kPi;
  const double in_weight = std::hypot(0.5, 1.0);
  EXPECT_NEAR(numbers[0][7], out_angle, 1e-12);
  EXPECT_NEAR(numbers[0][8], out_weight, 1e-15);
  EXPECT_NEAR(numbers[1][5], in_angle, 1e-12);
  EXPECT_NEAR(numbers[1][6], in_weight, 1e-15);
  EXPECT_NE(written.text.find("weighted 1;"), std::string::npos);
  EXPECT_NE(written.text.find("timeUnit 10fps;"), std::string::npos);
}

TEST(MayaAnim, ExportReportsWhatItCannotHold) {
  const LoadedChannels tracks = load_channels(kSource + "/samples/tracks.json");
  ASSERT_TRUE(tracks.ok());
  const MayaAnimExport t = export_maya_anim(*tracks.scene, tracks.channels);
  ASSERT_TRUE(t.ok());
  ASSERT_EQ(t.skipped.size(), 1u);
  EXPECT_NE(t.skipped[0].find("hips.rotate"), std::string::npos);
  const LoadedChannels dcc = load_channels(kSource + "/samples/dcc_curves.json");
  ASSERT_TRUE(dcc.ok());
  const MayaAnimExport d = export_maya_anim(*dcc.scene, dcc.channels);
  bool dual = false;
  for (const MayaAnimChannelReport& r : d.channels) {
    if (r.name == "interp.mixed") {
      dual = !r.dual_values.empty() && !r.exact;
    }
    if (r.name == "easing.all") {
      EXPECT_GT(r.baked, 0u);
      EXPECT_FALSE(r.exact);
      // Penner's expo jumps by 2^-10 of its change at the end it special-cases.
      EXPECT_FALSE(r.jumps.empty());
    } else {
      EXPECT_TRUE(r.jumps.empty()) << r.name;
    }
  }
  EXPECT_TRUE(dual);
  // Point-form curves that are not Bézier in their points are written as their segments.
  const LoadedChannels gallery = load_channels(kSource + "/samples/curve_gallery.json");
  ASSERT_TRUE(gallery.ok());
  const MayaAnimExport g = export_maya_anim(*gallery.scene, gallery.channels);
  for (const MayaAnimChannelReport& r : g.channels) {
    const bool converted =
        r.name == "b-spline" || r.name == "catmull-rom" || r.name == "c2-interpolating";
    EXPECT_EQ(r.converted, converted ? r.name : "") << r.name;
    EXPECT_TRUE(r.exact) << r.name;
    EXPECT_EQ(r.curve, r.name + ".value");  // a name without a node
  }
}

}  // namespace
}  // namespace animcurve
