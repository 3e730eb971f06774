// Quaternion tracks in the pictures: DrawnRotation against the normalised quaternion computed
// here from the component channels, continuity across the keys where the stored quaternion
// changes hemisphere, the slope against finite differences, the flattened pieces within their
// tolerance, and the view's value tables and keys equal to the normalised values.
#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <random>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <animcurve/channels/euler.hpp>
#include <animcurve/io/scene.hpp>
#include <animcurve/plot/pieces.hpp>
#include <animcurve/plot/rotation.hpp>
#include <animcurve/plot/view.hpp>

namespace animcurve {
namespace {

struct Loaded {
  Scene scene;
  std::vector<Channel> channels;
};

Loaded load(const std::string& name) {
  const std::string path = std::string(ANIMCURVE_SOURCE_DIR) + "/samples/" + name;
  SceneLoad load = load_scene_file(path);
  EXPECT_TRUE(load.ok()) << path;
  if (!load.ok()) return {};
  SceneChannels built = build_channels(*load.scene, path);
  EXPECT_TRUE(built.ok()) << path;
  return {*load.scene, std::move(built.channels)};
}

using Quat = std::array<double, 4>;

// The track's rotation at t as the components give it, normalised: q / sqrt(q · q).
Quat normalised(const std::vector<Channel>& channels, const Track& track, double t, bool left) {
  Quat q{};
  double n = 0;
  for (std::size_t c = 0; c < 4; ++c) {
    const Channel& channel = channels[track.first + c];
    q[c] = left ? channel.evaluate_left(t).value : channel.value(t);
    n += q[c] * q[c];
  }
  for (double& x : q) x /= std::sqrt(n);
  return q;
}

Quat drawn(const DrawnRotation& r, double t, bool left = false) {
  const glm::dvec4 v = r.evaluate(t, left).value;
  return {v.x, v.y, v.z, v.w};
}

double dot(const Quat& a, const Quat& b) {
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + a[3] * b[3];
}

std::vector<Track> quaternion_tracks(const Scene& scene) {
  std::vector<Track> out;
  for (const Track& t : scene.tracks) {
    if (t.type == ValueType::quat) out.push_back(t);
  }
  return out;
}

// The drawn rotation is ±the normalised quaternion (one sign for all four components), and
// across every key it is continuous where the rotation is (|q̂(t⁻) · q̂(t⁺)| = 1): the jumps of
// a stored −q are gone.
TEST(DrawnRotation, IsTheNormalisedRotationUpToSignAndContinuousAtFlips) {
  std::size_t flips = 0;
  for (const char* name : {"robot_arm.glb", "tracks.json"}) {
    SCOPED_TRACE(name);
    const Loaded l = load(name);
    const std::vector<Track> tracks = quaternion_tracks(l.scene);
    ASSERT_FALSE(tracks.empty());
    for (const Track& track : tracks) {
      SCOPED_TRACE(track.name);
      const DrawnRotation r(l.channels, track);
      ASSERT_TRUE(r.valid());
      const Channel& x = l.channels[track.first];
      std::vector<double> times;
      for (int k = 0; k <= 400; ++k)
        times.push_back(x.start() - 0.5 + (x.end() - x.start() + 1) * k / 400);
      for (const Knot& k : x.knots()) times.push_back(k.t);
      for (double t : times) {
        for (const bool left : {false, true}) {
          const Quat want = normalised(l.channels, track, t, left);
          const Quat got = drawn(r, t, left);
          const double s = r.sign(t, left);
          ASSERT_TRUE(s == 1.0 || s == -1.0);
          for (std::size_t c = 0; c < 4; ++c) {
            EXPECT_NEAR(got[c], s * want[c], 1e-15) << "t = " << t << " component " << c;
          }
        }
      }
      for (const Knot& k : x.knots()) {
        const Quat a = normalised(l.channels, track, k.t, true);
        const Quat b = normalised(l.channels, track, k.t, false);
        if (std::abs(std::abs(dot(a, b)) - 1.0) > 1e-12) continue;  // the rotation jumps
        flips += dot(a, b) < 0;
        EXPECT_NEAR(dot(drawn(r, k.t, true), drawn(r, k.t)), 1.0, 1e-12) << "key at " << k.t;
      }
    }
  }
  // robot_arm's shoulder at t = 2, tracks.json's hips at t = 1 and t = 2.
  EXPECT_GE(flips, 3u);
}

// Repetitions: a wrapped track and cycled ones whose keyed range ends on the other hemisphere
// than it starts (every key stored on the far side of the one before) are drawn continuously
// across the repetitions' seams too, wherever the rotation is continuous there.
TEST(DrawnRotation, ContinuousAcrossRepetitions) {
  for (const char* extrapolation :
       {"\"wrap\": true", "\"pre\": \"cycle\", \"post\": \"cycle\"",
        "\"pre\": \"oscillate\", \"post\": \"oscillate\""}) {
    SCOPED_TRACE(extrapolation);
    const std::string text = std::string(R"({"animcurve": 2, "duration": 3, "channels": [
      {"name": "r", "type": "quat", )") +
                             extrapolation + R"(, "keys": [
        {"t": 0, "v": [0, 0, 0, 1], "interp": "linear"},
        {"t": 1, "v": [0, 0, -0.8660254037844386, -0.5], "interp": "linear"},
        {"t": 2, "v": [0, 0, 0.8660254037844386, -0.5], "interp": "linear"},
        {"t": 3, "v": [0, 0, 0, 1]}]}]})";
    SceneLoad load = load_scene_text(text, "repetitions.json");
    ASSERT_TRUE(load.ok()) << (load.errors.empty() ? "" : load.errors[0].message);
    const SceneChannels built = build_channels(*load.scene, "repetitions.json");
    ASSERT_TRUE(built.ok());
    const Track& track = load.scene->tracks.at(0);
    const DrawnRotation r(built.channels, track);
    std::size_t seams = 0;
    for (double t = -9; t <= 12; t += 1) {
      const Quat a = normalised(built.channels, track, t, true);
      const Quat b = normalised(built.channels, track, t, false);
      if (std::abs(std::abs(dot(a, b)) - 1.0) > 1e-9) continue;  // the rotation jumps here
      seams += t < 0 || t > 3;
      EXPECT_NEAR(dot(drawn(r, t, true), drawn(r, t)), 1.0, 1e-9) << "t = " << t;
    }
    EXPECT_GT(seams, 0u);
  }
}

// The slope is the derivative of the drawn value (central differences inside the segments).
TEST(DrawnRotation, SlopeIsTheDerivative) {
  const Loaded l = load("robot_arm.glb");
  for (const Track& track : quaternion_tracks(l.scene)) {
    const DrawnRotation r(l.channels, track);
    const Channel& x = l.channels[track.first];
    for (int k = 1; k < 50; ++k) {
      const double t = x.start() + (x.end() - x.start()) * (k + 0.37) / 50.5, h = 1e-6;
      const glm::dvec4 d = (r.evaluate(t + h).value - r.evaluate(t - h).value) / (2 * h);
      const glm::dvec4 slope = r.evaluate(t).slope;
      for (int c = 0; c < 4; ++c) EXPECT_NEAR(slope[c], d[c], 1e-6) << track.name << " t " << t;
    }
  }
}

// robot_arm's elbow (hermite keys): at t = 0.5 and 1 the drawn w is the normalised value
// `animcurve eval` prints (0.954…, 0.729…), not the interpolated component (0.898, 0.685).
TEST(DrawnRotation, ElbowIsNormalised) {
  const Loaded l = load("robot_arm.glb");
  for (const Track& track : quaternion_tracks(l.scene)) {
    if (track.name != "elbow.rotation") continue;
    const DrawnRotation r(l.channels, track);
    for (double t : {0.5, 1.0}) {
      const Quat q = normalised(l.channels, track, t, false);
      EXPECT_NEAR(drawn(r, t)[3], q[3], 1e-15);
      EXPECT_GT(std::abs(l.channels[track.first + 3].value(t) - q[3]), 0.04);
    }
    EXPECT_NEAR(drawn(r, 0.5)[3], 0.954, 5e-4);
    EXPECT_NEAR(drawn(r, 1.0)[3], 0.730, 5e-4);
    return;
  }
  ADD_FAILURE() << "robot_arm has no elbow.rotation";
}

// Every flattened piece stays within its tolerance of the drawn value (linear interpolation
// of the polyline at random times against DrawnRotation::evaluate), and no piece is a cubic.
TEST(RotationPieces, WithinTheTolerance) {
  std::mt19937 rng(7);
  for (const char* name : {"robot_arm.glb", "tracks.json"}) {
    const Loaded l = load(name);
    for (const Track& track : quaternion_tracks(l.scene)) {
      const DrawnRotation r(l.channels, track);
      for (std::size_t c = 0; c < 4; ++c) {
        SCOPED_TRACE(std::string(name) + " " + component_name(track.name, c));
        PieceOptions o;
        o.t0 = -0.5;
        o.t1 = 2.5;
        o.t_per_px = 3.0 / 800;
        o.v_per_px = 2.0 / 300;
        o.tolerance_px = 0.25;
        const std::vector<CurvePiece> pieces = rotation_pieces(r, c, o);
        ASSERT_FALSE(pieces.empty());
        EXPECT_DOUBLE_EQ(piece_start(pieces.front()).x, o.t0);
        EXPECT_DOUBLE_EQ(piece_end(pieces.back()).x, o.t1);
        for (std::size_t i = 0; i < pieces.size(); ++i) {
          const CurvePiece& p = pieces[i];
          ASSERT_EQ(p.kind, CurvePiece::Kind::polyline);
          if (i) {
            EXPECT_EQ(piece_start(p).x, piece_end(pieces[i - 1]).x);
          }
          if (p.jump) continue;
          for (std::size_t k = 1; k < p.points.size(); ++k) {
            const glm::dvec2 a = p.points[k - 1], b = p.points[k];
            ASSERT_GT(b.x, a.x);
            std::uniform_real_distribution<double> u(0.0, 1.0);
            for (int n = 0; n < 3; ++n) {
              const double s = u(rng), t = a.x + s * (b.x - a.x);
              const double want = r.evaluate(t).value[static_cast<glm::length_t>(c)];
              EXPECT_LE(std::abs(a.y + s * (b.y - a.y) - want) / o.v_per_px, o.tolerance_px)
                  << "t = " << t;
            }
          }
        }
      }
    }
  }
}

nlohmann::json page_data(const std::string& html) {
  const std::string open = "<script type=\"application/json\" id=\"animcurve-data\">";
  const std::size_t start = html.find(open) + open.size();
  return nlohmann::json::parse(html.substr(start, html.find("</script>", start) - start));
}

double number(const nlohmann::json& j) { return j.is_null() ? NAN : j.get<double>(); }

// The view's exact tables (grid values and slopes, values at the special times, their left
// limits) and keys of a quaternion component are the drawn rotation's; the entry names its
// track. Without the tracks the view shows the stored components.
TEST(ViewRotation, TablesAreTheNormalisedRotation) {
  const Loaded l = load("robot_arm.glb");
  ViewOptions o;
  o.duration = l.scene.duration;
  o.tracks = l.scene.tracks;
  o.track_channels = l.channels;
  const nlohmann::json data = page_data(view_html(l.channels, o));
  const nlohmann::json& g = data.at("grid");
  const double k0 = g.at("k0"), num = g.at("num"), den = g.at("den");
  const std::vector<double> specials = data.at("specials");
  std::size_t checked = 0;
  for (const Track& track : quaternion_tracks(l.scene)) {
    const DrawnRotation r(l.channels, track);
    for (std::size_t c = 0; c < 4; ++c) {
      const nlohmann::json& e = data.at("channels").at(track.first + c);
      ASSERT_EQ(e.at("name"), component_name(track.name, c));
      EXPECT_EQ(e.at("rotation").at("track"), track.name);
      EXPECT_EQ(e.at("rotation").at("component"), c);
      EXPECT_TRUE(e.at("handles").empty());
      const auto k = static_cast<glm::length_t>(c);
      const nlohmann::json& values = e.at("values");
      for (std::size_t i = 0; i < values.size(); ++i) {
        const double t = ((k0 + static_cast<double>(i)) * num) / den;
        const double s = r.sign(t);
        EXPECT_NEAR(number(values[i]), s * normalised(l.channels, track, t, false)[c], 1e-15);
        EXPECT_NEAR(number(e.at("slopes")[i]), r.evaluate(t).slope[k],
                    1e-8 * std::max(1.0, std::abs(r.evaluate(t).slope[k])));
        ++checked;
      }
      for (std::size_t j = 0; j < specials.size(); ++j) {
        EXPECT_NEAR(number(e.at("sv")[j]),
                    r.sign(specials[j]) * normalised(l.channels, track, specials[j], false)[c],
                    1e-15);
      }
      for (const nlohmann::json& left : e.at("left")) {
        const double t = specials.at(left.at(0).get<std::size_t>());
        EXPECT_NEAR(number(left.at(1)), r.sign(t, true) * normalised(l.channels, track, t, true)[c],
                    1e-15);
      }
      const std::vector<double> keys = e.at("keys");
      for (std::size_t i = 0; i + 1 < keys.size(); i += 2) {
        EXPECT_NEAR(keys[i + 1], r.sign(keys[i]) * normalised(l.channels, track, keys[i], false)[c],
                    1e-15);
      }
    }
  }
  EXPECT_GT(checked, 1000u);
  // Not given the tracks: the stored components, as before.
  ViewOptions bare = o;
  bare.tracks.clear();
  const nlohmann::json raw = page_data(view_html(l.channels, bare));
  for (const nlohmann::json& e : raw.at("channels")) EXPECT_FALSE(e.contains("rotation"));
}

// The view's Euler entries: for every quaternion track and rotation order, three angles in
// degrees whose rotation (euler_to_quat, checked against the matrix product in
// tests/io/gltf_export_test.cpp) is the normalised quaternion computed here, continuous along
// the grid (no ±360° or branch jumps), listed after the channels.
TEST(ViewRotation, EulerEntriesComposeToTheRotation) {
  for (const char* sample : {"robot_arm.glb", "tracks.json"}) {
    SCOPED_TRACE(sample);
    const Loaded l = load(sample);
    ViewOptions o;
    o.duration = l.scene.duration;
    o.tracks = l.scene.tracks;
    o.track_channels = l.channels;
    const nlohmann::json data = page_data(view_html(l.channels, o));
    const nlohmann::json& g = data.at("grid");
    const double k0 = g.at("k0"), num = g.at("num"), den = g.at("den");
    const nlohmann::json& entries = data.at("channels");
    const std::vector<Track> tracks = quaternion_tracks(l.scene);
    ASSERT_EQ(entries.size(), l.channels.size() + tracks.size() * 6 * 3);
    std::size_t e = l.channels.size();
    for (const Track& track : tracks) {
      for (std::size_t order = 0; order < std::size(kRotationOrderNames); ++order) {
        const std::string_view name = kRotationOrderNames[order];
        const nlohmann::json* axis[3];
        for (std::size_t a = 0; a < 3; ++a, ++e) {
          axis[a] = &entries.at(e);
          EXPECT_EQ(axis[a]->at("name"), track.name + ".euler_" + std::string(name) + "." +
                                             std::string(kComponentNames[a]));
          EXPECT_EQ(axis[a]->at("unit"), "deg");
          EXPECT_EQ(axis[a]->at("euler").at("track"), track.name);
          EXPECT_EQ(axis[a]->at("euler").at("order"), name);
          EXPECT_EQ(axis[a]->at("euler").at("axis"), a);
        }
        const std::size_t n = axis[0]->at("values").size();
        double worst_step = 0;
        for (std::size_t i = 0; i < n; ++i) {
          const double t = ((k0 + static_cast<double>(i)) * num) / den;
          glm::dvec3 radians;
          for (int a = 0; a < 3; ++a) {
            radians[a] = axis[a]->at("values")[i].get<double>() * std::numbers::pi / 180;
            if (i) {
              const double step = std::abs(axis[a]->at("values")[i].get<double>() -
                                           axis[a]->at("values")[i - 1].get<double>());
              worst_step = std::max(worst_step, step);
            }
          }
          const glm::dquat q = euler_to_quat(radians, static_cast<RotationOrder>(order));
          const Quat want = normalised(l.channels, track, t, false);
          const double d = q.x * want[0] + q.y * want[1] + q.z * want[2] + q.w * want[3];
          EXPECT_NEAR(std::abs(d), 1.0, 1e-12) << track.name << " " << name << " t = " << t;
        }
        EXPECT_LT(worst_step, 20.0) << track.name << " " << name;
      }
    }
  }
}

}  // namespace
}  // namespace animcurve
