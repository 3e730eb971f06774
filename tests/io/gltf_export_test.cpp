// Writing glTF 2.0 (export_gltf): keys glTF holds as they are come back exactly through the
// glTF reader (times and values as floats, STEP/LINEAR/CUBICSPLINE as written in the JSON);
// Euler angles compose like the rotation matrix products written out here, for all six
// orders; the baked walk cycle, evaluated with the specification's cubic spline formula
// written out here (normalised for rotations), stays within 1e-5 × (1 + range) of the exact
// curves at a dense set of float times; a jump becomes two keys one float step apart.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <unistd.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include <glm/gtc/quaternion.hpp>
#include <glm/mat3x3.hpp>

#include <animcurve/io/gltf.hpp>
#include <animcurve/io/scene.hpp>

namespace animcurve {
namespace {

const std::string kSamples = std::string(ANIMCURVE_SOURCE_DIR) + "/samples/";

// The smallest float ≥ t, and the float just below a float.
float float_at_or_after(double t) {
  float f = static_cast<float>(t);
  if (static_cast<double>(f) < t) f = std::nextafterf(f, std::numeric_limits<float>::infinity());
  return f;
}
float float_before(float f) { return std::nextafterf(f, -std::numeric_limits<float>::infinity()); }

std::string temp_path(const std::string& name) {
  return (std::filesystem::temp_directory_path() /
          ("animcurve-gltf-export-" + std::to_string(::getpid()) + "-" + name))
      .string();
}

void write_file(const std::string& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary);
  out << bytes;
}

struct Built {
  Scene scene;
  std::vector<Channel> channels;
};

Built build(const std::string& text) {
  SceneLoad load = load_scene_text(text, "test.json");
  EXPECT_TRUE(load.ok()) << (load.errors.empty() ? "" : load.errors.front().format());
  if (!load.ok()) return {};
  SceneChannels built = build_channels(*load.scene, "test.json");
  EXPECT_TRUE(built.ok()) << (built.errors.empty() ? "" : built.errors.front().format());
  return {*load.scene, built.channels};
}

GltfExport export_ok(const Built& b, bool binary, double tolerance = 1e-5) {
  GltfExportOptions options;
  options.binary = binary;
  options.tolerance = tolerance;
  options.generator = "animcurve test";
  GltfExport out = export_gltf(b.scene, b.channels, options);
  EXPECT_TRUE(out.ok()) << (out.errors.empty() ? "" : out.errors.front().message);
  return out;
}

// The written file read back through load_scene_file's glTF reader.
Scene read_back(const GltfExport& out, const std::string& name) {
  const std::string path = temp_path(name);
  write_file(path, out.bytes);
  SceneLoad load = load_scene_file(path, {}, GltfOptions{});
  std::filesystem::remove(path);
  EXPECT_TRUE(load.ok()) << (load.errors.empty() ? "" : load.errors.front().format());
  return load.ok() ? *load.scene : Scene{};
}

const ChannelSpec* spec_named(const Scene& s, const std::string& name) {
  for (const ChannelSpec& c : s.channels) {
    if (c.name == name) return &c;
  }
  return nullptr;
}

// ---- exact keys -----------------------------------------------------------------------

constexpr const char* kExactScene = R"({
  "animcurve": 2, "name": "exact", "duration": 2,
  "channels": [
    {"name": "a.translation", "type": "vec3", "keys": [
      {"t": 0, "v": [0, 1, 2], "interp": "linear"},
      {"t": 0.5, "v": [1, -1, 0.25], "interp": "linear"},
      {"t": 2, "v": [3, 0, 1.1]}]},
    {"name": "b.scale", "type": "vec3", "keys": [
      {"t": 0, "v": [1, 1, 1], "interp": "held"},
      {"t": 0.3, "v": [2, 2.5, 2], "interp": "held"},
      {"t": 1.25, "v": [0.5, 1, 3]}]},
    {"name": "c.translation", "type": "vec3", "keys": [
      {"t": 0, "v": [0, 0, 0], "interp": "hermite", "in": {"slope": [-1, 0.25, 5]},
       "out": {"slope": [1, 2, 3]}},
      {"t": 1, "v": [1, 0.5, -1], "interp": "hermite", "in": {"slope": [0, -1, 4]},
       "out": {"slope": [0.5, 0.7, 0.5]}},
      {"t": 2, "v": [2, 2, 2], "in": {"slope": [-2, 0, 1]}, "out": {"slope": [3, -0.5, 0]}}]},
    {"name": "d.rotation", "type": "quat", "keys": [
      {"t": 0, "v": [0, 0, 0, 1], "interp": "linear"},
      {"t": 1, "v": [0, 0.6, 0, 0.8], "interp": "linear"},
      {"t": 2, "v": [0.6, 0, 0, 0.8]}]}
  ]})";

struct ExpectedKey {
  double t;
  std::vector<double> v;
};

void expect_keys(const Scene& s, const std::string& track, const std::vector<std::string>& comps,
                 Interp interp, const std::vector<ExpectedKey>& keys) {
  for (std::size_t c = 0; c < comps.size(); ++c) {
    const ChannelSpec* spec = spec_named(s, track + "." + comps[c]);
    ASSERT_NE(spec, nullptr) << track << "." << comps[c];
    ASSERT_EQ(spec->keys.size(), keys.size()) << spec->name;
    for (std::size_t k = 0; k < keys.size(); ++k) {
      SCOPED_TRACE(spec->name + " key " + std::to_string(k));
      EXPECT_EQ(spec->keys[k].t, static_cast<double>(static_cast<float>(keys[k].t)));
      EXPECT_EQ(spec->keys[k].v, static_cast<double>(static_cast<float>(keys[k].v[c])));
      if (k + 1 < keys.size()) {
        EXPECT_EQ(spec->keys[k].interp, interp);
      }
    }
  }
}

TEST(GltfExport, KeysGltfHoldsComeBackExactly) {
  const Built b = build(kExactScene);
  const GltfExport out = export_ok(b, false);
  ASSERT_EQ(out.properties.size(), 4u);
  for (const GltfPropertyReport& p : out.properties) EXPECT_TRUE(p.exact) << p.node << p.path;
  EXPECT_TRUE(out.unmapped.empty());

  // The JSON: one sampler per property with the interpolation glTF names, min/max on every
  // input accessor, every node in scene 0.
  const nlohmann::json doc = nlohmann::json::parse(out.bytes);
  EXPECT_EQ(doc["asset"]["version"], "2.0");
  EXPECT_EQ(doc["asset"]["generator"], "animcurve test");
  ASSERT_EQ(doc["nodes"].size(), 4u);
  EXPECT_EQ(doc["scenes"][doc["scene"].get<int>()]["nodes"], nlohmann::json({0, 1, 2, 3}));
  const nlohmann::json& anim = doc["animations"][0];
  EXPECT_EQ(anim["name"], "exact");
  std::map<std::string, std::string> interpolation;
  for (const nlohmann::json& ch : anim["channels"]) {
    const nlohmann::json& sampler = anim["samplers"][ch["sampler"].get<int>()];
    const std::string node = doc["nodes"][ch["target"]["node"].get<int>()]["name"];
    interpolation[node + "." + ch["target"]["path"].get<std::string>()] = sampler["interpolation"];
    const nlohmann::json& input = doc["accessors"][sampler["input"].get<int>()];
    EXPECT_EQ(input["componentType"], 5126);
    ASSERT_TRUE(input.contains("min") && input.contains("max"));
    EXPECT_EQ(input["min"][0], 0.0);
  }
  EXPECT_EQ(interpolation["a.translation"], "LINEAR");
  EXPECT_EQ(interpolation["b.scale"], "STEP");
  EXPECT_EQ(interpolation["c.translation"], "CUBICSPLINE");
  EXPECT_EQ(interpolation["d.rotation"], "LINEAR");

  const Scene s = read_back(out, "exact.gltf");
  const std::vector<std::string> xyz = {"x", "y", "z"}, xyzw = {"x", "y", "z", "w"};
  expect_keys(s, "a.translation", xyz, Interp::linear,
              {{0, {0, 1, 2}}, {0.5, {1, -1, 0.25}}, {2, {3, 0, 1.1}}});
  // A held key's time is the first float at or after it, so the value changes at no float
  // time before the key.
  const double t03 = float_at_or_after(0.3);
  EXPECT_GE(t03, 0.3);
  expect_keys(s, "b.scale", xyz, Interp::held,
              {{0, {1, 1, 1}}, {t03, {2, 2.5, 2}}, {1.25, {0.5, 1, 3}}});
  expect_keys(s, "c.translation", xyz, Interp::hermite,
              {{0, {0, 0, 0}}, {1, {1, 0.5, -1}}, {2, {2, 2, 2}}});
  expect_keys(s, "d.rotation", xyzw, Interp::linear,
              {{0, {0, 0, 0, 1}}, {1, {0, 0.6, 0, 0.8}}, {2, {0.6, 0, 0, 0.8}}});
  // The hermite slopes, as CUBICSPLINE tangents.
  const double out0[] = {1, 2, 3}, in1[] = {0, -1, 4}, out1[] = {0.5, 0.7, 0.5}, in2[] = {-2, 0, 1};
  // And the tangents outside the keyed range glTF stores but never plays: the end keys' own.
  const double in0[] = {-1, 0.25, 5}, out2[] = {3, -0.5, 0};
  for (std::size_t c = 0; c < 3; ++c) {
    const ChannelSpec* spec = spec_named(s, "c.translation." + xyz[c]);
    ASSERT_NE(spec, nullptr);
    ASSERT_EQ(spec->keys.size(), 3u);
    EXPECT_EQ(spec->keys[0].out.slope, static_cast<double>(static_cast<float>(out0[c])));
    EXPECT_EQ(spec->keys[1].in.slope, static_cast<double>(static_cast<float>(in1[c])));
    EXPECT_EQ(spec->keys[1].out.slope, static_cast<double>(static_cast<float>(out1[c])));
    EXPECT_EQ(spec->keys[2].in.slope, static_cast<double>(static_cast<float>(in2[c])));
    EXPECT_EQ(spec->keys[0].in.slope, static_cast<double>(static_cast<float>(in0[c])));
    EXPECT_EQ(spec->keys[2].out.slope, static_cast<double>(static_cast<float>(out2[c])));
  }
}

// glTF requires LINEAR and STEP rotation keys of unit length (the Khronos validator allows
// 0.00769 for normalised-integer rounding). Slerp keys are normalised; a held key that near
// unit length is written as stored, one further off as its unit quaternion.
TEST(GltfExport, RotationKeysAreWrittenAsUnitQuaternions) {
  const Built b = build(R"({"animcurve": 2, "duration": 2, "channels": [
    {"name": "p.rotation", "type": "quat", "keys": [
      {"t": 0, "v": [0, 0, 0, 2], "interp": "linear"},
      {"t": 2, "v": [0.3, 0, 0, 0.4]}]},
    {"name": "q.rotation", "type": "quat", "keys": [
      {"t": 0, "v": [0, 0, 0, 2], "interp": "held"},
      {"t": 1, "v": [0, 0.6, 0, 0.803], "interp": "held"},
      {"t": 2, "v": [0.3, 0, 0, 0.4]}]}]})");
  const GltfExport out = export_ok(b, false);
  const Scene s = read_back(out, "unit.gltf");
  // |(0, 0, 0, 2)| = 2 and |(0.3, 0, 0, 0.4)| = 0.5: (0, 0, 0, 1) and (0.6, 0, 0, 0.8).
  // |(0, 0.6, 0, 0.803)| = 1.0024: kept.
  const std::vector<std::vector<double>> p = {{0, 0, 0, 1}, {0.6, 0, 0, 0.8}};
  const std::vector<std::vector<double>> q = {{0, 0, 0, 1}, {0, 0.6, 0, 0.803}, {0.6, 0, 0, 0.8}};
  for (const auto& [track, want] : {std::pair{"p.rotation", p}, std::pair{"q.rotation", q}}) {
    const char* comps[] = {"x", "y", "z", "w"};
    for (std::size_t c = 0; c < 4; ++c) {
      const ChannelSpec* spec = spec_named(s, std::string(track) + "." + comps[c]);
      ASSERT_NE(spec, nullptr) << track << comps[c];
      ASSERT_EQ(spec->keys.size(), want.size()) << track;
      for (std::size_t k = 0; k < want.size(); ++k) {
        EXPECT_NEAR(spec->keys[k].v, want[k][c], 1e-7) << track << "." << comps[c] << " key " << k;
      }
    }
  }
}

// Every LINEAR rotation key is written of unit length, the last one too (it ends the track's
// last slerp segment, whose keys are normalised only where a segment starts): the robot arm's
// wrist ends on a key stored 0.9999963 long.
TEST(GltfExport, EveryLinearRotationKeyOfTheRobotArmIsWrittenOfUnitLength) {
  SceneLoad load = load_scene_file(kSamples + "robot_arm.glb", {}, GltfOptions{});
  ASSERT_TRUE(load.ok());
  SceneChannels built = build_channels(*load.scene, "robot_arm.glb");
  ASSERT_TRUE(built.ok());
  const GltfExport out = export_ok({*load.scene, built.channels}, false);
  const nlohmann::json gltf = nlohmann::json::parse(out.bytes);
  const std::string uri = gltf.at("buffers").at(0).at("uri").get<std::string>();
  const std::string base64 = uri.substr(uri.find(',') + 1);
  std::string bytes;  // the embedded buffer, decoded
  int bits = 0;
  unsigned value = 0;
  for (char ch : base64) {
    const std::string_view alphabet =
        "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    const std::size_t d = alphabet.find(ch);
    if (d == std::string_view::npos) break;
    value = (value << 6) | static_cast<unsigned>(d);
    bits += 6;
    if (bits >= 8) {
      bits -= 8;
      bytes.push_back(static_cast<char>((value >> bits) & 0xff));
    }
  }
  std::size_t checked = 0;
  for (const auto& anim : gltf.at("animations")) {
    for (const auto& ch : anim.at("channels")) {
      if (ch.at("target").at("path") != "rotation") continue;
      const auto& sampler = anim.at("samplers").at(ch.at("sampler").get<std::size_t>());
      if (sampler.value("interpolation", "LINEAR") != "LINEAR") continue;
      const auto& acc = gltf.at("accessors").at(sampler.at("output").get<std::size_t>());
      const auto& view = gltf.at("bufferViews").at(acc.at("bufferView").get<std::size_t>());
      const std::size_t offset =
          view.value("byteOffset", std::size_t{0}) + acc.value("byteOffset", std::size_t{0});
      for (std::size_t k = 0; k < acc.at("count").get<std::size_t>(); ++k) {
        float q[4];
        std::memcpy(q, bytes.data() + offset + 16 * k, sizeof q);
        const double length = std::sqrt(double(q[0]) * q[0] + double(q[1]) * q[1] +
                                        double(q[2]) * q[2] + double(q[3]) * q[3]);
        EXPECT_NEAR(length, 1.0, 4e-7) << "key " << k << " of node " << ch.at("target").at("node");
        ++checked;
      }
    }
  }
  EXPECT_EQ(checked, 5u);  // the shoulder's three keys and the wrist's two
}

TEST(GltfExport, BinaryAndJsonHoldTheSameKeys) {
  const Built b = build(kExactScene);
  const GltfExport json = export_ok(b, false);
  const GltfExport glb = export_ok(b, true);
  ASSERT_GE(glb.bytes.size(), 12u);
  EXPECT_EQ(glb.bytes.substr(0, 4), "glTF");
  EXPECT_EQ(glb.bytes.size() % 4, 0u);
  const Scene a = read_back(json, "same.gltf");
  const Scene c = read_back(glb, "same.glb");
  ASSERT_EQ(a.channels.size(), c.channels.size());
  for (std::size_t i = 0; i < a.channels.size(); ++i) {
    ASSERT_EQ(a.channels[i].keys.size(), c.channels[i].keys.size());
    for (std::size_t k = 0; k < a.channels[i].keys.size(); ++k) {
      EXPECT_EQ(a.channels[i].keys[k].t, c.channels[i].keys[k].t);
      EXPECT_EQ(a.channels[i].keys[k].v, c.channels[i].keys[k].v);
    }
  }
}

// ---- Euler angles ---------------------------------------------------------------------

using Mat = std::array<std::array<double, 3>, 3>;

Mat multiply(const Mat& a, const Mat& b) {
  Mat m{};
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      for (int k = 0; k < 3; ++k) m[i][j] += a[i][k] * b[k][j];
    }
  }
  return m;
}

// The rotation matrix about one axis (right-handed, counter-clockwise looking down the axis).
Mat axis_matrix(int axis, double a) {
  const double c = std::cos(a), s = std::sin(a);
  if (axis == 0) return {{{1, 0, 0}, {0, c, -s}, {0, s, c}}};
  if (axis == 1) return {{{c, 0, s}, {0, 1, 0}, {-s, 0, c}}};
  return {{{c, -s, 0}, {s, c, 0}, {0, 0, 1}}};
}

// The rotation matrix of a unit quaternion.
Mat quat_matrix(const glm::dquat& q) {
  const double x = q.x, y = q.y, z = q.z, w = q.w;
  return {{{1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)},
           {2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)},
           {2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)}}};
}

TEST(GltfExport, EulerAnglesComposeLikeTheMatrixProductInEveryOrder) {
  const glm::dvec3 angle_sets[] = {{0.3, -1.1, 2.0}, {-2.5, 0.7, 0.1}, {1.5707963, 3.0, -0.4}};
  for (std::size_t o = 0; o < std::size(kRotationOrderNames); ++o) {
    const std::string_view name = kRotationOrderNames[o];
    const std::optional<RotationOrder> order = parse_rotation_order(name);
    ASSERT_TRUE(order);
    EXPECT_EQ(to_string(*order), name);
    for (const glm::dvec3& angles : angle_sets) {
      // "xyz" applies X first: the matrix is Rz · Ry · Rx (the first axis rightmost).
      const int first = name[0] - 'x', second = name[1] - 'x', third = name[2] - 'x';
      const Mat expected = multiply(
          axis_matrix(third, angles[third]),
          multiply(axis_matrix(second, angles[second]), axis_matrix(first, angles[first])));
      const glm::dquat q = euler_to_quat(angles, *order);
      EXPECT_NEAR(glm::length(q), 1.0, 1e-14);
      const Mat got = quat_matrix(q);
      for (int i = 0; i < 3; ++i) {
        for (int j = 0; j < 3; ++j) {
          EXPECT_NEAR(got[i][j], expected[i][j], 1e-13) << name << " " << i << j;
        }
      }
    }
  }
  EXPECT_FALSE(parse_rotation_order("xxy"));
}

TEST(GltfExport, TheRotationOrderChosenIsTheOneWritten) {
  // Angles that end at (30°, 60°, −45°) about x, y and z.
  const Built b = build(R"({"animcurve": 2, "duration": 1, "channels": [
    {"name": "n.rotate_x", "keys": [{"t": 0, "v": 0, "interp": "linear"}, {"t": 1, "v": 30}]},
    {"name": "n.rotate_y", "keys": [{"t": 0, "v": 0, "interp": "linear"}, {"t": 1, "v": 60}]},
    {"name": "n.rotate_z", "keys": [{"t": 0, "v": 0, "interp": "linear"}, {"t": 1, "v": -45}]}]})");
  const double d = std::numbers::pi / 180;
  const double angles[] = {30 * d, 60 * d, -45 * d};
  for (std::size_t o = 0; o < std::size(kRotationOrderNames); ++o) {
    const std::string_view name = kRotationOrderNames[o];
    GltfExportOptions options;
    options.rotation_order = *parse_rotation_order(name);
    const GltfExport out = export_gltf(b.scene, b.channels, options);
    ASSERT_TRUE(out.ok());
    const Scene s = read_back(out, std::string(name) + ".glb");
    glm::dquat q;
    const char* comps[] = {"x", "y", "z", "w"};
    for (int c = 0; c < 4; ++c) {
      const ChannelSpec* spec = spec_named(s, std::string("n.rotation.") + comps[c]);
      ASSERT_NE(spec, nullptr);
      q[c] = spec->keys.back().v;
    }
    const int first = name[0] - 'x', second = name[1] - 'x', third = name[2] - 'x';
    const Mat expected =
        multiply(axis_matrix(third, angles[third]),
                 multiply(axis_matrix(second, angles[second]), axis_matrix(first, angles[first])));
    const Mat got = quat_matrix(glm::normalize(q));
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 3; ++j) EXPECT_NEAR(got[i][j], expected[i][j], 1e-6) << name;
    }
  }
}

TEST(GltfExport, EulerUnitsComeFromTheScenesExtras) {
  for (const char* unit : {"degrees", "radians"}) {
    const double quarter = std::string(unit) == "degrees" ? 90.0 : std::numbers::pi / 2;
    const Built b = build(std::string(R"({"animcurve": 2, "duration": 1, "channels": [
      {"name": "n.rotate_z", "keys": [{"t": 0, "v": 0, "interp": "linear"},
                                      {"t": 1, "v": )") +
                          std::to_string(quarter) + R"(}]}],
      "extras": {"units": {"rotate": ")" +
                          unit + R"("}}})");
    const GltfExport out = export_ok(b, true);
    const Scene s = read_back(out, std::string(unit) + ".glb");
    // 90° about z at the end: (0, 0, sin 45°, cos 45°).
    const double expected[] = {0, 0, std::sqrt(0.5), std::sqrt(0.5)};
    const char* comps[] = {"x", "y", "z", "w"};
    for (int c = 0; c < 4; ++c) {
      const ChannelSpec* spec = spec_named(s, std::string("n.rotation.") + comps[c]);
      ASSERT_NE(spec, nullptr);
      EXPECT_NEAR(spec->keys.back().v, expected[c], 1e-6) << unit << comps[c];
      EXPECT_NEAR(spec->keys.front().v, c == 3 ? 1.0 : 0.0, 1e-7);
    }
  }
  // A unit that is neither is refused.
  const Built bad = build(R"({"animcurve": 2, "duration": 1, "channels": [
      {"name": "n.rotate_z", "keys": [{"t": 0, "v": 0}, {"t": 1, "v": 1}]}],
      "extras": {"units": {"rotate": "turns"}}})");
  const GltfExport out = export_gltf(bad.scene, bad.channels, {});
  ASSERT_FALSE(out.ok());
  EXPECT_NE(out.errors.front().message.find("turns"), std::string::npos)
      << out.errors.front().message;
  EXPECT_EQ(out.errors.front().kind, ErrorKind::unsupported);
  EXPECT_TRUE(out.bytes.empty());
}

// ---- the baked walk cycle -----------------------------------------------------------

// A track of the read-back scene: per key its time, value, in- and out-slopes.
struct ReadTrack {
  std::vector<double> t;
  std::vector<std::vector<double>> v, in, out;
};

ReadTrack read_track(const Scene& s, const std::string& name, std::size_t n) {
  static const char* comps[] = {"x", "y", "z", "w"};
  ReadTrack r;
  for (std::size_t c = 0; c < n; ++c) {
    const ChannelSpec* spec = spec_named(s, name + "." + comps[c]);
    EXPECT_NE(spec, nullptr) << name;
    if (spec == nullptr) return {};
    if (c == 0) {
      for (const Key& k : spec->keys) r.t.push_back(k.t);
      r.v.assign(r.t.size(), std::vector<double>(n));
      r.in = r.out = r.v;
    }
    for (std::size_t k = 0; k < spec->keys.size() && k < r.t.size(); ++k) {
      EXPECT_EQ(spec->keys[k].interp, k + 1 < r.t.size() ? Interp::hermite : spec->keys[k].interp);
      r.v[k][c] = spec->keys[k].v;
      r.in[k][c] = spec->keys[k].in.slope;
      r.out[k][c] = spec->keys[k].out.slope;
    }
  }
  return r;
}

// The specification's cubic spline (Appendix C): p(s) = (2s³ − 3s² + 1) v_k +
// t_d (s³ − 2s² + s) b_k + (−2s³ + 3s²) v_k+1 + t_d (s³ − s²) a_k+1, clamped outside the keys.
std::vector<double> cubic_spline(const ReadTrack& r, double x) {
  if (x <= r.t.front()) return r.v.front();
  if (x >= r.t.back()) return r.v.back();
  std::size_t k = 0;
  while (r.t[k + 1] <= x) ++k;
  const double td = r.t[k + 1] - r.t[k], s = (x - r.t[k]) / td;
  const double s2 = s * s, s3 = s2 * s;
  std::vector<double> p(r.v[k].size());
  for (std::size_t c = 0; c < p.size(); ++c) {
    p[c] = (2 * s3 - 3 * s2 + 1) * r.v[k][c] + td * (s3 - 2 * s2 + s) * r.out[k][c] +
           (-2 * s3 + 3 * s2) * r.v[k + 1][c] + td * (s3 - s2) * r.in[k + 1][c];
  }
  return p;
}

double value_of(const LoadedChannels& lc, const std::string& name, double x, double L,
                double fallback) {
  const std::optional<std::size_t> i = lc.index_of(name);
  if (!i) return fallback;
  const Channel& c = lc.channels[*i];
  return x < L ? c.evaluate(x).value : c.evaluate_left(L).value;  // the loop ends at L
}

TEST(GltfExport, TheBakedWalkCycleStaysWithinTheToleranceAtFloatTimes) {
  const LoadedChannels lc = load_channels(kSamples + "walk_cycle.json");
  ASSERT_TRUE(lc.ok());
  const double L = lc.scene->duration;
  ASSERT_TRUE(lc.scene->loop);
  Built b{*lc.scene, lc.channels};
  const GltfExport out = export_ok(b, true);
  EXPECT_EQ(out.unmapped, (std::vector<std::string>{"foot_l.contact", "foot_r.contact"}));
  for (const GltfPropertyReport& p : out.properties) {
    EXPECT_FALSE(p.exact) << p.node;  // the walk cycle's channels wrap: baked
    EXPECT_LE(p.relative_deviation, 1e-5) << p.node << "." << p.path;
  }
  const Scene s = read_back(out, "walk.glb");

  // Dense float times over [0, L] and the float neighbours of every written key.
  std::vector<float> times;
  for (int i = 0; i <= 6000; ++i) times.push_back(static_cast<float>(L * i / 6000));
  const std::vector<std::string> nodes = {"hips",       "spine",      "thigh_l", "thigh_r",
                                          "knee_l",     "knee_r",     "ankle_l", "ankle_r",
                                          "shoulder_l", "shoulder_r", "elbow_l", "elbow_r"};
  std::size_t checked = 0;
  for (const std::string& node : nodes) {
    for (const bool rotation : {false, true}) {
      const std::string track = node + (rotation ? ".rotation" : ".translation");
      if (spec_named(s, track + ".x") == nullptr) continue;
      SCOPED_TRACE(track);
      const std::size_t n = rotation ? 4 : 3;
      const ReadTrack r = read_track(s, track, n);
      ASSERT_FALSE(r.t.empty());
      std::vector<float> at = times;
      for (double t : r.t) {
        at.push_back(static_cast<float>(t));
        at.push_back(std::nextafterf(static_cast<float>(t), 2.0f));
        at.push_back(float_before(static_cast<float>(t)));
      }
      std::vector<std::vector<double>> exact, gltf;
      for (float xf : at) {
        const double x = xf;
        if (x < 0 || x > r.t.back()) continue;
        std::vector<double> e(n);
        if (rotation) {
          const double d = std::numbers::pi / 180;  // the walk cycle's angles are in degrees
          const glm::dquat qx =
              glm::angleAxis(d * value_of(lc, node + ".rotate_x", x, L, 0), glm::dvec3(1, 0, 0));
          const glm::dquat qy =
              glm::angleAxis(d * value_of(lc, node + ".rotate_y", x, L, 0), glm::dvec3(0, 1, 0));
          const glm::dquat qz =
              glm::angleAxis(d * value_of(lc, node + ".rotate_z", x, L, 0), glm::dvec3(0, 0, 1));
          const glm::dquat q = qz * qy * qx;  // xyz: X applied first
          e = {q.x, q.y, q.z, q.w};
        } else {
          e = {value_of(lc, node + ".translate_x", x, L, 0),
               value_of(lc, node + ".translate_y", x, L, 0),
               value_of(lc, node + ".translate_z", x, L, 0)};
        }
        std::vector<double> g = cubic_spline(r, x);
        if (rotation) {
          double len = 0;
          for (double c : g) len += c * c;
          len = std::sqrt(len);
          for (double& c : g) c /= len;
          // q and −q are one rotation: compare with the sign closest to the exact one.
          double dot = 0;
          for (std::size_t c = 0; c < n; ++c) dot += g[c] * e[c];
          if (dot < 0) {
            for (double& c : g) c = -c;
          }
        }
        exact.push_back(e);
        gltf.push_back(g);
      }
      double range = 0;
      for (std::size_t c = 0; c < n; ++c) {
        double lo = exact[0][c], hi = exact[0][c];
        for (const std::vector<double>& e : exact) {
          // Sign-align the exact rotations with the first one for the range.
          double dot = 0;
          for (std::size_t k = 0; k < n; ++k) dot += e[k] * exact[0][k];
          const double v = rotation && dot < 0 ? -e[c] : e[c];
          lo = std::min(lo, v);
          hi = std::max(hi, v);
        }
        range = std::max(range, hi - lo);
      }
      double worst = 0;
      for (std::size_t i = 0; i < exact.size(); ++i) {
        for (std::size_t c = 0; c < n; ++c)
          worst = std::max(worst, std::abs(gltf[i][c] - exact[i][c]));
      }
      EXPECT_LE(worst, 1e-5 * (1 + range)) << "range " << range;
      ++checked;
    }
  }
  EXPECT_EQ(checked, 13u);  // hips' translation and twelve rotations
}

// ---- jumps ----------------------------------------------------------------------------

TEST(GltfExport, AJumpBecomesTwoKeysOneFloatStepApart) {
  const Built b = build(R"({"animcurve": 2, "duration": 1, "channels": [
    {"name": "j.translation", "type": "vec3", "keys": [
      {"t": 0, "v": [0, 0, 0], "interp": "linear"},
      {"t": 0.4, "v": [1, 1, 1], "interp": "held"},
      {"t": 0.7, "v": [2, 2, 2], "interp": "linear"},
      {"t": 1, "v": [3, 3, 3]}]},
    {"name": "k.translation", "type": "vec3", "keys": [
      {"t": 0, "v": [0, 0, 0], "interp": "linear"},
      {"t": 0.5, "v_in": [1, 1, 1], "v": [5, 5, 5], "interp": "linear"},
      {"t": 1, "v": [6, 6, 6]}]}]})");
  const GltfExport out = export_ok(b, false);
  ASSERT_EQ(out.properties.size(), 2u);
  // A held segment inside a linear track, and a dual-valued key.
  EXPECT_EQ(out.properties[0].jumps, std::vector<double>{0.7});
  EXPECT_EQ(out.properties[1].jumps, std::vector<double>{0.5});
  for (const GltfPropertyReport& p : out.properties) {
    EXPECT_FALSE(p.exact);
    EXPECT_EQ(p.interpolation, "CUBICSPLINE");
    EXPECT_LE(p.relative_deviation, 1e-5);
  }
  const Scene s = read_back(out, "jump.gltf");
  struct Case {
    std::string track;
    double t, before, after;
  };
  // The left key holds the value just before the jump, the right one the value from it on.
  for (const Case& c :
       {Case{"j.translation", 0.7, 1.0, 2.0}, Case{"k.translation", 0.5, 1.0, 5.0}}) {
    SCOPED_TRACE(c.track);
    const float right = float_at_or_after(c.t);
    const float left = float_before(right);
    for (const char* comp : {"x", "y", "z"}) {
      const ChannelSpec* spec = spec_named(s, c.track + "." + comp);
      ASSERT_NE(spec, nullptr);
      std::size_t k = 0;
      while (k < spec->keys.size() && spec->keys[k].t != static_cast<double>(left)) ++k;
      ASSERT_LT(k + 1, spec->keys.size()) << "no key at " << left;
      EXPECT_EQ(spec->keys[k + 1].t, static_cast<double>(right));
      EXPECT_NEAR(spec->keys[k].v, c.before, 1e-6);
      EXPECT_NEAR(spec->keys[k + 1].v, c.after, 1e-6);
    }
  }
}

TEST(GltfExport, ChannelsWithoutANodePropertyAreListed) {
  const Built b = build(R"({"animcurve": 2, "duration": 1, "channels": [
    {"name": "n.translate_y", "keys": [{"t": 0, "v": 0, "interp": "linear"}, {"t": 1, "v": 2}]},
    {"name": "n.visibility", "keys": [{"t": 0, "v": 1}]},
    {"name": "m.weights.0", "keys": [{"t": 0, "v": 0}, {"t": 1, "v": 1}]},
    {"name": "loose", "keys": [{"t": 0, "v": 0}]}]})");
  const GltfExport out = export_ok(b, false);
  EXPECT_EQ(out.unmapped, (std::vector<std::string>{"n.visibility", "loose"}));
  EXPECT_EQ(out.weights, std::vector<std::string>{"m.weights.0"});
  ASSERT_EQ(out.properties.size(), 1u);
  // One scalar channel of a translation: its missing components are 0, and a linear
  // channel within [0, L] is exact.
  EXPECT_TRUE(out.properties[0].exact);
  const Scene s = read_back(out, "loose.gltf");
  ASSERT_NE(spec_named(s, "n.translation.y"), nullptr);
  EXPECT_EQ(spec_named(s, "n.translation.y")->keys.back().v, 2.0);
  EXPECT_EQ(spec_named(s, "n.translation.x")->keys.back().v, 0.0);

  const Built none = build(R"({"animcurve": 2, "duration": 1, "channels": [
    {"name": "loose", "keys": [{"t": 0, "v": 0}]}]})");
  const GltfExport nothing = export_gltf(none.scene, none.channels, {});
  EXPECT_FALSE(nothing.ok());
}

// What export_gltf refuses comes back as located errors of io's one type, each of its kind.
TEST(GltfExport, EachRefusalIsASceneErrorOfItsKind) {
  const auto only_error = [](const GltfExport& out) {
    EXPECT_FALSE(out.ok());
    EXPECT_TRUE(out.bytes.empty());
    EXPECT_EQ(out.errors.size(), 1u);
    return out.errors.empty() ? SceneError{} : out.errors.front();
  };
  const Built twice = build(R"({"animcurve": 2, "duration": 1, "channels": [
      {"name": "n.translation", "type": "vec3", "keys": [{"t": 0, "v": [0, 0, 0]}]},
      {"name": "n.translate_x", "keys": [{"t": 0, "v": 1}]}]})");
  SceneError e = only_error(export_gltf(twice.scene, twice.channels, {}));
  EXPECT_EQ(e.kind, ErrorKind::duplicate);
  EXPECT_NE(e.message.find("both animate the translation of node n"), std::string::npos)
      << e.message;

  const Built none = build(R"({"animcurve": 2, "duration": 1, "channels": [
      {"name": "loose", "keys": [{"t": 0, "v": 1}]}]})");
  e = only_error(export_gltf(none.scene, none.channels, {}));
  EXPECT_EQ(e.kind, ErrorKind::missing);
  EXPECT_EQ(none.channels.size(), 1u);

  e = only_error(export_gltf(none.scene, {}, {}));
  EXPECT_EQ(e.kind, ErrorKind::mismatch);

  GltfExportOptions negative;
  negative.tolerance = -1;
  e = only_error(export_gltf(none.scene, none.channels, negative));
  EXPECT_EQ(e.kind, ErrorKind::range);

  Built long_scene = none;
  long_scene.scene.duration = 1e39;  // beyond float: no key time can hold it
  e = only_error(export_gltf(long_scene.scene, long_scene.channels, {}));
  EXPECT_EQ(e.kind, ErrorKind::range);
  EXPECT_EQ(e.pointer, "/duration");
  EXPECT_EQ(e.file, "");
}

TEST(GltfExport, ValuesBeyondFloatsRangeAreRefusedNotWrittenAsInfinity) {
  const Built b = build(R"({"animcurve": 2, "duration": 1, "channels": [
    {"name": "far.translation", "type": "vec3", "keys": [
      {"t": 0, "v": [0, 0, 0], "interp": "linear"}, {"t": 1, "v": [1e39, 0, 0]}]}]})");
  const GltfExport out = export_gltf(b.scene, b.channels, {});
  ASSERT_FALSE(out.ok());
  EXPECT_NE(out.errors.front().message.find("float's range"), std::string::npos)
      << out.errors.front().message;
  EXPECT_EQ(out.errors.front().kind, ErrorKind::range);
  EXPECT_TRUE(out.bytes.empty());
}

}  // namespace
}  // namespace animcurve
