// Reading glTF 2.0 animations: the samples written by scripts/make-gltf-samples load into the
// tracks, names, key times and values that script wrote (numbers restated here, normalised
// integers converted by the specification's formulas written out below), the three storage
// forms (.gltf + .bin, data URI, .glb) give the same scene, every file of tests/data/bad-gltf
// is refused at its glTF JSON pointer, and the values evaluated from the built channels are
// the specification's STEP, LINEAR, slerp and CUBICSPLINE formulas computed here.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <numbers>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <animcurve/channels/track.hpp>
#include <animcurve/io/scene.hpp>

#include "../../io/src/gltf.hpp"

namespace animcurve {
namespace {

const std::string kRoot = std::string(ANIMCURVE_SOURCE_DIR);
const std::string kSamples = kRoot + "/samples/";
const std::string kData = kRoot + "/tests/data/gltf/";
const std::string kBad = kRoot + "/tests/data/bad-gltf/";

std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

std::string all_errors(const std::vector<SceneError>& errors) {
  std::string out;
  for (const SceneError& e : errors) out += e.format() + "\n";
  return out;
}

Scene load_ok(const std::string& path, const GltfOptions& options = {}) {
  SceneLoad load = load_scene_file(path, {}, options);
  EXPECT_TRUE(load.ok()) << all_errors(load.errors);
  return load.ok() ? *load.scene : Scene{};
}

// glTF stores floats: the expected numbers as the file holds them.
double f32(double v) { return static_cast<float>(v); }
// The specification's conversion of a normalised signed short: max(c / 32767.0, -1.0).
double snorm16(int c) { return std::max(c / 32767.0, -1.0); }
// ... and of a normalised unsigned byte: c / 255.0.
double unorm8(int c) { return c / 255.0; }

constexpr double kS = 0.70710678;  // the generator's sin 45°

const Track* find_track(const Scene& scene, const std::string& name) {
  for (const Track& t : scene.tracks) {
    if (t.name == name) return &t;
  }
  return nullptr;
}

// The keys of a track's component j: (t, v) pairs.
void expect_keys(const Scene& scene, const std::string& track, std::size_t component,
                 const std::vector<double>& times, const std::vector<double>& values,
                 Interp interp) {
  const Track* t = find_track(scene, track);
  ASSERT_NE(t, nullptr) << track;
  const ChannelSpec& spec = scene.channels[t->first + component];
  EXPECT_EQ(spec.name, component_name(track, component));
  ASSERT_EQ(spec.keys.size(), times.size()) << spec.name;
  for (std::size_t k = 0; k < times.size(); ++k) {
    EXPECT_EQ(spec.keys[k].t, times[k]) << spec.name << " key " << k;
    EXPECT_EQ(spec.keys[k].v, values[k]) << spec.name << " key " << k;
    EXPECT_EQ(spec.keys[k].interp, interp) << spec.name << " key " << k;
  }
  EXPECT_EQ(spec.pre, Extrapolation::hold);
  EXPECT_EQ(spec.post, Extrapolation::hold);
  EXPECT_FALSE(spec.wrap);
}

TEST(Gltf, RobotArmTracksNamesAndTypes) {
  const Scene scene = load_ok(kSamples + "robot_arm.gltf");
  EXPECT_EQ(scene.version, 2);
  EXPECT_EQ(scene.name, "wave");
  EXPECT_EQ(scene.duration, 2.0);  // the last key time of the animation
  EXPECT_EQ(scene.fps, 30.0);
  EXPECT_FALSE(scene.loop);
  const std::vector<std::pair<std::string, ValueType>> expected = {
      {"base.translation", ValueType::vec3}, {"shoulder.rotation", ValueType::quat},
      {"elbow.rotation", ValueType::quat},   {"wrist.rotation", ValueType::quat},
      {"gripper.scale", ValueType::vec3},    {"tool.translation", ValueType::vec3}};
  ASSERT_EQ(scene.tracks.size(), expected.size());
  std::size_t first = 0;
  for (std::size_t i = 0; i < expected.size(); ++i) {
    EXPECT_EQ(scene.tracks[i].name, expected[i].first);
    EXPECT_EQ(scene.tracks[i].type, expected[i].second);
    EXPECT_EQ(scene.tracks[i].first, first);
    first += component_count(expected[i].second);
  }
  EXPECT_EQ(scene.channels.size(), first);
}

TEST(Gltf, RobotArmKeysExactly) {
  const Scene scene = load_ok(kSamples + "robot_arm.gltf");
  // base: LINEAR translation; element 1 of the dense (5, 5, 5) replaced by the sparse (1, 2, 0).
  const std::vector<double> t3 = {0.0, 1.0, 2.0};
  expect_keys(scene, "base.translation", 0, t3, {0, 1, 1}, Interp::linear);
  expect_keys(scene, "base.translation", 1, t3, {0, 2, 2}, Interp::linear);
  expect_keys(scene, "base.translation", 2, t3, {0, 0, 3}, Interp::linear);
  // shoulder: LINEAR rotation, the third key stored negated.
  expect_keys(scene, "shoulder.rotation", 0, t3, {0, 0, 0}, Interp::linear);
  expect_keys(scene, "shoulder.rotation", 2, t3, {0, f32(kS), f32(-0.92387953)}, Interp::linear);
  expect_keys(scene, "shoulder.rotation", 3, t3, {1, f32(kS), f32(-0.38268343)}, Interp::linear);
  // wrist: normalised shorts (0, 0, 0, 32767) and (15728, -19660, 0, 20971).
  const std::vector<double> t2 = {0.0, 1.0};
  expect_keys(scene, "wrist.rotation", 0, t2, {snorm16(0), snorm16(15728)}, Interp::linear);
  expect_keys(scene, "wrist.rotation", 1, t2, {snorm16(0), snorm16(-19660)}, Interp::linear);
  expect_keys(scene, "wrist.rotation", 2, t2, {snorm16(0), snorm16(0)}, Interp::linear);
  expect_keys(scene, "wrist.rotation", 3, t2, {snorm16(32767), snorm16(20971)}, Interp::linear);
  EXPECT_EQ(snorm16(32767), 1.0);
  // gripper: STEP scale.
  expect_keys(scene, "gripper.scale", 0, t3, {1, 2, 0.5}, Interp::held);
  expect_keys(scene, "gripper.scale", 2, t3, {1, 2, 0.5}, Interp::held);
  // elbow: CUBICSPLINE rotation; tangents are the keys' given slopes per second.
  const std::vector<double> te = {0.0, 1.5};
  expect_keys(scene, "elbow.rotation", 0, te, {0, 0.5}, Interp::hermite);
  expect_keys(scene, "elbow.rotation", 3, te, {1, 0.5}, Interp::hermite);
  const Track* elbow = find_track(scene, "elbow.rotation");
  ASSERT_NE(elbow, nullptr);
  const double in0[] = {0.1, 0.2, 0.3, 0.4}, out0[] = {0.5, 0, 0, 0};
  const double in1[] = {0.25, 0, 0, -0.25}, out1[] = {0.6, 0.7, 0.8, 0.9};
  for (std::size_t c = 0; c < 4; ++c) {
    const ChannelSpec& spec = scene.channels[elbow->first + c];
    for (const Key& k : spec.keys) {
      EXPECT_EQ(k.in.rule, TangentRule::given);
      EXPECT_EQ(k.out.rule, TangentRule::given);
      EXPECT_FALSE(k.in.width.has_value());
      EXPECT_FALSE(k.out.width.has_value());
    }
    EXPECT_EQ(spec.keys[0].in.slope, f32(in0[c]));
    EXPECT_EQ(spec.keys[0].out.slope, f32(out0[c]));
    EXPECT_EQ(spec.keys[1].in.slope, f32(in1[c]));
    EXPECT_EQ(spec.keys[1].out.slope, f32(out1[c]));
  }
  // tool: CUBICSPLINE translation.
  expect_keys(scene, "tool.translation", 0, {0.0, 2.0}, {0, 1}, Interp::hermite);
  const Track* tool = find_track(scene, "tool.translation");
  ASSERT_NE(tool, nullptr);
  EXPECT_EQ(scene.channels[tool->first + 2].keys[0].out.slope, 0.5);
  EXPECT_EQ(scene.channels[tool->first + 1].keys[1].in.slope, -1.0);
}

// Everything a scene's specs say, compared field by field.
void expect_same(const Scene& a, const Scene& b) {
  ASSERT_EQ(a.channels.size(), b.channels.size());
  ASSERT_EQ(a.tracks.size(), b.tracks.size());
  EXPECT_EQ(a.duration, b.duration);
  EXPECT_EQ(a.name, b.name);
  for (std::size_t i = 0; i < a.tracks.size(); ++i) {
    EXPECT_EQ(a.tracks[i].name, b.tracks[i].name);
    EXPECT_EQ(a.tracks[i].type, b.tracks[i].type);
    EXPECT_EQ(a.tracks[i].first, b.tracks[i].first);
  }
  for (std::size_t i = 0; i < a.channels.size(); ++i) {
    const ChannelSpec &x = a.channels[i], &y = b.channels[i];
    EXPECT_EQ(x.name, y.name);
    ASSERT_EQ(x.keys.size(), y.keys.size());
    for (std::size_t k = 0; k < x.keys.size(); ++k) {
      EXPECT_EQ(x.keys[k].t, y.keys[k].t);
      EXPECT_EQ(x.keys[k].v, y.keys[k].v);
      EXPECT_EQ(x.keys[k].interp, y.keys[k].interp);
      EXPECT_EQ(x.keys[k].in.slope, y.keys[k].in.slope);
      EXPECT_EQ(x.keys[k].out.slope, y.keys[k].out.slope);
    }
  }
}

TEST(Gltf, ExternalBinDataUriAndGlbAreTheSameScene) {
  const Scene external = load_ok(kSamples + "robot_arm.gltf");
  expect_same(external, load_ok(kData + "robot_arm_embedded.gltf"));
  expect_same(external, load_ok(kSamples + "robot_arm.glb"));
}

TEST(Gltf, RecognisedByContentNotName) {
  // The .glb's bytes under a .json name load as glTF.
  expect_same(load_ok(kSamples + "robot_arm.gltf"), load_ok(kData + "robot_arm_glb.json"));
  using detail::looks_like_gltf;
  EXPECT_TRUE(looks_like_gltf(read_file(kSamples + "robot_arm.glb")));
  EXPECT_TRUE(looks_like_gltf(read_file(kSamples + "robot_arm.gltf")));
  EXPECT_TRUE(looks_like_gltf(R"({"asset": {"version": "2.0"}})"));
  EXPECT_TRUE(looks_like_gltf("\xEF\xBB\xBF  {\"scenes\": [], \"asset\" : {}}"));
  EXPECT_TRUE(looks_like_gltf("glTF"));
  EXPECT_FALSE(looks_like_gltf(R"({"animcurve": 2, "channels": []})"));
  EXPECT_FALSE(looks_like_gltf(R"({"extras": {"asset": 1}, "channels": []})"));
  EXPECT_FALSE(looks_like_gltf(R"({"name": "asset", "channels": []})"));
  EXPECT_FALSE(looks_like_gltf(R"(["asset"])"));
  EXPECT_FALSE(looks_like_gltf(R"({"a": 1} {"asset": 1})"));
  EXPECT_FALSE(looks_like_gltf(""));
  EXPECT_FALSE(looks_like_gltf("glT"));
  EXPECT_FALSE(looks_like_gltf("{\"asset"));
  // A scene file still loads as a scene.
  const SceneLoad scene = load_scene_file(kSamples + "walk_cycle.json");
  if (std::filesystem::exists(kSamples + "walk_cycle.json")) {
    EXPECT_TRUE(scene.ok()) << all_errors(scene.errors);
  }
}

TEST(Gltf, NodeNamesWeightsAndAnimationChoice) {
  // The first animation by default.
  const Scene other = load_ok(kData + "names_weights.gltf");
  EXPECT_EQ(other.name, "other");
  ASSERT_EQ(other.tracks.size(), 1u);
  EXPECT_EQ(other.tracks[0].name, "arm.translation");
  // By name, and by index.
  const Scene all = load_ok(kData + "names_weights.gltf", {"all"});
  expect_same(all, load_ok(kData + "names_weights.gltf", {"1"}));
  EXPECT_EQ(all.name, "all");
  std::vector<std::string> names;
  for (const ChannelSpec& s : all.channels) names.push_back(s.name);
  const std::vector<std::string> expected = {
      "node0.translation.x", "node0.translation.y", "node0.translation.z", "arm.scale.x",
      "arm.scale.y",         "arm.scale.z",         "arm#2.translation.x", "arm#2.translation.y",
      "arm#2.translation.z", "face.weights.0",      "face.weights.1"};
  EXPECT_EQ(names, expected);
  ASSERT_EQ(all.tracks.size(), 3u);  // the weights are float channels, not a track
  EXPECT_EQ(all.tracks[2].name, "arm#2.translation");
  // Weights: per key all targets, normalised unsigned bytes (0, 255) then (51, 102).
  const ChannelSpec& w0 = all.channels[9];
  const ChannelSpec& w1 = all.channels[10];
  ASSERT_EQ(w0.keys.size(), 2u);
  ASSERT_EQ(w1.keys.size(), 2u);
  EXPECT_EQ(w0.keys[0].v, unorm8(0));
  EXPECT_EQ(w1.keys[0].v, unorm8(255));
  EXPECT_EQ(w0.keys[1].v, unorm8(51));
  EXPECT_EQ(w1.keys[1].v, unorm8(102));
  EXPECT_EQ(w0.keys[1].t, 0.5);
  EXPECT_EQ(all.duration, 1.0);
  // arm's scale: STEP keys read through a 16-byte stride, (1, 1, 1) then (2, 3, 4).
  EXPECT_EQ(all.channels[3].keys[0].v, 1.0);
  EXPECT_EQ(all.channels[3].keys[1].v, 2.0);
  EXPECT_EQ(all.channels[4].keys[1].v, 3.0);
  EXPECT_EQ(all.channels[5].keys[1].v, 4.0);
  EXPECT_EQ(all.channels[5].keys[1].interp, Interp::held);
  // arm#2's translation: a sparse accessor over zeros, element 1 replaced by (4, 5, 6).
  for (std::size_t c = 0; c < 3; ++c) {
    EXPECT_EQ(all.channels[6 + c].keys[0].v, 0.0);
    EXPECT_EQ(all.channels[6 + c].keys[1].v, 4.0 + static_cast<double>(c));
  }
  // node0's translation: LINEAR (the default interpolation) (0,0,0) → (1,2,3).
  EXPECT_EQ(all.channels[2].keys[1].v, 3.0);
  EXPECT_EQ(all.channels[2].keys[0].interp, Interp::linear);

  const SceneLoad missing = load_scene_file(kData + "names_weights.gltf", {}, {"nope"});
  ASSERT_FALSE(missing.ok());
  EXPECT_EQ(missing.errors[0].pointer, "/animations");
  EXPECT_NE(missing.errors[0].message.find("'all'"), std::string::npos)
      << missing.errors[0].message;
  const SceneLoad out_of_range = load_scene_file(kData + "names_weights.gltf", {}, {"2"});
  EXPECT_FALSE(out_of_range.ok());
}

// An animation the file does not have: the message lists the ones it has, by name and number,
// as the file's JSON holds them.
TEST(Gltf, AMissingAnimationListsTheFilesAnimations) {
  const nlohmann::json file = nlohmann::json::parse(read_file(kData + "names_weights.gltf"));
  std::string listed;
  for (std::size_t i = 0; i < file.at("animations").size(); ++i) {
    listed += (i ? ", '" : "'") + file["animations"][i].at("name").get<std::string>() + "' (" +
              std::to_string(i) + ")";
  }
  ASSERT_GE(file.at("animations").size(), 2u);
  for (const std::string wanted : {"nope", "2", "wave"}) {
    const SceneLoad missing = load_scene_file(kData + "names_weights.gltf", {}, {wanted});
    ASSERT_EQ(missing.errors.size(), 1u) << wanted;
    EXPECT_EQ(missing.errors[0].pointer, "/animations");
    EXPECT_EQ(missing.errors[0].message,
              "the file has no animation '" + wanted + "'; it has " + listed);
  }
}

// A file named .glb (or .gltf) that is not one is refused as "not a glTF file", not with the
// scene parser's complaint about its first byte; the glb magic followed by junk likewise.
TEST(Gltf, AFileThatIsNotGltfSaysSo) {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("animcurve-gltf-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  std::string random(256, '\0');
  unsigned state = 12345;
  for (char& c : random) {
    state = state * 1103515245u + 12345u;
    c = static_cast<char>((state >> 16) | 1);  // odd: never NUL
  }
  random[0] = '\x89';  // neither the magic's 'g' nor a JSON object's '{'
  const std::vector<std::pair<std::string, std::string>> files = {
      {"junk.glb", "glTFjunkjunkjunkjunk"},
      {"g.glb", "gxyz"},
      {"random.glb", random},
      {"empty.glb", ""},
      {"text.gltf", "glb? no"},
  };
  for (const auto& [name, bytes] : files) {
    const std::string path = (dir / name).string();
    {
      std::ofstream out(path, std::ios::binary);
      out << bytes;
    }
    const SceneLoad load = load_scene_file(path);
    ASSERT_FALSE(load.ok()) << name;
    ASSERT_FALSE(load.errors.empty()) << name;
    EXPECT_EQ(load.errors[0].message.rfind("not a glTF file: ", 0), 0u)
        << name << ": " << all_errors(load.errors);
    EXPECT_EQ(load.errors[0].kind, ErrorKind::syntax) << name;
  }
  // The message quotes the first bytes of a .glb that lacks the magic.
  const SceneLoad g = load_scene_file((dir / "g.glb").string());
  EXPECT_NE(g.errors[0].message.find("67 78 79 7A"), std::string::npos) << g.errors[0].message;
  std::filesystem::remove_all(dir);
}

struct BadCase {
  const char* file;
  const char* pointer;
  const char* fragment;
};

// Each file of tests/data/bad-gltf, its JSON pointer and a piece of its message.
const BadCase kBadCases[] = {
    {"truncated.glb", "", "truncated glb"},
    {"truncated_header.glb", "", "truncated glb"},
    {"bad_magic.glb", "", "neither the glb magic"},
    {"version_1.glb", "", "only version 2"},
    {"wrong_chunk_length.glb", "", "wrong glb chunk length"},
    {"wrong_bin_chunk_length.glb", "", "BIN chunk claims"},
    {"wrong_total_length.glb", "", "wrong glb length"},
    {"missing_buffer.gltf", "/bufferViews/1/buffer", "buffer 3 does not exist"},
    {"missing_bin_file.gltf", "/buffers/0/uri", "no such file"},
    {"uri_dotdot.gltf", "/buffers/0/uri", "climbs out"},
    {"uri_absolute.gltf", "/buffers/0/uri", "absolute path"},
    {"bad_data_uri.gltf", "/buffers/0/uri", "not valid base64"},
    {"output_count.gltf", "/animations/0/samplers/1/output", "expected 3"},
    {"accessor_out_of_range.gltf", "/accessors/3", "lie outside buffer view"},
    {"view_out_of_buffer.gltf", "/bufferViews/2", "lie outside buffer 0"},
    {"byte_stride_small.gltf", "/bufferViews/11/byteStride", "less than the 12-byte elements"},
    {"times_not_increasing.gltf", "/animations/0/samplers/1/input", "strictly increasing"},
    {"times_nan.gltf", "/animations/0/samplers/4/input", "must be finite"},
    {"time_negative.gltf", "/animations/0/samplers/0/input", "must not be negative"},
    {"zero_quaternion.gltf", "/animations/0/samplers/1/output", "zero length"},
    {"value_inf.gltf", "/animations/0/samplers/4/output", "must be finite"},
    {"cubic_count.gltf", "/animations/0/samplers/2/output", "expected 2"},
    {"cubic_count_short.gltf", "/animations/0/samplers/1/output", "× 3 for CUBICSPLINE"},
    {"cubic_one_key.gltf", "/animations/0/samplers/5/input", "at least two keys"},
    {"unknown_interpolation.gltf", "/animations/0/samplers/4/interpolation",
     "unknown interpolation 'SMOOTH'"},
    {"unknown_path.gltf", "/animations/0/channels/4/target/path", "unknown path 'colour'"},
    {"rotation_vec3.gltf", "/animations/0/samplers/1/output", "a rotation has 4 components"},
    {"wrong_component_type.gltf", "/animations/0/samplers/4/output", "scale values are FLOAT"},
    {"not_normalized.gltf", "/animations/0/samplers/3/output", "without \"normalized\": true"},
    {"input_not_float.gltf", "/animations/0/samplers/3/input", "SCALAR FLOAT"},
    {"sparse_index_out_of_range.gltf", "/accessors/1/sparse/indices",
     "not below the accessor's count"},
    {"duplicate_target.gltf", "/animations/0/channels/2/target", "animated by an earlier channel"},
    {"sampler_missing.gltf", "/animations/0/channels/0/sampler", "sampler 9 does not exist"},
    {"node_missing.gltf", "/animations/0/channels/0/target/node", "node 40 does not exist"},
    {"extension_required.gltf", "/extensionsRequired/0",
     "requires the extension 'KHR_animation_pointer'"},
    {"no_animation.gltf", "", "no animation"},
    {"accessor_type_unknown.gltf", "", "glTF: Unsupported `type`"},
    {"bad_json.gltf", "", "not valid JSON"},
};

TEST(Gltf, EveryBadFileIsRefusedAtItsPointer) {
  std::set<std::string> listed;
  for (const BadCase& c : kBadCases) {
    SCOPED_TRACE(c.file);
    listed.insert(c.file);
    const std::string path = kBad + c.file;
    const std::string bytes = read_file(path);
    ASSERT_FALSE(bytes.empty());
    const SceneLoad load = detail::load_gltf(bytes, c.file, kBad, {});
    ASSERT_FALSE(load.ok());
    ASSERT_FALSE(load.errors.empty());
    const SceneError& e = load.errors.front();
    EXPECT_EQ(e.pointer, c.pointer) << e.format();
    EXPECT_NE(e.message.find(c.fragment), std::string::npos) << e.format();
    EXPECT_EQ(e.file, c.file);
    for (const SceneError& each : load.errors) EXPECT_FALSE(each.message.empty());
    // Through the program's path too (a file without the glb magic is read as a scene).
    const SceneLoad file = load_scene_file(path);
    EXPECT_FALSE(file.ok());
    ASSERT_FALSE(file.errors.empty());
    if (std::string_view(c.file) != "bad_magic.glb") {
      EXPECT_EQ(file.errors.front().pointer, c.pointer) << file.errors.front().format();
    }
  }
  // The table covers every generated file.
  for (const auto& entry : std::filesystem::directory_iterator(kBad)) {
    EXPECT_TRUE(listed.count(entry.path().filename().string()) > 0)
        << entry.path().filename() << " is not in the table";
  }
  EXPECT_GE(listed.size(), 15u);
}

TEST(Gltf, ImagesAreNeitherReadNorDecoded) {
  // Its images point outside the directory, at a missing file and at bytes that are no PNG;
  // its one required extension (a material's) changes nothing an animation reads.
  expect_same(load_ok(kData + "with_images.gltf"), load_ok(kData + "robot_arm_embedded.gltf"));
}

TEST(Gltf, OneKeyAtTimeZero) {
  const Scene scene = load_ok(kData + "single_key.gltf");
  EXPECT_EQ(scene.duration, 1.0 / 30.0);  // 1/fps when the last key time is 0
  ASSERT_EQ(scene.tracks.size(), 1u);
  EXPECT_EQ(scene.tracks[0].name, "lamp.scale");
  SceneChannels built = build_channels(scene, "single_key.gltf");
  ASSERT_TRUE(built.ok()) << all_errors(built.errors);
  for (const double t : {-1.0, 0.0, 0.5, 10.0}) {
    const glm::dvec4 v = evaluate_track(built.channels, scene.tracks[0], t);
    EXPECT_EQ(v.x, 1.0);
    EXPECT_EQ(v.y, 2.0);
    EXPECT_EQ(v.z, 3.0);
  }
}

TEST(Gltf, ExternalBufferRelativeToTheFileNotTheWorkingDirectory) {
  const std::string relative =
      std::filesystem::relative(kSamples + "robot_arm.gltf", std::filesystem::current_path())
          .generic_string();
  ASSERT_NE(std::filesystem::path(relative).parent_path(), "");
  expect_same(load_ok(relative), load_ok(kSamples + "robot_arm.gltf"));
}

TEST(Gltf, LoadLimitsApply) {
  const std::string path = kSamples + "robot_arm.glb";
  LoadLimits keys;
  keys.max_points = 2;
  SceneLoad load = load_scene_file(path, keys, {});
  ASSERT_FALSE(load.ok());
  EXPECT_EQ(load.errors[0].pointer, "/animations/0/samplers/0/input");
  EXPECT_NE(load.errors[0].message.find("LoadLimits::max_points"), std::string::npos);
  LoadLimits channels;
  channels.max_channels = 5;
  load = load_scene_file(path, channels, {});
  ASSERT_FALSE(load.ok());
  EXPECT_NE(load.errors[0].message.find("LoadLimits::max_channels"), std::string::npos);
  LoadLimits depth;
  depth.max_depth = 3;
  load = load_scene_file(path, depth, {});
  ASSERT_FALSE(load.ok());
  EXPECT_NE(load.errors[0].message.find("LoadLimits::max_depth"), std::string::npos);
  LoadLimits bytes;
  bytes.max_file_bytes = 1000;
  load = detail::load_gltf(read_file(path), "robot_arm.glb", "", {}, bytes);
  ASSERT_FALSE(load.ok());
  EXPECT_NE(load.errors[0].message.find("LoadLimits::max_file_bytes"), std::string::npos);
  LoadLimits errors;
  errors.max_errors = 1;
  const std::string deep = "{\"asset\": " + std::string(100, '[') + std::string(100, ']') + "}";
  load = detail::load_gltf(deep, "deep.gltf", "", {}, errors);
  ASSERT_FALSE(load.ok());
  EXPECT_EQ(load.errors.size(), 1u);
}

TEST(Gltf, LocatedMessageFormat) {
  const SceneLoad load = load_scene_file(kBad + "zero_quaternion.gltf");
  ASSERT_FALSE(load.ok());
  EXPECT_EQ(load.errors[0].format().rfind(kBad + "zero_quaternion.gltf: "
                                                 "/animations/0/samplers/1/output: ",
                                          0),
            0u)
      << load.errors[0].format();
}

TEST(Gltf, EveryPrefixOfTheGlbIsRefusedOrLoads) {
  // Never a crash: every truncation of the binary file.
  const std::string glb = read_file(kSamples + "robot_arm.glb");
  for (std::size_t n = 0; n < glb.size(); n += 7) {
    const SceneLoad load = detail::load_gltf(std::string_view(glb).substr(0, n), "x.glb", "", {});
    EXPECT_FALSE(load.ok()) << n;
    for (const SceneError& e : load.errors) EXPECT_FALSE(e.message.empty());
  }
  EXPECT_TRUE(detail::load_gltf(glb, "x.glb", "", {}).ok());
}

// --- Values, computed from the specification (glTF 2.0, "Animations" and Appendix C) ---

struct Built {
  Scene scene;
  std::vector<Channel> channels;
};

Built build(const std::string& path) {
  Built b;
  b.scene = load_ok(path);
  SceneChannels built = build_channels(b.scene, path);
  EXPECT_TRUE(built.ok()) << all_errors(built.errors);
  b.channels = std::move(built.channels);
  return b;
}

glm::dvec4 value(const Built& b, const std::string& track, double t) {
  const Track* tr = find_track(b.scene, track);
  EXPECT_NE(tr, nullptr) << track;
  if (tr == nullptr) return {};
  return evaluate_track(b.channels, *tr, t);
}

void expect_near4(const glm::dvec4& got, const glm::dvec4& want, std::size_t n, double tol,
                  const std::string& what) {
  for (std::size_t c = 0; c < n; ++c) {
    EXPECT_NEAR(got[static_cast<int>(c)], want[static_cast<int>(c)], tol)
        << what << " component " << c;
  }
}

glm::dvec4 normalised(glm::dvec4 q) { return q / std::sqrt(glm::dot(q, q)); }

// Spherical linear interpolation as the specification writes it: the angle from |q0 · q1|,
// q1 negated when the dot product is negative.
glm::dvec4 slerp(glm::dvec4 q0, glm::dvec4 q1, double s) {
  q0 = normalised(q0);
  q1 = normalised(q1);
  double d = glm::dot(q0, q1);
  if (d < 0) {
    q1 = -q1;
    d = -d;
  }
  const double a = std::acos(std::min(d, 1.0));
  return (std::sin(a * (1 - s)) * q0 + std::sin(a * s) * q1) / std::sin(a);
}

// Appendix C: p(s) = (2s³ − 3s² + 1) v0 + td (s³ − 2s² + s) b0 + (−2s³ + 3s²) v1 + td (s³ − s²) a1.
glm::dvec4 cubic(glm::dvec4 v0, glm::dvec4 b0, glm::dvec4 v1, glm::dvec4 a1, double td, double s) {
  const double s2 = s * s, s3 = s2 * s;
  return (2 * s3 - 3 * s2 + 1) * v0 + td * (s3 - 2 * s2 + s) * b0 + (-2 * s3 + 3 * s2) * v1 +
         td * (s3 - s2) * a1;
}

TEST(GltfValues, StepScale) {
  const Built b = build(kSamples + "robot_arm.gltf");
  const glm::dvec4 one(1, 1, 1, 0), two(2, 2, 2, 0), half(0.5, 0.5, 0.5, 0);
  expect_near4(value(b, "gripper.scale", -1.0), one, 3, 0, "before the first key");
  expect_near4(value(b, "gripper.scale", 0.0), one, 3, 0, "t = 0");
  expect_near4(value(b, "gripper.scale", 0.999), one, 3, 0, "t = 0.999");
  expect_near4(value(b, "gripper.scale", 1.0), two, 3, 0, "t = 1");
  expect_near4(value(b, "gripper.scale", 1.5), two, 3, 0, "t = 1.5");
  expect_near4(value(b, "gripper.scale", 2.0), half, 3, 0, "t = 2");
  expect_near4(value(b, "gripper.scale", 7.0), half, 3, 0, "after the last key");
}

TEST(GltfValues, LinearTranslation) {
  const Built b = build(kSamples + "robot_arm.gltf");
  for (const double t : {0.0, 0.25, 0.5, 0.9, 1.0, 1.3, 2.0, 3.0}) {
    glm::dvec4 want;
    if (t <= 1.0) {
      want = glm::mix(glm::dvec4(0, 0, 0, 0), glm::dvec4(1, 2, 0, 0), t);
    } else {
      want = glm::mix(glm::dvec4(1, 2, 0, 0), glm::dvec4(1, 2, 3, 0), std::min(t, 2.0) - 1.0);
    }
    expect_near4(value(b, "base.translation", t), want, 3, 1e-12, "t = " + std::to_string(t));
  }
}

TEST(GltfValues, LinearRotationIsSlerpAlongTheShorterArc) {
  const Built b = build(kSamples + "robot_arm.gltf");
  const glm::dvec4 q0(0, 0, 0, 1), q1(0, 0, f32(kS), f32(kS)),
      q2(0, 0, f32(-0.92387953), f32(-0.38268343));
  for (const double t : {0.0, 0.2, 0.5, 1.0, 1.25, 1.5, 1.8, 2.0}) {
    const glm::dvec4 want = t <= 1.0 ? slerp(q0, q1, t) : slerp(q1, q2, t - 1.0);
    const glm::dvec4 got = value(b, "shoulder.rotation", t);
    // A rotation is the same for q and −q; the flip makes the path continuous, so compare
    // up to sign at the last key only where the stored key is the negated one.
    const double sign = glm::dot(got, want) < 0 ? -1.0 : 1.0;
    if (t < 2.0) {
      EXPECT_EQ(sign, 1.0) << t;
    }
    expect_near4(sign * got, want, 4, 1e-12, "t = " + std::to_string(t));
  }
  // Halfway from 90° to 135° about z is 112.5° about z.
  const double half = 112.5 * std::numbers::pi / 360.0;
  expect_near4(value(b, "shoulder.rotation", 1.5), glm::dvec4(0, 0, std::sin(half), std::cos(half)),
               4, 1e-7, "112.5 degrees");
  // The wrist's normalised shorts, slerped.
  const glm::dvec4 w0(snorm16(0), snorm16(0), snorm16(0), snorm16(32767));
  const glm::dvec4 w1(snorm16(15728), snorm16(-19660), snorm16(0), snorm16(20971));
  for (const double t : {0.0, 0.3, 0.5, 1.0}) {
    expect_near4(value(b, "wrist.rotation", t), slerp(w0, w1, t), 4, 1e-12,
                 "wrist t = " + std::to_string(t));
  }
}

TEST(GltfValues, CubicSplineTranslationAndRotation) {
  const Built b = build(kSamples + "robot_arm.gltf");
  // tool: td = 2.
  for (const double t : {0.0, 0.3, 1.0, 1.7, 2.0}) {
    const glm::dvec4 want = cubic(glm::dvec4(0, 0, 0, 0), glm::dvec4(1, 0, 0.5, 0),
                                  glm::dvec4(1, 1, 1, 0), glm::dvec4(0, -1, 0, 0), 2.0, t / 2.0);
    expect_near4(value(b, "tool.translation", t), want, 3, 1e-12, "tool t = " + std::to_string(t));
  }
  // elbow: td = 1.5, the result normalised.
  const glm::dvec4 v0(0, 0, 0, 1), b0(0.5, 0, 0, 0), v1(0.5, 0.5, 0.5, 0.5), a1(0.25, 0, 0, -0.25);
  for (const double t : {0.0, 0.3, 0.75, 1.2, 1.5, 4.0}) {
    const glm::dvec4 want = normalised(cubic(v0, b0, v1, a1, 1.5, std::min(t, 1.5) / 1.5));
    expect_near4(value(b, "elbow.rotation", t), want, 4, 1e-12, "elbow t = " + std::to_string(t));
  }
}

}  // namespace
}  // namespace animcurve
