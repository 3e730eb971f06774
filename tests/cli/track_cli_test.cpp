// Tracks through the command: CSV columns NAME.x … with the values of the spec's formulas
// (component lerp for a vector, the slerp written out for a quaternion, normalised), JSON
// entries with "type" and arrays, --channels with track and component names, a collision
// refused with its place, and check seeing no pop where a quaternion only changes sign.
#include <array>
#include <cmath>
#include <string>
#include <vector>

#include "cli_run.hpp"

namespace animcurve::cli_test {
namespace {

using Quat = std::array<double, 4>;  // x, y, z, w

Quat normalised(Quat q) {
  const double n = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
  for (double& c : q) c /= n;
  return q;
}

// glTF 2.0's spherical linear interpolation: the shorter arc (the second quaternion negated
// when the dot product is negative), Ω from |q0 · q1|.
Quat slerp(Quat a, Quat b, double s) {
  a = normalised(a);
  b = normalised(b);
  double dot = a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + a[3] * b[3];
  if (dot < 0) {
    for (double& c : b) c = -c;
    dot = -dot;
  }
  const double omega = std::acos(std::min(1.0, dot));
  Quat q{};
  for (std::size_t c = 0; c < 4; ++c) {
    q[c] = (std::sin((1 - s) * omega) * a[c] + std::sin(s * omega) * b[c]) / std::sin(omega);
  }
  return normalised(q);
}

const Quat kQ0 = {0, 0, 0, 1};
const Quat kQ1 = {0, 0.6, 0, 0.8};             // about y
const Quat kQ2Antipodal = {0, -0.8, 0, -0.6};  // nearly −q1: the shorter arc is short

// p: vec3 linear; r: quat, linear throughout, its second segment to a key nearly opposite.
std::string scene_text() {
  return R"({"animcurve": 2, "name": "tracks", "duration": 2, "fps": 4, "channels": [
    {"name": "p", "type": "vec3", "keys": [
      {"t": 0, "v": [0, 1, -2], "interp": "linear"}, {"t": 2, "v": [4, -3, 6]}]},
    {"name": "r", "type": "quat", "keys": [
      {"t": 0, "v": [0, 0, 0, 1], "interp": "linear"},
      {"t": 1, "v": [0, 0.6, 0, 0.8], "interp": "linear"},
      {"t": 2, "v": [0, -0.8, 0, -0.6]}]},
    {"name": "s", "keys": [{"t": 0, "v": 5}]}]})";
}

std::array<double, 3> expected_p(double t) {
  const double a[3] = {0, 1, -2}, b[3] = {4, -3, 6};
  std::array<double, 3> out{};
  for (std::size_t c = 0; c < 3; ++c) out[c] = a[c] + (b[c] - a[c]) * (t / 2);
  return out;
}

Quat expected_r(double t) {
  if (t <= 0) return kQ0;
  if (t <= 1) return slerp(kQ0, kQ1, t);
  if (t >= 2) return normalised(kQ2Antipodal);  // the key as stored, normalised (hold)
  return slerp(kQ1, kQ2Antipodal, t - 1);
}

class TrackCli : public ::testing::Test {
 protected:
  void SetUp() override { write_text(dir_ / "tracks.json", scene_text()); }
  std::string scene() const { return dir_ / "tracks.json"; }
  TempDir dir_;
};

TEST_F(TrackCli, CsvHasAColumnPerComponentWithTheFormulasValues) {
  const CliRun r = run_cli({"eval", scene()});
  ASSERT_EQ(r.exit, 0) << r.err;
  const auto rows = parse_csv(r.out);
  ASSERT_EQ(rows.size(), 10u);  // the header and frames 0, 0.25, … 2
  EXPECT_EQ(rows[0], (std::vector<std::string>{"time", "p.x", "p.y", "p.z", "r.x", "r.y", "r.z",
                                               "r.w", "s"}));
  for (std::size_t f = 1; f < rows.size(); ++f) {
    ASSERT_EQ(rows[f].size(), 9u);
    const double t = to_number(rows[f][0]);
    EXPECT_EQ(t, static_cast<double>(f - 1) / 4);
    const auto p = expected_p(t);
    for (std::size_t c = 0; c < 3; ++c) EXPECT_NEAR(to_number(rows[f][1 + c]), p[c], 1e-12) << t;
    const Quat q = expected_r(t);
    double norm = 0;
    for (std::size_t c = 0; c < 4; ++c) {
      const double v = to_number(rows[f][4 + c]);
      EXPECT_NEAR(v, q[c], 1e-12) << "r."
                                  << "xyzw"[c] << " at " << t;
      norm += v * v;
    }
    EXPECT_NEAR(norm, 1.0, 1e-15 * 8) << t;
    EXPECT_EQ(to_number(rows[f][8]), 5.0);
  }
}

TEST_F(TrackCli, TheRuntimeNormalisesQuaternionsToo) {
  const CliRun r = run_cli({"eval", scene(), "--runtime", "--times", "0.3,1.5,1.9"});
  ASSERT_EQ(r.exit, 0) << r.err;
  const auto rows = parse_csv(r.out);
  ASSERT_EQ(rows.size(), 4u);
  for (std::size_t f = 1; f < rows.size(); ++f) {
    const double t = to_number(rows[f][0]);
    const Quat q = expected_r(t);
    double norm = 0;
    for (std::size_t c = 0; c < 4; ++c) {
      const double v = to_number(rows[f][4 + c]);
      EXPECT_NEAR(v, q[c], 2e-5) << t;
      norm += v * v;
    }
    EXPECT_NEAR(norm, 1.0, 1e-6) << t;
  }
  // A single component of a quaternion is normalised as part of its whole track.
  const CliRun w = run_cli({"eval", scene(), "--runtime", "--times", "1.5", "--channels", "r.w"});
  ASSERT_EQ(w.exit, 0) << w.err;
  const auto one = parse_csv(w.out);
  ASSERT_EQ(one.size(), 2u);
  EXPECT_EQ(one[0], (std::vector<std::string>{"time", "r.w"}));
  EXPECT_NEAR(to_number(one[1][1]), expected_r(1.5)[3], 2e-5);
}

TEST_F(TrackCli, JsonHasOneEntryPerTrackWithItsTypeAndArrays) {
  const CliRun r = run_cli({"eval", scene(), "--format", "json", "--times", "0.5,1.25"});
  ASSERT_EQ(r.exit, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j.at("channels").size(), 3u);
  const nlohmann::json& p = j["channels"][0];
  EXPECT_EQ(p.at("name"), "p");
  EXPECT_EQ(p.at("type"), "vec3");
  ASSERT_EQ(p.at("values").size(), 2u);
  const nlohmann::json& rot = j["channels"][1];
  EXPECT_EQ(rot.at("name"), "r");
  EXPECT_EQ(rot.at("type"), "quat");
  const nlohmann::json& s = j["channels"][2];
  EXPECT_EQ(s.at("name"), "s");
  EXPECT_FALSE(s.contains("type"));
  EXPECT_EQ(s.at("values"), nlohmann::json({5, 5}));
  const double times[2] = {0.5, 1.25};
  for (std::size_t f = 0; f < 2; ++f) {
    ASSERT_EQ(p["values"][f].size(), 3u);
    ASSERT_EQ(rot["values"][f].size(), 4u);
    const auto pe = expected_p(times[f]);
    const Quat qe = expected_r(times[f]);
    for (std::size_t c = 0; c < 3; ++c) {
      EXPECT_NEAR(p["values"][f][c].get<double>(), pe[c], 1e-12);
    }
    for (std::size_t c = 0; c < 4; ++c) {
      EXPECT_NEAR(rot["values"][f][c].get<double>(), qe[c], 1e-12);
    }
  }
}

TEST_F(TrackCli, ChannelsTakesTrackAndComponentNames) {
  const CliRun r = run_cli({"eval", scene(), "--times", "1", "--channels", "r,p.z"});
  ASSERT_EQ(r.exit, 0) << r.err;
  const auto rows = parse_csv(r.out);
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[0], (std::vector<std::string>{"time", "r.x", "r.y", "r.z", "r.w", "p.z"}));
  EXPECT_NEAR(to_number(rows[1][2]), 0.6, 1e-12);
  EXPECT_NEAR(to_number(rows[1][4]), 0.8, 1e-12);
  EXPECT_NEAR(to_number(rows[1][5]), 2.0, 1e-12);

  // In JSON a whole track is one entry, a lone component an entry of its own.
  const CliRun j =
      run_cli({"eval", scene(), "--format", "json", "--times", "1", "--channels", "p.y,r"});
  ASSERT_EQ(j.exit, 0) << j.err;
  const nlohmann::json report = nlohmann::json::parse(j.out);
  ASSERT_EQ(report.at("channels").size(), 2u);
  EXPECT_EQ(report["channels"][0].at("name"), "p.y");
  EXPECT_FALSE(report["channels"][0].contains("type"));
  EXPECT_NEAR(report["channels"][0]["values"][0].get<double>(), -1.0, 1e-12);
  EXPECT_EQ(report["channels"][1].at("name"), "r");
  EXPECT_EQ(report["channels"][1].at("type"), "quat");

  // A component named twice, once through its track, is refused.
  const CliRun twice = run_cli({"eval", scene(), "--channels", "p,p.x"});
  EXPECT_EQ(twice.exit, 2);
  EXPECT_NE(twice.err.find("--channels names 'p.x' twice"), std::string::npos) << twice.err;
}

TEST_F(TrackCli, AnUnknownNameListsTheTracks) {
  const CliRun r = run_cli({"eval", scene(), "--channels", "pp"});
  EXPECT_EQ(r.exit, 2);
  EXPECT_NE(r.err.find("the scene has no channel or track 'pp'; did you mean 'p'? (it has: p "
                       "(vec3), r (quat), s)"),
            std::string::npos)
      << r.err;
}

TEST_F(TrackCli, ACollisionOfOutputNamesIsRefusedWithItsPlace) {
  write_text(dir_ / "clash.json", R"({"animcurve": 2, "duration": 1, "channels": [
    {"name": "a", "type": "vec3", "keys": [{"t": 0, "v": [0, 0, 0]}]},
    {"name": "a.y", "keys": [{"t": 0, "v": 1}]}]})");
  const CliRun r = run_cli({"eval", dir_ / "clash.json"});
  EXPECT_EQ(r.exit, 2);
  EXPECT_NE(r.err.find(dir_ / "clash.json" +
                       ": /channels/1/name: \"a.y\" is also a component of the vec3 track \"a\" "
                       "(/channels/0)"),
            std::string::npos)
      << r.err;
  EXPECT_TRUE(r.out.empty());
}

// A looping quaternion track whose keys alternate in sign: every segment takes the shorter arc,
// so the components change sign at the middle key and at the seam while the rotation does not
// move. check reports neither a jump nor a pop there; a real jump of the rotation is still one.
TEST_F(TrackCli, CheckSeesNoPopWhereAQuaternionOnlyChangesSign) {
  write_text(dir_ / "flip.json", R"({"animcurve": 2, "duration": 1, "loop": true, "channels": [
    {"name": "r", "type": "quat", "keys": [
      {"t": 0, "v": [0, 0, 0, 1], "interp": "linear"},
      {"t": 0.5, "v": [0, -0.6, 0, -0.8], "interp": "linear"}]}]})");
  const CliRun r = run_cli({"check", dir_ / "flip.json"});
  EXPECT_EQ(r.exit, 0) << r.out << r.err;
  EXPECT_EQ(r.out.find("    jump "), std::string::npos) << r.out;  // a jump line
  EXPECT_EQ(r.out.find("pops"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("ok: the loop has no pop"), std::string::npos) << r.out;

  const CliRun json = run_cli({"check", dir_ / "flip.json", "--format", "json"});
  EXPECT_EQ(json.exit, 0) << json.out;
  const nlohmann::json report = nlohmann::json::parse(json.out);
  ASSERT_EQ(report.at("channels").size(), 4u);
  for (const auto& c : report["channels"]) {
    EXPECT_TRUE(c.at("jumps").empty()) << c.dump();
    EXPECT_NE(c.at("seam").at("continuity"), "discontinuous") << c.dump();
  }

  // A held key to another rotation does jump, and a loop that ends elsewhere pops.
  write_text(dir_ / "jump.json", R"({"animcurve": 2, "duration": 1, "loop": true, "channels": [
    {"name": "r", "type": "quat", "keys": [
      {"t": 0, "v": [0, 0, 0, 1], "interp": "held"},
      {"t": 0.5, "v": [0, 0.6, 0, 0.8], "interp": "held"}]}]})");
  const CliRun jump = run_cli({"check", dir_ / "jump.json"});
  EXPECT_EQ(jump.exit, 1) << jump.out << jump.err;
  EXPECT_NE(jump.out.find("jump at t = 0.5"), std::string::npos) << jump.out;
  EXPECT_NE(jump.out.find("<- pops"), std::string::npos) << jump.out;
}

TEST(TrackCliSample, TheTracksSampleEvaluatesWithUnitQuaternions) {
  const CliRun r = run_cli({"eval", kSamples + "tracks.json", "--format", "json"});
  ASSERT_EQ(r.exit, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  std::size_t rotations = 0;
  for (const auto& c : j.at("channels")) {
    if (c.value("type", "") != "quat") continue;
    ++rotations;
    for (const auto& q : c.at("values")) {
      double norm = 0;
      for (const auto& x : q) norm += x.get<double>() * x.get<double>();
      EXPECT_NEAR(norm, 1.0, 1e-12);
    }
  }
  EXPECT_EQ(rotations, 1u);
  const CliRun check = run_cli({"check", kSamples + "tracks.json"});
  EXPECT_EQ(check.exit, 0) << check.out << check.err;
  EXPECT_EQ(check.out.find("    jump "), std::string::npos) << check.out;  // only sign flips
}

}  // namespace
}  // namespace animcurve::cli_test
