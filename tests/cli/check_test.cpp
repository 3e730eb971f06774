// `animcurve check` end to end: exit statuses on scenes built to be seamless, kinked and popping,
// --loop and --strict, and the JSON report against what the library computes for the same file.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <utility>

#include "cli_run.hpp"

namespace animcurve::cli_test {
namespace {

int check_exit(const std::vector<std::string>& args) {
  const CliRun r = run_cli(args);
  EXPECT_FALSE(r.out.empty()) << ::testing::PrintToString(args);
  return r.exit;
}

TEST(CliCheck, SeamlessLoopExitsZeroEvenWhenStrict) {
  EXPECT_EQ(check_exit({"check", kData + "seamless.json"}), 0);
  EXPECT_EQ(check_exit({"check", kData + "seamless.json", "--strict"}), 0);
}

TEST(CliCheck, KinkedLoopPassesButFailsWhenStrict) {
  EXPECT_EQ(check_exit({"check", kData + "kinked.json"}), 0);
  EXPECT_EQ(check_exit({"check", kData + "kinked.json", "--strict"}), 1);
}

TEST(CliCheck, PoppingLoopExitsOne) {
  const CliRun r = run_cli({"check", kData + "popping.json"});
  EXPECT_EQ(r.exit, 1);
  EXPECT_NE(r.out.find("ramp"), std::string::npos);
  EXPECT_NE(r.out.find("discontinuous"), std::string::npos) << r.out;
}

TEST(CliCheck, LoopFlagChecksTheSeamOfAClipThatDoesNotLoop) {
  EXPECT_EQ(check_exit({"check", kData + "open_ramp.json"}), 0);
  EXPECT_EQ(check_exit({"check", kData + "open_ramp.json", "--loop"}), 1);
}

// --loop and --no-loop both work, --loop=false is --no-loop and --loop=true is --loop; the
// text report's first line and the JSON's "loop" say which.
TEST(CliCheck, LoopAndNoLoopChooseWhetherTheSeamIsChecked) {
  const std::string looping = kSamples + "walk_cycle.json";  // "loop": true
  const std::string open = kData + "open_ramp.json";         // no loop; pops as one
  ASSERT_TRUE(load_reference(looping).scene.loop);
  ASSERT_FALSE(load_reference(open).scene.loop);
  const auto first_line = [](const std::string& text) { return text.substr(0, text.find('\n')); };
  for (const std::string off : {"--no-loop", "--loop=false"}) {
    SCOPED_TRACE(off);
    const CliRun text = run_cli({"check", looping, off});
    EXPECT_EQ(text.exit, 0) << text.err;
    EXPECT_NE(first_line(text.out).find(", not played as a loop"), std::string::npos) << text.out;
    EXPECT_EQ(text.out.find("seam:"), std::string::npos) << text.out;
    const CliRun json = run_cli({"check", looping, off, "--format", "json"});
    EXPECT_FALSE(nlohmann::json::parse(json.out).at("loop").get<bool>());
    // A scene that loops and pops there passes when not looped.
    EXPECT_EQ(check_exit({"check", kData + "popping.json"}), 1);
    EXPECT_EQ(check_exit({"check", kData + "popping.json", off}), 0);
  }
  for (const std::string on : {"--loop", "--loop=true"}) {
    SCOPED_TRACE(on);
    const CliRun text = run_cli({"check", open, on});
    EXPECT_EQ(text.exit, 1);
    EXPECT_NE(first_line(text.out).find(", played as a loop"), std::string::npos) << text.out;
    const CliRun json = run_cli({"check", open, on, "--format", "json"});
    EXPECT_TRUE(nlohmann::json::parse(json.out).at("loop").get<bool>());
  }
  const std::string help = run_cli({"check", "--help"}).out;
  EXPECT_NE(help.find("--no-loop"), std::string::npos) << help;
  EXPECT_NE(help.find("--loop=false"), std::string::npos) << help;
}

// A seam jump within the seam's tolerance (the rule that classifies it: |r − l| ≤ 1e-6 ·
// max(1, |l|, |r|)) is rounding noise and is reported as 0; any other is r − l. Checked on
// every channel of every looping sample against θ, θ′, θ″ evaluated here.
TEST(CliCheck, SeamJumpsWithinTheToleranceAreZero) {
  constexpr double kTol = 1e-6;
  std::size_t zeroed = 0;  // jumps that are noise, not exactly 0
  for (const char* name : {"walk_cycle", "pendulum", "bouncing_ball", "curve_gallery"}) {
    const std::string path = kSamples + std::string(name) + ".json";
    SCOPED_TRACE(path);
    const Reference ref = load_reference(path);
    const CliRun r = run_cli({"check", path, "--loop", "--format", "json"});
    ASSERT_NE(r.exit, 2) << r.err;
    const nlohmann::json j = nlohmann::json::parse(r.out);
    ASSERT_EQ(j.at("channels").size(), ref.channels.size());
    for (std::size_t i = 0; i < ref.channels.size(); ++i) {
      const Channel& c = ref.channels[i];
      const Evaluation l = c.evaluate_left(ref.scene.duration);
      const Evaluation r0 = c.evaluate(0.0);
      const nlohmann::json& seam = j["channels"][i].at("seam");
      const std::pair<const char*, std::pair<double, double>> sides[] = {
          {"value_jump", {l.value, r0.value}},
          {"slope_jump", {l.slope, r0.slope}},
          {"curvature_jump", {l.curvature, r0.curvature}}};
      for (const auto& [member, lr] : sides) {
        const auto [left, right] = lr;
        if (!std::isfinite(left) || !std::isfinite(right)) continue;
        const double d = right - left;
        const bool noise = std::abs(d) <= kTol * std::max({1.0, std::abs(left), std::abs(right)});
        const double reported = seam.at(member).get<double>();
        SCOPED_TRACE(c.name() + " " + member);
        if (noise) {
          EXPECT_EQ(reported, 0.0);
          zeroed += d != 0.0;
        } else {
          EXPECT_EQ(reported, d);
        }
      }
    }
  }
  EXPECT_GT(zeroed, 0u) << "no sample has a below-tolerance jump: the test shows nothing";
  const std::string help = run_cli({"check", "--help"}).out;
  EXPECT_NE(help.find("1e-6"), std::string::npos) << help;
}

TEST(CliCheck, RepairsFailOnlyWhenStrict) {
  const CliRun r = run_cli({"check", kData + "repaired.json"});
  EXPECT_EQ(r.exit, 0);
  EXPECT_NE(r.out.find("keep-ratio"), std::string::npos) << r.out;
  EXPECT_EQ(check_exit({"check", kData + "repaired.json", "--strict"}), 1);
}

TEST(CliCheck, InvalidSceneExitsTwoWithALocatedMessage) {
  TempDir dir;
  write_text(dir / "bad.json", R"({"animcurve": 1, "duration": 1, "channels": [
    {"name": "a", "curve": "linear", "points": [[0, 0], [0.5, 1], [0.25, 2]]}]})");
  const CliRun r = run_cli({"check", dir / "bad.json"});
  EXPECT_EQ(r.exit, 2);
  EXPECT_NE(r.err.find(dir / "bad.json" + ": /channels/0/points/2: "), std::string::npos) << r.err;
}

// An invalid scene's JSON report is still a JSON document: ok and valid false and the errors,
// located, the same ones stderr gets.
TEST(CliCheck, InvalidSceneJsonReportHoldsTheErrorsStderrGets) {
  TempDir dir;
  write_text(dir / "order.json", R"({"animcurve": 1, "duration": 1, "channels": [
    {"name": "a", "curve": "linear", "points": [[0, 0], [0.5, 1], [0.25, 2]]}]})");
  write_text(dir / "syntax.json", "{\n  \"animcurve\": 1,\n  oops\n}\n");
  struct Case {
    std::string file;
    std::vector<std::string> args;
    std::string input;
    std::string named;  // the file as the errors name it
  };
  const std::vector<Case> cases = {
      {"order", {"check", dir / "order.json", "--format", "json"}, "", dir / "order.json"},
      {"syntax", {"check", dir / "syntax.json", "--format", "json"}, "", dir / "syntax.json"},
      {"missing", {"check", dir / "missing.json", "--format", "json"}, "", dir / "missing.json"},
      {"stdin", {"check", "-", "--format", "json", "--loop"}, "{\"animcurve\": 1}", "<stdin>"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.file);
    const CliRun r = c.input.empty() ? run_cli(c.args) : run_cli_input(c.args, c.input);
    EXPECT_EQ(r.exit, 2);
    const nlohmann::json j = nlohmann::json::parse(r.out, nullptr, /*allow_exceptions=*/false);
    ASSERT_FALSE(j.is_discarded()) << r.out;
    EXPECT_EQ(j.at("ok"), false);
    EXPECT_EQ(j.at("valid"), false);
    ASSERT_TRUE(j.at("errors").is_array());
    ASSERT_FALSE(j["errors"].empty());
    // Each error written out as a located message, line by line as on stderr.
    std::string expected_err;
    for (const nlohmann::json& e : j["errors"]) {
      EXPECT_EQ(e.at("file"), c.named);
      const std::string file = e.at("file"), pointer = e.at("pointer"), message = e.at("message");
      EXPECT_FALSE(message.empty());
      if (!e.at("line").is_null()) {
        expected_err += file + ":" + std::to_string(e["line"].get<int>()) + ":" +
                        std::to_string(e.at("column").get<int>()) + ": " + message + "\n";
      } else {
        EXPECT_TRUE(e.at("column").is_null());
        expected_err += file + ": " + (pointer.empty() ? "" : pointer + ": ") + message + "\n";
      }
    }
    EXPECT_EQ(r.err, expected_err);
  }
  // Where the errors are: the third point of channel 0, and line 3 column 3 (the "oops").
  const nlohmann::json order = nlohmann::json::parse(run_cli(cases[0].args).out)["errors"][0];
  EXPECT_EQ(order.at("pointer"), "/channels/0/points/2");
  EXPECT_TRUE(order.at("line").is_null());
  const nlohmann::json syntax = nlohmann::json::parse(run_cli(cases[1].args).out)["errors"][0];
  EXPECT_EQ(syntax.at("line"), 3);
  EXPECT_EQ(syntax.at("column"), 3);
  EXPECT_EQ(syntax.at("pointer"), "");
  // The text report prints nothing on standard output.
  const CliRun text = run_cli({"check", dir / "order.json"});
  EXPECT_EQ(text.exit, 2);
  EXPECT_EQ(text.out, "");
}

// A b-spline's points are de Boor points, not keys: the report counts the points given (seven
// in the gallery) as control points, not the nine joints of its tripled ends.
TEST(CliCheck, ABSplineReportsItsControlPoints) {
  const std::string path = kSamples + "curve_gallery.json";
  const CliRun text = run_cli({"check", path});
  ASSERT_EQ(text.exit, 0) << text.err;
  EXPECT_NE(text.out.find("  b-spline: b-spline, 7 control points, t in [0, 6]"), std::string::npos)
      << text.out;
  EXPECT_NE(text.out.find("  catmull-rom: catmull-rom, 7 keys, t in [0, 6]"), std::string::npos)
      << text.out;
  EXPECT_NE(text.out.find("  bezier: bezier, 3 keys, "), std::string::npos) << text.out;

  const CliRun json = run_cli({"check", path, "--format", "json"});
  ASSERT_EQ(json.exit, 0) << json.err;
  const nlohmann::json j = nlohmann::json::parse(json.out);
  for (const nlohmann::json& c : j.at("channels")) {
    SCOPED_TRACE(c.at("name").get<std::string>());
    if (c.at("curve") == "b-spline") {
      EXPECT_EQ(c.at("control_points"), 7);
      EXPECT_FALSE(c.contains("keys"));
    } else {
      EXPECT_TRUE(c.contains("keys"));
      EXPECT_FALSE(c.contains("control_points"));
    }
  }
}

TEST(CliCheck, EverySampleIsValidAndTheWalkCycleLoopsWithoutAPop) {
  for (const char* name :
       {"walk_cycle", "bouncing_ball", "pendulum", "curve_gallery", "regression_demo"}) {
    EXPECT_EQ(check_exit({"check", kSamples + name + ".json"}), 0) << name;
  }
  EXPECT_EQ(check_exit({"check", kSamples + "walk_cycle.json", "--loop"}), 0);
  EXPECT_EQ(check_exit({"check", kSamples + "pendulum.json", "--loop"}), 0);
}

// The JSON report says, per channel, what the library says about the same file.
void expect_report_matches(const std::string& path, const std::vector<std::string>& flags,
                           int exit) {
  const Reference ref = load_reference(path);
  std::vector<std::string> args = {"check", path, "--format", "json"};
  args.insert(args.end(), flags.begin(), flags.end());
  const CliRun r = run_cli(args);
  ASSERT_EQ(r.exit, exit) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j.at("ok").get<bool>(), exit == 0);
  const bool looping =
      ref.scene.loop || std::find(flags.begin(), flags.end(), "--loop") != flags.end();
  ASSERT_EQ(j.at("channels").size(), ref.channels.size());
  for (std::size_t i = 0; i < ref.channels.size(); ++i) {
    const Channel& c = ref.channels[i];
    const nlohmann::json& e = j["channels"][i];
    SCOPED_TRACE(c.name());
    EXPECT_EQ(e.at("name").get<std::string>(), c.name());
    EXPECT_EQ(e.at("curve").get<std::string>(), std::string(to_string(c.curve())));
    if (c.curve() == CurveType::b_spline && !c.key_form()) {
      EXPECT_EQ(e.at("control_points").get<std::size_t>(), c.points().size());
      EXPECT_FALSE(e.contains("keys"));
    } else {
      EXPECT_EQ(e.at("keys").get<std::size_t>(), c.keys().size());
      EXPECT_FALSE(e.contains("control_points"));
    }
    EXPECT_EQ(e.at("start").get<double>(), c.start());
    EXPECT_EQ(e.at("end").get<double>(), c.end());
    ASSERT_EQ(e.at("repairs").size(), c.repairs().size());
    for (std::size_t k = 0; k < c.repairs().size(); ++k) {
      const Repair& rep = c.repairs()[k];
      const nlohmann::json& je = e["repairs"][k];
      EXPECT_EQ(je.at("segment").get<std::size_t>(), rep.segment);
      EXPECT_EQ(je.at("mode").get<std::string>(), std::string(to_string(rep.mode)));
      EXPECT_EQ(je.at("old")[0].get<double>(), rep.old_l1);
      EXPECT_EQ(je.at("old")[1].get<double>(), rep.old_l2);
      EXPECT_EQ(je.at("new")[0].get<double>(), rep.new_l1);
      EXPECT_EQ(je.at("new")[1].get<double>(), rep.new_l2);
    }
    if (c.dropped_closing_key()) {
      EXPECT_EQ(e.at("dropped_closing_key")[0].get<double>(), c.dropped_closing_key()->x);
      EXPECT_EQ(e.at("dropped_closing_key")[1].get<double>(), c.dropped_closing_key()->y);
    } else {
      EXPECT_TRUE(e.at("dropped_closing_key").is_null());
    }
    if (!looping) {
      EXPECT_FALSE(e.contains("seam"));
      continue;
    }
    const SeamReport seam = analyze_loop_seam(c, ref.scene.duration);
    const nlohmann::json& js = e.at("seam");
    EXPECT_EQ(js.at("continuity").get<std::string>(), std::string(to_string(seam.continuity)));
    EXPECT_EQ(js.at("value_jump").get<double>(), seam.value_jump);
    EXPECT_EQ(js.at("slope_jump").get<double>(), seam.slope_jump);
    EXPECT_EQ(js.at("curvature_jump").get<double>(), seam.curvature_jump);
    // And the value jump is what one sees: θ just before L against θ at 0.
    const double before = c.evaluate_left(ref.scene.duration).value;
    EXPECT_NEAR(std::abs(js.at("value_jump").get<double>()), std::abs(c.value(0) - before),
                1e-9 * std::max(1.0, std::abs(before)));
  }
}

TEST(CliCheck, JsonReportMatchesTheLibrary) {
  expect_report_matches(kData + "seamless.json", {}, 0);
  expect_report_matches(kData + "kinked.json", {"--strict"}, 1);
  expect_report_matches(kData + "popping.json", {}, 1);
  expect_report_matches(kData + "repaired.json", {}, 0);
  expect_report_matches(kData + "open_ramp.json", {"--loop"}, 1);
  expect_report_matches(kSamples + "walk_cycle.json", {}, 0);
  expect_report_matches(kSamples + "regression_demo.json", {"--strict"}, 1);
}

TEST(CliCheck, ThePoppingChannelHasTheRampsJump) {
  const CliRun r = run_cli({"check", kData + "popping.json", "--format", "json"});
  const nlohmann::json j = nlohmann::json::parse(r.out);
  const nlohmann::json& ramp = j["channels"][1];
  ASSERT_EQ(ramp.at("name"), "ramp");
  EXPECT_EQ(ramp["seam"]["continuity"], "discontinuous");
  // θ = t on [0, 1] held at 1 until L = 2, then back to 0: a jump of 1.
  EXPECT_NEAR(std::abs(ramp["seam"]["value_jump"].get<double>()), 1.0, 1e-12);
  EXPECT_EQ(j["channels"][0]["seam"]["continuity"], "C1");
}

TEST(CliCheck, TextReportListsRepairsAndTheDroppedClosingKey) {
  const CliRun r = run_cli({"check", kSamples + "walk_cycle.json"});
  ASSERT_EQ(r.exit, 0);
  EXPECT_NE(r.out.find("dropped closing key (1, -20)"), std::string::npos) << r.out;
  const CliRun demo = run_cli({"check", kSamples + "regression_demo.json"});
  for (const char* mode : {"keep-ratio", "contain", "keep-start", "backward-handle"}) {
    EXPECT_NE(demo.out.find(mode), std::string::npos) << mode;
  }
}

}  // namespace
}  // namespace animcurve::cli_test

namespace animcurve::cli_test {
namespace {

// Times so large for the key spacing that double precision resolves the shortest segment to
// worse than 1e-9 of its length (ulp(1e6) ≈ 1.2e-10 against a segment of 1e-6 s): a warning,
// exit 0, and in the JSON report a "warnings" entry naming the channel.
TEST(CliCheck, CoarseTimeResolutionWarnsButPasses) {
  TempDir dir;
  write_text(dir / "far.json", R"({"animcurve": 1, "duration": 1, "channels": [
    {"name": "near", "curve": "linear", "points": [[0, 0], [1, 1]]},
    {"name": "far", "curve": "linear", "points": [[1e6, 0], [1000000.000001, 1]]}]})");
  const CliRun text = run_cli({"check", dir / "far.json"});
  EXPECT_EQ(text.exit, 0) << text.err;
  const std::size_t far = text.out.find("  far: ");
  ASSERT_NE(far, std::string::npos) << text.out;
  EXPECT_NE(text.out.find("    warning: times up to 1e+06 s", far), std::string::npos) << text.out;
  EXPECT_EQ(text.out.find("warning"), text.out.find("warning", far)) << "only far warns";
  EXPECT_NE(text.out.find("\nok"), std::string::npos) << text.out;

  const CliRun json = run_cli({"check", dir / "far.json", "--format", "json"});
  EXPECT_EQ(json.exit, 0);
  const std::size_t w = json.out.find("\"warnings\": [");
  ASSERT_NE(w, std::string::npos) << json.out;
  EXPECT_NE(
      json.out.find(
          "{\"channel\": \"far\", \"pointer\": \"/channels/1\", \"message\": \"times up to", w),
      std::string::npos)
      << json.out;
  EXPECT_EQ(json.out.find("\"near\"", w), std::string::npos) << json.out;
}

TEST(CliCheck, FineResolutionHasNoWarningAndAnEmptyWarningsArray) {
  const CliRun text = run_cli({"check", kData + "seamless.json"});
  EXPECT_EQ(text.out.find("warning"), std::string::npos) << text.out;
  const CliRun json = run_cli({"check", kData + "seamless.json", "--format", "json"});
  EXPECT_NE(json.out.find("\"warnings\": []"), std::string::npos) << json.out;
}

// A channel the float runtime cannot represent: eval --runtime refuses it by name with exit 2;
// without --runtime its exact values print.
TEST(CliCheck, RuntimeEvalNamesAChannelBeyondFloat) {
  TempDir dir;
  write_text(dir / "huge.json", R"({"animcurve": 1, "duration": 1, "channels": [
    {"name": "ok", "curve": "linear", "points": [[0, 0], [1, 1]]},
    {"name": "f", "curve": "linear", "points": [[0, 1e38], [1, -1e38]]}]})");
  const CliRun runtime = run_cli({"eval", dir / "huge.json", "--runtime", "--times", "0,0.5"});
  EXPECT_EQ(runtime.exit, 2);
  EXPECT_TRUE(runtime.out.empty()) << runtime.out;
  EXPECT_NE(runtime.err.find("animcurve: error: --runtime: the float runtime cannot represent "
                             "channel 'f' (/channels/1): "),
            std::string::npos)
      << runtime.err;
  const CliRun exact = run_cli({"eval", dir / "huge.json", "--times", "0,0.5"});
  EXPECT_EQ(exact.exit, 0);
  EXPECT_EQ(exact.out, "time,ok,f\n0,0,1e+38\n0.5,0.5,0\n");
  // The channel in range alone samples with --runtime.
  EXPECT_EQ(run_cli({"eval", dir / "huge.json", "--runtime", "--channels", "ok"}).exit, 0);
}

// A quaternion track whose consecutive keys lie on opposite hemispheres (q · q_next < 0, from
// the keys as the file writes them) is reported as a sign flip, in the text and the JSON, and
// its components' jump there is neither a value jump nor a pop.
TEST(CliCheck, QuaternionSignFlipsAreReportedAsSuch) {
  const std::string path = kSamples + "tracks.json";
  std::ifstream in(path);
  const nlohmann::json scene = nlohmann::json::parse(in);
  struct Flip {
    std::string track;
    std::size_t key;
    double t;
  };
  std::vector<Flip> want;
  for (const nlohmann::json& c : scene.at("channels")) {
    if (c.value("type", "") != "quat") continue;
    const nlohmann::json& keys = c.at("keys");
    for (std::size_t k = 1; k < keys.size(); ++k) {
      double dot = 0;
      for (std::size_t i = 0; i < 4; ++i) {
        dot += keys[k - 1].at("v")[i].get<double>() * keys[k].at("v")[i].get<double>();
      }
      if (dot < 0) want.push_back({c.at("name"), k, keys[k].at("t").get<double>()});
    }
  }
  ASSERT_EQ(want.size(), 2u) << "tracks.json flips hips.rotate at t = 1 and t = 2";

  const CliRun text = run_cli({"check", path});
  EXPECT_EQ(text.exit, 0) << text.err;
  for (const Flip& f : want) {
    char t[32];
    std::snprintf(t, sizeof t, "%g", f.t);
    const std::string line = "  sign flip: " + f.track + " between keys " +
                             std::to_string(f.key - 1) + " and " + std::to_string(f.key) +
                             " (t = " + t + "): q and -q are the same rotation, not a pop\n";
    EXPECT_NE(text.out.find(line), std::string::npos) << line << text.out;
  }
  EXPECT_EQ(text.out.find("jump at"), std::string::npos) << text.out;

  for (const char* loop : {"--loop", "--no-loop"}) {
    const CliRun json = run_cli({"check", path, loop, "--format", "json"});
    const nlohmann::json j = nlohmann::json::parse(json.out);
    const nlohmann::json& flips = j.at("sign_flips");
    ASSERT_EQ(flips.size(), want.size()) << json.out;
    for (std::size_t i = 0; i < want.size(); ++i) {
      EXPECT_EQ(flips[i].at("track"), want[i].track);
      EXPECT_EQ(flips[i].at("keys"), nlohmann::json::array({want[i].key - 1, want[i].key}));
      EXPECT_EQ(flips[i].at("t").get<double>(), want[i].t);
    }
    for (const nlohmann::json& c : j.at("channels")) {
      EXPECT_TRUE(c.at("jumps").empty()) << c.at("name");
      // The rotation arrives at L as −q of its value at 0: no pop at the seam either (the
      // translation and the light do pop there).
      if (c.contains("seam") && c.at("name").get<std::string>().starts_with("hips.rotate.")) {
        EXPECT_NE(c["seam"].at("continuity"), "discontinuous") << c["name"];
      }
    }
  }
}

}  // namespace
}  // namespace animcurve::cli_test
