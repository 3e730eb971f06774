// Reading animations through assimp. Scenes built here in code (an aiScene of one animation)
// pin the mapping: the tracks and their keys, times from ticks (and the rule for 0 ticks per
// second), the pre/post states against assimp's own definitions of aiAnimBehaviour, morph and
// mesh channels, the choice of an animation, and every refusal at its aiScene pointer. The CMU
// motion capture files of assimp-testmodels are then read and every frame compared with the
// BVH text parsed here: Euler angles in the file's channel order turned into quaternions with
// glm in double precision. Files assimp cannot read, or that have no animation, are refused
// with the file's name.
#include <gtest/gtest.h>

#include <assimp/Importer.hpp>
#include <assimp/anim.h>
#include <assimp/scene.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>
#include <type_traits>
#include <vector>

#include <unistd.h>

#include <glm/gtc/quaternion.hpp>

#include <animcurve/channels/track.hpp>
#include <animcurve/io/scene.hpp>

#include "../../io/src/assimp.hpp"

namespace animcurve {
namespace {

const std::string kModels = "/usr/share/assimp/models/";

std::string all_errors(const std::vector<SceneError>& errors) {
  std::string out;
  for (const SceneError& e : errors) out += e.format() + "\n";
  return out;
}

// --- Scenes built in code ---

aiVectorKey vkey(double tick, double x, double y, double z) {
  return aiVectorKey(
      tick, aiVector3D(static_cast<ai_real>(x), static_cast<ai_real>(y), static_cast<ai_real>(z)));
}
// A rotation key from glm's (w, x, y, z).
aiQuatKey qkey(double tick, const glm::dquat& q) {
  return aiQuatKey(tick, aiQuaternion(static_cast<ai_real>(q.w), static_cast<ai_real>(q.x),
                                      static_cast<ai_real>(q.y), static_cast<ai_real>(q.z)));
}

// A node channel with the given keys (owned by the channel: assimp deletes them with delete[]).
aiNodeAnim* node_channel(const std::string& node, const std::vector<aiVectorKey>& positions,
                         const std::vector<aiQuatKey>& rotations = {},
                         const std::vector<aiVectorKey>& scalings = {}) {
  auto* c = new aiNodeAnim;
  c->mNodeName.Set(node);
  const auto copy = [](const auto& keys, auto*& array, unsigned& count) {
    count = static_cast<unsigned>(keys.size());
    if (keys.empty()) return;
    array = new std::remove_cvref_t<decltype(keys[0])>[keys.size()];
    for (std::size_t k = 0; k < keys.size(); ++k) array[k] = keys[k];
  };
  copy(positions, c->mPositionKeys, c->mNumPositionKeys);
  copy(rotations, c->mRotationKeys, c->mNumRotationKeys);
  copy(scalings, c->mScalingKeys, c->mNumScalingKeys);
  return c;
}

// A scene of animations, each of the given channels; the scene owns them.
struct Built {
  std::unique_ptr<aiScene> scene = std::make_unique<aiScene>();
  aiAnimation* add(const std::string& name, double ticks_per_second,
                   std::vector<aiNodeAnim*> channels) {
    auto* a = new aiAnimation;
    a->mName.Set(name);
    a->mTicksPerSecond = ticks_per_second;
    a->mNumChannels = static_cast<unsigned>(channels.size());
    if (!channels.empty()) {
      a->mChannels = new aiNodeAnim*[channels.size()];
      for (std::size_t i = 0; i < channels.size(); ++i) a->mChannels[i] = channels[i];
    }
    auto** grown = new aiAnimation*[scene->mNumAnimations + 1];
    for (unsigned i = 0; i < scene->mNumAnimations; ++i) grown[i] = scene->mAnimations[i];
    grown[scene->mNumAnimations] = a;
    delete[] scene->mAnimations;
    scene->mAnimations = grown;
    ++scene->mNumAnimations;
    return a;
  }
  SceneLoad read(const GltfOptions& options = {}, const LoadLimits& limits = {},
                 std::string_view format = "test") const {
    return detail::scene_from_assimp(*scene, "built.test", format, options, limits);
  }
};

// The scene read and built; fails the test with the errors otherwise.
struct Read {
  Scene scene;
  std::vector<Channel> channels;
  std::vector<std::string> notes;
};
Read read_ok(const Built& built, const GltfOptions& options = {}) {
  SceneLoad load = built.read(options);
  EXPECT_TRUE(load.ok()) << all_errors(load.errors);
  if (!load.ok()) return {};
  SceneChannels c = build_channels(*load.scene, "built.test");
  EXPECT_TRUE(c.ok()) << all_errors(c.errors);
  return {*load.scene, std::move(c.channels), load.notes};
}

// The one error of a refused scene, at `pointer`, of `kind`, whose message contains `says`.
void expect_refused(const Built& built, ErrorKind kind, const std::string& pointer,
                    const std::string& says) {
  SceneLoad load = built.read();
  EXPECT_FALSE(load.ok());
  ASSERT_EQ(load.errors.size(), 1u) << all_errors(load.errors);
  const SceneError& e = load.errors[0];
  EXPECT_EQ(e.kind, kind) << e.format();
  EXPECT_EQ(e.file, "built.test");
  EXPECT_EQ(e.pointer, pointer) << e.format();
  EXPECT_NE(e.message.find(says), std::string::npos) << e.format();
  EXPECT_TRUE(load.notes.empty());
}

const Track& track(const Read& r, const std::string& name) {
  for (const Track& t : r.scene.tracks) {
    if (t.name == name) return t;
  }
  ADD_FAILURE() << "no track " << name;
  static const Track none;
  return none;
}

TEST(Assimp, NodeChannelBecomesTranslationRotationAndScaleTracks) {
  const glm::dquat q0 = glm::angleAxis(0.3, glm::normalize(glm::dvec3(1, 2, 3)));
  const glm::dquat q1 = glm::angleAxis(1.1, glm::normalize(glm::dvec3(-1, 0.5, 2)));
  Built b;
  b.add("walk", 10.0,
        {node_channel("hips", {vkey(0, 1, 2, 3), vkey(5, 4, 5, 6), vkey(20, 7, 8, 9)},
                      {qkey(0, q0), qkey(20, q1)}, {vkey(10, 2, 2, 2)})});
  const Read r = read_ok(b);
  EXPECT_EQ(r.scene.version, 2);
  EXPECT_EQ(r.scene.name, "walk");
  EXPECT_FALSE(r.scene.loop);
  ASSERT_EQ(r.scene.tracks.size(), 3u);
  EXPECT_EQ(r.scene.tracks[0].name, "hips.translation");
  EXPECT_EQ(r.scene.tracks[0].type, ValueType::vec3);
  EXPECT_EQ(r.scene.tracks[1].name, "hips.rotation");
  EXPECT_EQ(r.scene.tracks[1].type, ValueType::quat);
  EXPECT_EQ(r.scene.tracks[2].name, "hips.scale");
  EXPECT_EQ(r.scene.tracks[2].type, ValueType::vec3);
  ASSERT_EQ(r.scene.channels.size(), 10u);
  // Times are ticks / 10: 0, 0.5, 2 s; values as assimp's floats hold them.
  const ChannelSpec& ty = r.scene.channels[1];
  EXPECT_EQ(ty.name, "hips.translation.y");
  ASSERT_EQ(ty.keys.size(), 3u);
  const double times[] = {0.0, 0.5, 2.0}, y[] = {2, 5, 8};
  for (std::size_t k = 0; k < 3; ++k) {
    EXPECT_EQ(ty.keys[k].t, times[k]);
    EXPECT_EQ(ty.keys[k].v, y[k]);
    EXPECT_EQ(ty.keys[k].interp, Interp::linear);
  }
  // Linear between keys: halfway from 0.5 s to 2 s.
  const glm::dvec4 mid = evaluate_track(r.channels, track(r, "hips.translation"), 1.25);
  EXPECT_NEAR(mid.x, 5.5, 1e-12);
  EXPECT_NEAR(mid.y, 6.5, 1e-12);
  EXPECT_NEAR(mid.z, 7.5, 1e-12);
  // The rotation: [x, y, z, w] from assimp's (w, x, y, z), slerped along the shorter arc.
  const ChannelSpec& rw = r.scene.channels[6];
  EXPECT_EQ(rw.name, "hips.rotation.w");
  EXPECT_EQ(rw.keys[0].v, static_cast<float>(q0.w));
  const glm::dquat f0(static_cast<float>(q0.w), static_cast<float>(q0.x), static_cast<float>(q0.y),
                      static_cast<float>(q0.z));
  const glm::dquat f1(static_cast<float>(q1.w), static_cast<float>(q1.x), static_cast<float>(q1.y),
                      static_cast<float>(q1.z));
  for (const double s : {0.0, 0.25, 0.5, 0.9, 1.0}) {
    const glm::dquat want = glm::slerp(glm::normalize(f0), glm::normalize(f1), s);
    const glm::dquat got = evaluate_rotation(r.channels, track(r, "hips.rotation"), 2.0 * s);
    EXPECT_NEAR(std::abs(glm::dot(want, got)), 1.0, 1e-12) << s;
  }
  // One scaling key: a constant track.
  EXPECT_EQ(evaluate_track(r.channels, track(r, "hips.scale"), 0.0).x, 2.0);
  EXPECT_EQ(evaluate_track(r.channels, track(r, "hips.scale"), 5.0).z, 2.0);
  // The duration: the last key (2 s), unless the declared one is longer.
  EXPECT_EQ(r.scene.duration, 2.0);
  b.scene->mAnimations[0]->mDuration = 30;  // ticks
  EXPECT_EQ(read_ok(b).scene.duration, 3.0);
}

// assimp's anim.h: aiAnimBehaviour DEFAULT takes the node's default transformation, CONSTANT
// the nearest key's value, LINEAR extrapolates from the nearest two keys, REPEAT repeats the
// keys: the value at t is the value at n + (t − n) mod (m − n) for keys from n to m.
TEST(Assimp, PreAndPostStatesAreTheirExtrapolations) {
  // x goes 1 → 3 over ticks 10 → 30 at 10 ticks per second: 1 s → 3 s, slope 1 per second.
  const auto x_at = [](double t) { return 1.0 + (t - 1.0); };  // the keyed line
  const double n = 1.0, m = 3.0;
  struct Case {
    aiAnimBehaviour state;
    Extrapolation expected;
  };
  const Case cases[] = {{aiAnimBehaviour_DEFAULT, Extrapolation::hold},
                        {aiAnimBehaviour_CONSTANT, Extrapolation::hold},
                        {aiAnimBehaviour_LINEAR, Extrapolation::linear},
                        {aiAnimBehaviour_REPEAT, Extrapolation::cycle}};
  for (const Case& pre : cases) {
    for (const Case& post : cases) {
      SCOPED_TRACE(std::to_string(pre.state) + " / " + std::to_string(post.state));
      Built b;
      aiNodeAnim* c = node_channel("n", {vkey(10, 1, 0, 0), vkey(30, 3, 0, 0)});
      c->mPreState = pre.state;
      c->mPostState = post.state;
      b.add("a", 10.0, {c});
      const Read r = read_ok(b);
      ASSERT_EQ(r.channels.size(), 3u);
      EXPECT_EQ(r.scene.channels[0].pre, pre.expected);
      EXPECT_EQ(r.scene.channels[0].post, post.expected);
      const Channel& x = r.channels[0];
      for (const double t : {-2.5, 0.0, 0.4}) {  // before the first key
        double want = 0.0;
        switch (pre.state) {
          case aiAnimBehaviour_LINEAR: want = x_at(t); break;
          case aiAnimBehaviour_REPEAT: {
            const double u = n + std::fmod(std::fmod(t - n, m - n) + (m - n), m - n);
            want = x_at(u);
            break;
          }
          default: want = x_at(n);  // the nearest key
        }
        EXPECT_NEAR(x.evaluate(t).value, want, 1e-12) << t;
      }
      for (const double t : {3.5, 4.25, 7.0}) {  // after the last key
        double want = 0.0;
        switch (post.state) {
          case aiAnimBehaviour_LINEAR: want = x_at(t); break;
          case aiAnimBehaviour_REPEAT: want = x_at(n + std::fmod(t - n, m - n)); break;
          default: want = x_at(m);
        }
        EXPECT_NEAR(x.evaluate(t).value, want, 1e-12) << t;
      }
      // DEFAULT is reported: the node's own transform is what assimp means there.
      const bool held_default =
          pre.state == aiAnimBehaviour_DEFAULT || post.state == aiAnimBehaviour_DEFAULT;
      bool noted = false;
      for (const std::string& note : r.notes)
        noted = noted || note.find("DEFAULT") != std::string::npos;
      EXPECT_EQ(noted, held_default);
    }
  }
}

TEST(Assimp, ARotationRepeatsAndHoldsButCannotExtrapolateLinearly) {
  const glm::dquat q0(1, 0, 0, 0);
  const glm::dquat q1 = glm::angleAxis(1.0, glm::dvec3(0, 0, 1));
  Built repeat;
  aiNodeAnim* c = node_channel("n", {}, {qkey(0, q0), qkey(4, q1)});
  c->mPreState = aiAnimBehaviour_CONSTANT;
  c->mPostState = aiAnimBehaviour_REPEAT;
  repeat.add("a", 4.0, {c});
  const Read r = read_ok(repeat);
  // 1.25 s repeats 0.25 s: a quarter of the way from q0 to q1.
  const glm::dquat got = evaluate_rotation(r.channels, track(r, "n.rotation"), 1.25);
  const glm::dquat f1(static_cast<float>(q1.w), static_cast<float>(q1.x), static_cast<float>(q1.y),
                      static_cast<float>(q1.z));
  EXPECT_NEAR(std::abs(glm::dot(got, glm::slerp(q0, glm::normalize(f1), 0.25))), 1.0, 1e-12);
  EXPECT_NEAR(std::abs(glm::dot(evaluate_rotation(r.channels, track(r, "n.rotation"), -3.0), q0)),
              1.0, 1e-12);

  for (const bool pre : {true, false}) {
    Built linear;
    aiNodeAnim* l = node_channel("n", {}, {qkey(0, q0), qkey(4, q1)});
    (pre ? l->mPreState : l->mPostState) = aiAnimBehaviour_LINEAR;
    linear.add("a", 4.0, {l});
    expect_refused(linear, ErrorKind::unsupported,
                   std::string("/mAnimations/0/mChannels/0/") + (pre ? "mPreState" : "mPostState"),
                   "a quaternion track cannot extrapolate linearly");
  }
  // An unknown state.
  Built unknown;
  aiNodeAnim* u = node_channel("n", {vkey(0, 0, 0, 0), vkey(1, 1, 1, 1)});
  u->mPostState = static_cast<aiAnimBehaviour>(7);
  unknown.add("a", 1.0, {u});
  expect_refused(unknown, ErrorKind::range, "/mAnimations/0/mChannels/0/mPostState",
                 "unknown aiAnimBehaviour 7");
}

TEST(Assimp, TicksPerSecondAndTheRuleForZero) {
  struct Case {
    double tps;
    double seconds_per_tick;
    double fps;
    std::string note;
  };
  // 0: assimp's convention, 25 ticks per second (its viewer's AnimEvaluator assumes it).
  const Case cases[] = {{0.0, 1.0 / 25.0, 25.0, "gives 0 ticks per second"},
                        {24.0, 1.0 / 24.0, 24.0, "ticks per second: 24, the file's"},
                        {240.0, 1.0 / 240.0, 240.0, "ticks per second: 240"},
                        {1000.0, 1.0 / 1000.0, 30.0, "the scene's fps is 30"},
                        {4800.0, 1.0 / 4800.0, 30.0, "the scene's fps is 30"}};
  for (const Case& c : cases) {
    SCOPED_TRACE(c.tps);
    Built b;
    b.add("a", c.tps, {node_channel("n", {vkey(0, 0, 0, 0), vkey(48, 1, 0, 0)})});
    const Read r = read_ok(b);
    EXPECT_NEAR(r.scene.channels[0].keys[1].t, 48.0 * c.seconds_per_tick, 1e-15);
    EXPECT_EQ(r.scene.fps, c.fps);
    ASSERT_FALSE(r.notes.empty());
    EXPECT_NE(r.notes[0].find(c.note), std::string::npos) << r.notes[0];
  }
  for (const double bad : {-1.0, std::nan(""), HUGE_VAL}) {
    Built b;
    b.add("a", bad, {node_channel("n", {vkey(0, 0, 0, 0)})});
    expect_refused(b, ErrorKind::range, "/mAnimations/0/mTicksPerSecond", "ticks per second is");
  }
}

TEST(Assimp, MorphWeightsAndMeshSwitchesAreFloatChannels) {
  Built b;
  aiAnimation* a = b.add("a", 2.0, {});
  a->mNumMorphMeshChannels = 1;
  a->mMorphMeshChannels = new aiMeshMorphAnim*[1];
  auto* morph = new aiMeshMorphAnim;
  morph->mName.Set("face");
  morph->mNumKeys = 2;
  morph->mKeys = new aiMeshMorphKey[2];
  const double weights[2][2] = {{0.0, 1.0}, {0.5, 0.25}};
  for (unsigned k = 0; k < 2; ++k) {
    morph->mKeys[k].mTime = 4.0 * k;
    morph->mKeys[k].mNumValuesAndWeights = 2;
    morph->mKeys[k].mValues = new unsigned[2]{3, 1};  // target indices, any order
    morph->mKeys[k].mWeights = new double[2]{weights[k][0], weights[k][1]};
  }
  a->mMorphMeshChannels[0] = morph;
  a->mNumMeshChannels = 1;
  a->mMeshChannels = new aiMeshAnim*[1];
  auto* mesh = new aiMeshAnim;
  mesh->mName.Set("body");
  mesh->mNumKeys = 2;
  mesh->mKeys = new aiMeshKey[2]{aiMeshKey(0.0, 2), aiMeshKey(3.0, 5)};
  a->mMeshChannels[0] = mesh;
  const Read r = read_ok(b);
  EXPECT_TRUE(r.scene.tracks.empty());
  ASSERT_EQ(r.channels.size(), 3u);
  EXPECT_EQ(r.channels[0].name(), "face.weights.1");
  EXPECT_EQ(r.channels[1].name(), "face.weights.3");
  EXPECT_EQ(r.channels[2].name(), "body.mesh");
  // Weights are linear between keys (0 s and 2 s): target 1 from 1 to 0.25, target 3 from 0 to
  // 0.5.
  EXPECT_NEAR(r.channels[0].evaluate(0.5).value, 1.0 + (0.25 - 1.0) * 0.25, 1e-12);
  EXPECT_NEAR(r.channels[1].evaluate(1.0).value, 0.25, 1e-12);
  // The mesh index holds from key to key: 2 until 1.5 s, then 5.
  EXPECT_EQ(r.channels[2].evaluate(1.4).value, 2.0);
  EXPECT_EQ(r.channels[2].evaluate(1.5).value, 5.0);
  EXPECT_EQ(r.channels[2].evaluate(9.0).value, 5.0);
}

TEST(Assimp, AnAnimationIsChosenByNameThenIndex) {
  Built b;
  b.add("walk", 1.0, {node_channel("n", {vkey(0, 1, 0, 0)})});
  b.add("run", 1.0, {node_channel("n", {vkey(0, 2, 0, 0)})});
  b.add("0", 1.0, {node_channel("n", {vkey(0, 3, 0, 0)})});
  const auto first_x = [&](const std::string& wanted) {
    GltfOptions o;
    o.animation = wanted;
    SceneLoad load = b.read(o);
    EXPECT_TRUE(load.ok()) << all_errors(load.errors);
    EXPECT_EQ(load.animations, (std::vector<std::string>{"walk", "run", "0"}));
    return load.ok() ? load.scene->channels[0].keys[0].v : -1.0;
  };
  EXPECT_EQ(first_x(""), 1.0);
  EXPECT_EQ(first_x("run"), 2.0);
  EXPECT_EQ(first_x("1"), 2.0);
  EXPECT_EQ(first_x("0"), 3.0);  // a name before an index
  EXPECT_EQ(first_x("2"), 3.0);
  GltfOptions missing;
  missing.animation = "jump";
  SceneLoad load = b.read(missing);
  ASSERT_EQ(load.errors.size(), 1u);
  EXPECT_EQ(load.errors[0].kind, ErrorKind::unknown_name);
  EXPECT_EQ(load.errors[0].pointer, "/mAnimations");
  EXPECT_NE(load.errors[0].message.find("no animation 'jump'; it has 'walk' (0), 'run' (1)"),
            std::string::npos)
      << load.errors[0].message;
}

TEST(Assimp, EveryRefusalIsLocatedInTheAiScene) {
  {
    Built b;  // no animation at all
    SceneLoad load = b.read();
    ASSERT_EQ(load.errors.size(), 1u);
    EXPECT_EQ(load.errors[0].kind, ErrorKind::missing);
    EXPECT_NE(load.errors[0].message.find("the file has no animation"), std::string::npos);
  }
  {
    Built b;  // key times that go backwards
    b.add("a", 1.0, {node_channel("n", {vkey(0, 0, 0, 0), vkey(-2, 1, 0, 0)})});
    expect_refused(b, ErrorKind::order, "/mAnimations/0/mChannels/0/mPositionKeys/1/mTime",
                   "key 1 at tick -2 is not after key 0 at tick 0");
  }
  {
    Built b;  // two keys at one tick
    b.add("a", 1.0, {node_channel("n", {}, {}, {vkey(3, 1, 1, 1), vkey(3, 2, 2, 2)})});
    expect_refused(b, ErrorKind::order, "/mAnimations/0/mChannels/0/mScalingKeys/1/mTime",
                   "must be strictly increasing");
  }
  {
    Built b;  // a time that is not finite
    b.add("a", 1.0, {node_channel("n", {vkey(0, 0, 0, 0), vkey(HUGE_VAL, 1, 0, 0)})});
    expect_refused(b, ErrorKind::range, "/mAnimations/0/mChannels/0/mPositionKeys/1/mTime",
                   "key times must be finite");
  }
  {
    Built b;  // a value that is not finite
    b.add("a", 1.0, {node_channel("n", {vkey(0, 0, std::nan(""), 0)})});
    expect_refused(b, ErrorKind::range, "/mAnimations/0/mChannels/0/mPositionKeys/0/mValue",
                   "values must be finite");
  }
  {
    Built b;  // a rotation of zero length
    b.add("a", 1.0, {node_channel("n", {}, {aiQuatKey(0, aiQuaternion(0, 0, 0, 0))})});
    expect_refused(b, ErrorKind::range, "/mAnimations/0/mChannels/0/mRotationKeys/0/mValue",
                   "a quaternion of zero length");
  }
  {
    Built b;  // one node animated twice
    b.add("a", 1.0, {node_channel("n", {vkey(0, 0, 0, 0)}), node_channel("n", {vkey(0, 1, 0, 0)})});
    expect_refused(b, ErrorKind::duplicate, "/mAnimations/0/mChannels/1/mNodeName",
                   "node 'n' is animated by channel 0 already");
  }
  {
    Built b;  // a count without its array
    aiNodeAnim* c = node_channel("n", {});
    c->mNumPositionKeys = 4;
    b.add("a", 1.0, {c});
    expect_refused(b, ErrorKind::missing, "/mAnimations/0/mChannels/0/mPositionKeys",
                   "gives 4 mPositionKeys but no array");
    c->mNumPositionKeys = 0;
  }
  {
    Built b;  // a null channel
    b.add("a", 1.0, {nullptr});
    expect_refused(b, ErrorKind::missing, "/mAnimations/0/mChannels/0", "channel 0 is null");
  }
  {
    Built b;  // an animation whose channels have no keys
    b.add("a", 1.0, {node_channel("n", {})});
    expect_refused(b, ErrorKind::missing, "/mAnimations/0", "the animation has no keys");
  }
  {
    Built b;  // more keys than LoadLimits::max_points
    std::vector<aiVectorKey> keys;
    for (int k = 0; k < 11; ++k) keys.push_back(vkey(k, k, 0, 0));
    b.add("a", 1.0, {node_channel("n", keys)});
    LoadLimits limits;
    limits.max_points = 10;
    SceneLoad load = b.read({}, limits);
    ASSERT_EQ(load.errors.size(), 1u);
    EXPECT_EQ(load.errors[0].kind, ErrorKind::limit);
    EXPECT_EQ(load.errors[0].pointer, "/mAnimations/0/mChannels/0/mPositionKeys");
  }
}

TEST(Assimp, AnFbxFileIsNotedForItsResampledCurves) {
  Built b;
  b.add("a", 24.0, {node_channel("Bone_$AssimpFbx$_Translation", {vkey(0, 0, 0, 0)})});
  const auto fbx_noted = [&](std::string_view format) {
    SceneLoad load = b.read({}, {}, format);
    EXPECT_TRUE(load.ok());
    bool noted = false;
    for (const std::string& n : load.notes) {
      noted = noted ||
              (n.find("resampled linearly at the union of their key times") != std::string::npos &&
               n.find("$AssimpFbx$") != std::string::npos);
    }
    return noted;
  };
  EXPECT_TRUE(fbx_noted("fbx"));
  EXPECT_FALSE(fbx_noted("bvh"));
}

TEST(Assimp, TheExtensionsAreAssimpsAndNotGltfOrScenes) {
  Assimp::Importer importer;
  for (const std::string_view ext : detail::assimp_extensions()) {
    EXPECT_TRUE(importer.IsExtensionSupported(std::string(ext))) << ext;
    EXPECT_TRUE(detail::reads_with_assimp("dir.v2/file" + std::string(ext)));
  }
  EXPECT_TRUE(detail::reads_with_assimp("MOTION.BVH"));
  EXPECT_TRUE(detail::reads_with_assimp("a/b/Testwuson.X"));
  for (const char* other : {"scene.json", "robot.gltf", "robot.glb", "curves.anim", "x", "bvh",
                            "dir.fbx/file", "model.xml", "-"}) {
    EXPECT_FALSE(detail::reads_with_assimp(other)) << other;
  }
}

// --- Files ---

// The one error of a file that is refused, naming the file.
SceneError refusal(const std::string& path) {
  SceneLoad load = load_scene_file(path);
  EXPECT_FALSE(load.ok());
  EXPECT_FALSE(load.errors.empty());
  if (load.errors.empty()) return {};
  EXPECT_EQ(load.errors[0].file, path);
  EXPECT_EQ(load.errors[0].format().rfind(path + ": ", 0), 0u) << load.errors[0].format();
  return load.errors[0];
}

TEST(AssimpFiles, AFileWithoutAnimationIsRefused) {
  const SceneError e = refusal(kModels + "FBX/spider.fbx");
  EXPECT_EQ(e.kind, ErrorKind::missing);
  EXPECT_NE(e.message.find("the file has no animation"), std::string::npos) << e.message;
}

TEST(AssimpFiles, AFileAssimpCannotReadIsRefusedWithItsReason) {
  const SceneError e = refusal(kModels + "Collada/library_animation_clips.dae");
  EXPECT_NE(e.message.find("assimp cannot read the file: "), std::string::npos) << e.message;
  EXPECT_NE(e.message.find("as a real number"), std::string::npos) << e.message;
}

TEST(AssimpFiles, DamagedFilesAreRefusedNeverACrash) {
  const auto dir =
      std::filesystem::temp_directory_path() / ("animcurve-assimp-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  std::ifstream in(kModels + "BVH/01_01.bvh", std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  const std::string bvh = text.str();
  const std::vector<std::pair<std::string, std::string>> files = {
      {"empty.bvh", ""},
      {"truncated.bvh", bvh.substr(0, bvh.find("MOTION") + 20)},
      {"hierarchy.bvh", bvh.substr(0, bvh.size() / 100)},
      {"garbage.fbx", std::string(4096, '\x7f')},
      {"text.x", "xof 0303txt 0032\nFrame {"},
      {"nothing.dae", "<?xml version=\"1.0\"?>\n<COLLADA"}};
  for (const auto& [name, bytes] : files) {
    SCOPED_TRACE(name);
    const std::string path = (dir / name).string();
    std::ofstream(path, std::ios::binary) << bytes;
    const SceneError e = refusal(path);
    EXPECT_FALSE(e.message.empty());
  }
  std::filesystem::remove_all(dir);
}

// --- BVH against its own text ---

// A BVH file as its text gives it: the joints in file order with their offsets and channels,
// and the frames.
struct Bvh {
  struct Joint {
    std::string name;
    glm::dvec3 offset{0.0};
    std::vector<std::string> channels;
    std::size_t column = 0;  // the joint's first value in a frame
  };
  std::vector<Joint> joints;
  std::size_t frames = 0;
  std::string frame_time;                   // as written
  std::vector<std::vector<double>> values;  // per frame, every channel's value
};

Bvh parse_bvh(const std::string& path) {
  std::ifstream in(path);
  Bvh bvh;
  std::string word;
  std::size_t columns = 0;
  bool end_site = false;
  while (in >> word && word != "MOTION") {
    if (word == "ROOT" || word == "JOINT") {
      Bvh::Joint j;
      in >> j.name;
      bvh.joints.push_back(j);
      end_site = false;
    } else if (word == "End") {
      in >> word;  // "Site": its offset is no joint's
      end_site = true;
    } else if (word == "OFFSET") {
      glm::dvec3 o;
      in >> o.x >> o.y >> o.z;
      if (!end_site) bvh.joints.back().offset = o;
      end_site = false;
    } else if (word == "CHANNELS") {
      std::size_t n = 0;
      in >> n;
      Bvh::Joint& j = bvh.joints.back();
      j.column = columns;
      j.channels.resize(n);
      for (std::string& c : j.channels) in >> c;
      columns += n;
    }
  }
  in >> word >> bvh.frames;              // Frames: N
  in >> word >> word >> bvh.frame_time;  // Frame Time: T
  bvh.values.assign(bvh.frames, std::vector<double>(columns));
  for (auto& frame : bvh.values) {
    for (double& v : frame) in >> v;
  }
  EXPECT_TRUE(static_cast<bool>(in)) << path;
  return bvh;
}

// The rotation of a joint in one frame: its rotation channels applied in the file's order, the
// first outermost (q = q₁ · q₂ · q₃), angles in degrees.
glm::dquat bvh_rotation(const Bvh::Joint& j, const std::vector<double>& frame) {
  glm::dquat q(1, 0, 0, 0);
  for (std::size_t c = 0; c < j.channels.size(); ++c) {
    const std::string& name = j.channels[c];
    if (name.size() != 9 || name.substr(1) != "rotation") continue;
    const glm::dvec3 axis(name[0] == 'X', name[0] == 'Y', name[0] == 'Z');
    q = q * glm::angleAxis(glm::radians(frame[j.column + c]), axis);
  }
  return q;
}

glm::dvec3 bvh_translation(const Bvh::Joint& j, const std::vector<double>& frame) {
  glm::dvec3 p = j.offset;
  for (std::size_t c = 0; c < j.channels.size(); ++c) {
    const std::string& name = j.channels[c];
    if (name.size() == 9 && name.substr(1) == "position") {
      p[name[0] - 'X'] = frame[j.column + c];
    }
  }
  return p;
}

class BvhFile : public ::testing::TestWithParam<std::string> {};

// Every frame of every joint: the rotation within 1e-6 up to the quaternion's sign (assimp
// turns the angles into floats and builds the rotation through float matrices), the
// translation within float rounding; between frames the slerp of the file's rotations.
TEST_P(BvhFile, EveryFrameIsTheFilesOwnNumbers) {
  const std::string path = kModels + "BVH/" + GetParam();
  const Bvh bvh = parse_bvh(path);
  ASSERT_GT(bvh.frames, 100u);
  SceneLoad load = load_scene_file(path);
  ASSERT_TRUE(load.ok()) << all_errors(load.errors);
  SceneChannels built = build_channels(*load.scene, path);
  ASSERT_TRUE(built.ok()) << all_errors(built.errors);
  const Scene& scene = *load.scene;
  const std::vector<Channel>& channels = built.channels;
  ASSERT_EQ(scene.tracks.size(), 3 * bvh.joints.size());
  // assimp reads the frame time as a float: its ticks per second are 1 / float(T), which is
  // what the scene's frames are (1/0.0083333 s gives 120.0005 frames per second).
  const double frame_time = std::stod(bvh.frame_time);
  const double seconds_per_frame = static_cast<float>(frame_time);
  EXPECT_NEAR(1.0 / scene.fps, seconds_per_frame, 1e-15);
  EXPECT_NEAR(scene.duration, (bvh.frames - 1) * seconds_per_frame, 1e-9);
  for (std::size_t j = 0; j < bvh.joints.size(); ++j) {
    const Bvh::Joint& joint = bvh.joints[j];
    SCOPED_TRACE(joint.name);
    const Track& translation = scene.tracks[3 * j];
    const Track& rotation = scene.tracks[3 * j + 1];
    const Track& scale = scene.tracks[3 * j + 2];
    ASSERT_EQ(translation.name, joint.name + ".translation");
    ASSERT_EQ(rotation.name, joint.name + ".rotation");
    ASSERT_EQ(scale.name, joint.name + ".scale");
    const Channel& w = channels[rotation.first + 3];
    ASSERT_EQ(w.knots().size(), bvh.frames);
    const bool moves = joint.channels.size() == 6;
    EXPECT_EQ(channels[translation.first].knots().size(), moves ? bvh.frames : 1u);
    double worst = 0.0, worst_translation = 0.0, worst_between = 0.0;
    for (std::size_t f = 0; f < bvh.frames; ++f) {
      const double t = w.knots()[f].t;
      ASSERT_NEAR(t, f * frame_time, 1e-7 * (1.0 + f * frame_time)) << f;
      const glm::dquat want = bvh_rotation(joint, bvh.values[f]);
      const glm::dquat got = evaluate_rotation(channels, rotation, t);
      const double sign = glm::dot(want, got) < 0 ? -1.0 : 1.0;
      for (int c = 0; c < 4; ++c) worst = std::max(worst, std::abs(got[c] - sign * want[c]));
      const glm::dvec3 p = bvh_translation(joint, bvh.values[f]);
      const glm::dvec4 q = evaluate_track(channels, translation, t);
      for (int c = 0; c < 3; ++c) {
        // Floats: a unit in the last place of the value (assimp's fast_atof may miss the
        // nearest float by one).
        const double ulp = std::abs(p[c]) * 1.2e-7 + 1e-12;
        worst_translation = std::max(worst_translation, std::abs(q[c] - p[c]) / ulp);
      }
      const glm::dvec4 s = evaluate_track(channels, scale, t);
      EXPECT_EQ(s, glm::dvec4(1, 1, 1, 0));
      if (f + 1 < bvh.frames) {
        // Halfway to the next frame: the slerp, along the shorter arc, of the two rotations.
        const double t1 = w.knots()[f + 1].t;
        const glm::dquat next = bvh_rotation(joint, bvh.values[f + 1]);
        const glm::dquat mid = glm::slerp(want, next, 0.5);
        const glm::dquat between = evaluate_rotation(channels, rotation, 0.5 * (t + t1));
        worst_between = std::max(worst_between, 1.0 - std::abs(glm::dot(mid, between)));
      }
    }
    EXPECT_LT(worst, 1e-6);
    EXPECT_LE(worst_translation, 1.0);
    EXPECT_LT(worst_between, 1e-12);  // 1 − |cos θ| ≈ θ²/2: angles under 2e-6
  }
}

INSTANTIATE_TEST_SUITE_P(Cmu, BvhFile, ::testing::Values("01_01.bvh", "Boxing_Toes.bvh"),
                         [](const auto& info) {
                           std::string n = info.param.substr(0, info.param.find('.'));
                           for (char& c : n)
                             c = std::isalnum(static_cast<unsigned char>(c)) ? c : '_';
                           return n;
                         });

}  // namespace
}  // namespace animcurve
