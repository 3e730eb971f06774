// Animations read through assimp → scenes of tracks. assimp (5.2) imports the file without
// post-processing; its aiAnimation channels are validated here (key counts, finite times that
// strictly increase, finite values, quaternions of non-zero length, the pre/post states) and
// turned into key-form specs by the helpers the glTF reader uses. assimp reports through its
// process-wide DefaultLogger, so reads are serialised and a stream of our own collects the
// warnings and errors of each one.
#include "assimp.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstring>
#include <exception>
#include <limits>
#include <map>
#include <mutex>
#include <new>
#include <optional>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include <assimp/DefaultLogger.hpp>
#include <assimp/Importer.hpp>
#include <assimp/LogStream.hpp>
#include <assimp/anim.h>
#include <assimp/scene.h>

#include <animcurve/engine/number.hpp>

#include "animation_tracks.hpp"
#include "error_sink.hpp"

namespace animcurve::detail {
namespace {

// The extensions of assimp 5.2's importers that build aiAnimations: 3DS (.3ds .prj), ASE (.ase
// .ask), assimp's binary dump (.assbin), Blitz3D (.b3d), BVH, CharacterStudio motion (.csm),
// Collada (.dae .zae), FBX, Irrlicht scenes (.irr), LightWave scenes (.lws .mot), Doom 3 MD5,
// Quake and Half-Life MDL, MilkShape (.ms3d), Ogre (.mesh), Valve SMD (.smd .vta), DirectX (.x).
constexpr std::string_view kExtensions[] = {
    ".3ds",       ".prj", ".ase",  ".ask",  ".assbin", ".b3d", ".bvh",     ".csm",
    ".dae",       ".zae", ".fbx",  ".irr",  ".lws",    ".mot", ".md5mesh", ".md5anim",
    ".md5camera", ".mdl", ".ms3d", ".mesh", ".smd",    ".vta", ".x"};

// The tick rate of an animation that gives 0 ticks per second: the rate assimp's own viewer
// (tools/assimp_view, AnimEvaluator) and the evaluators written after it assume.
constexpr double kDefaultTicksPerSecond = 25.0;
// Up to this many ticks per second the ticks are frames (BVH's 120, FBX's 24, LightWave's 30),
// and the tick rate is the scene's fps; above it (Collada's milliseconds, 3ds Max's 4800) they
// are not, and the scene gets animcurve's default of 30.
constexpr double kMaxFrameRate = 240.0;
constexpr double kDefaultFps = 30.0;

std::string lower(std::string_view s) {
  std::string out(s);
  for (char& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return out;
}

// The name's extension, lower case, with the dot ("" when it has none).
std::string extension_of(std::string_view path) {
  const std::size_t slash = path.find_last_of("/\\");
  const std::size_t dot = path.rfind('.');
  if (dot == std::string_view::npos || (slash != std::string_view::npos && dot < slash)) return "";
  return lower(path.substr(dot));
}

// --- assimp's log ---

// The warnings and errors assimp logs during one read, without the logger's "Warn,  T0: "
// prefix. The logger says "Skipping one or more lines with the same contents" for a repeat;
// that line is kept, with the severity of the message it repeats.
class Collector : public Assimp::LogStream {
 public:
  struct Message {
    bool error = false;
    std::string text;
  };
  void write(const char* message) override {
    std::string text = message == nullptr ? std::string() : std::string(message);
    while (!text.empty() && (text.back() == '\n' || text.back() == '\r')) text.pop_back();
    bool error = messages.empty() ? false : messages.back().error;
    for (const auto& [prefix, is_error] :
         {std::pair<std::string_view, bool>{"Warn,", false}, {"Error,", true}}) {
      if (!std::string_view(text).starts_with(prefix)) continue;
      error = is_error;
      const std::size_t colon = text.find(": ");
      text = colon == std::string::npos ? text.substr(prefix.size()) : text.substr(colon + 2);
    }
    if (!text.empty()) messages.push_back({error, std::move(text)});
  }
  std::vector<Message> messages;
};

// While alive, assimp's DefaultLogger sends warnings and errors to `collector`: the program's
// own logger when it has one, else one created for the read and killed after it.
class LogScope {
 public:
  explicit LogScope(Collector& collector) : collector_(collector) {
    created_ = Assimp::DefaultLogger::isNullLogger();
    if (created_) Assimp::DefaultLogger::create("", Assimp::Logger::NORMAL, 0);
    logger_ = Assimp::DefaultLogger::get();
    logger_->attachStream(&collector_, kSeverities);
  }
  ~LogScope() {
    logger_->detachStream(&collector_, kSeverities);
    if (created_) Assimp::DefaultLogger::kill();
  }
  LogScope(const LogScope&) = delete;
  LogScope& operator=(const LogScope&) = delete;

 private:
  static constexpr unsigned kSeverities = Assimp::Logger::Warn | Assimp::Logger::Err;
  Collector& collector_;
  Assimp::Logger* logger_ = nullptr;
  bool created_ = false;
};

// The DefaultLogger is one per process: one read at a time.
std::mutex& assimp_mutex() {
  static std::mutex m;
  return m;
}

// What assimp's message about a failed read says failed.
ErrorKind failure_kind(std::string_view message) {
  if (message.find("Unable to open file") != std::string_view::npos) return ErrorKind::io;
  if (message.find("No suitable reader") != std::string_view::npos) return ErrorKind::unsupported;
  return ErrorKind::syntax;
}

// --- aiScene → Scene ---

std::string str(const aiString& s) { return std::string(s.C_Str(), s.length); }

struct TimeRule {
  double ticks_per_second = kDefaultTicksPerSecond;
  bool assumed = false;  // the file gives 0
};

// Reads one animation of an aiScene into a scene; every problem goes to the sink.
class Mapper {
 public:
  Mapper(ErrorSink& sink, const LoadLimits& limits) : sink_(sink), limits_(limits) {}

  std::optional<Scene> run(const aiAnimation& animation, const std::string& at,
                           std::vector<std::string>& notes, std::string_view format) {
    const std::size_t before = sink_.count();
    const auto rule = time_rule(animation, at);
    if (!rule) return std::nullopt;
    tps_ = rule->ticks_per_second;
    Scene scene;
    scene.version = 2;
    scene.name = str(animation.mName);
    scene.fps = tps_ <= kMaxFrameRate && tps_ >= 1.0 ? tps_ : kDefaultFps;
    scene.loop = false;
    std::map<std::string, std::size_t> nodes;  // node name → the channel that animates it
    const auto listed = [&](unsigned count, const void* array, const std::string& member) {
      if (count > 0 && array == nullptr) {
        sink_.at(ErrorKind::missing, at + "/" + member,
                 "the animation gives " + std::to_string(count) + " " + member +
                     " but no array of them");
        return false;
      }
      return true;
    };
    if (listed(animation.mNumChannels, animation.mChannels, "mChannels")) {
      for (unsigned c = 0; c < animation.mNumChannels && !sink_.stopped(); ++c) {
        const std::string cat = at + "/mChannels/" + std::to_string(c);
        const aiNodeAnim* channel = animation.mChannels[c];
        if (channel == nullptr) {
          sink_.at(ErrorKind::missing, cat, "channel " + std::to_string(c) + " is null");
          continue;
        }
        std::string node = str(channel->mNodeName);
        if (node.empty()) node = "channel" + std::to_string(c);
        const auto [place, fresh] = nodes.emplace(node, c);
        if (!fresh) {
          sink_.at(ErrorKind::duplicate, cat + "/mNodeName",
                   "node '" + node + "' is animated by channel " + std::to_string(place->second) +
                       " already");
          continue;
        }
        node_channel(scene, *channel, node, cat);
      }
    }
    if (listed(animation.mNumMorphMeshChannels, animation.mMorphMeshChannels,
               "mMorphMeshChannels")) {
      for (unsigned c = 0; c < animation.mNumMorphMeshChannels && !sink_.stopped(); ++c) {
        const std::string cat = at + "/mMorphMeshChannels/" + std::to_string(c);
        const aiMeshMorphAnim* channel = animation.mMorphMeshChannels[c];
        if (channel == nullptr) {
          sink_.at(ErrorKind::missing, cat, "morph channel " + std::to_string(c) + " is null");
          continue;
        }
        std::string name = str(channel->mName);
        if (name.empty()) name = "morph" + std::to_string(c);
        morph_channel(scene, *channel, name, cat);
      }
    }
    if (listed(animation.mNumMeshChannels, animation.mMeshChannels, "mMeshChannels")) {
      for (unsigned c = 0; c < animation.mNumMeshChannels && !sink_.stopped(); ++c) {
        const std::string cat = at + "/mMeshChannels/" + std::to_string(c);
        const aiMeshAnim* channel = animation.mMeshChannels[c];
        if (channel == nullptr) {
          sink_.at(ErrorKind::missing, cat, "mesh channel " + std::to_string(c) + " is null");
          continue;
        }
        std::string name = str(channel->mName);
        if (name.empty()) name = "mesh" + std::to_string(c);
        mesh_channel(scene, *channel, name, cat);
      }
    }
    if (sink_.count() != before) return std::nullopt;
    if (scene.channels.empty()) {
      sink_.at(ErrorKind::missing, at,
               "the animation has no keys: no node, morph or mesh channel with a key");
      return std::nullopt;
    }
    // The declared length counts when it is longer than the keys (a hold at the end).
    double duration = last_;
    const double declared = animation.mDuration / tps_;
    if (std::isfinite(declared)) duration = std::max(duration, declared);
    scene.duration = duration > 0.0 ? duration : 1.0 / scene.fps;

    notes.push_back(rule->assumed
                        ? "the animation gives 0 ticks per second: its ticks are read at " +
                              format_number(tps_) +
                              " per second, assimp's convention (the rate its viewer assumes)"
                        : "ticks per second: " + format_number(tps_) + ", the file's");
    notes.back() += scene.fps == tps_ ? "; the scene's fps is the same"
                                      : "; the scene's fps is " + format_number(scene.fps) +
                                            " (ticks this fine are not frames)";
    if (held_default_ > 0) {
      notes.push_back(
          std::to_string(held_default_) + " of " + std::to_string(tracks_) +
          " tracks have assimp's pre/post state DEFAULT, which means the node's own transform "
          "outside the keys: they hold their first and last keys instead");
    }
    if (format == "fbx") {
      notes.push_back(
          "FBX through assimp: each node's translation, rotation and scale curves are resampled "
          "linearly at the union of their key times, Euler rotations become quaternions, and "
          "pivots, offsets and pre/post rotations become helper nodes named "
          "NODE_$AssimpFbx$_KIND with tracks of their own (docs/interop.md, \"FBX\")");
    }
    return scene;
  }

 private:
  std::optional<TimeRule> time_rule(const aiAnimation& animation, const std::string& at) {
    const double tps = animation.mTicksPerSecond;
    if (!std::isfinite(tps) || tps < 0.0) {
      sink_.at(ErrorKind::range, at + "/mTicksPerSecond",
               "ticks per second is " + format_number(tps) +
                   ": it must be finite and positive "
                   "(or 0 for assimp's default)");
      return std::nullopt;
    }
    if (tps == 0.0) return TimeRule{kDefaultTicksPerSecond, true};
    return TimeRule{tps, false};
  }

  // The extrapolation of an aiAnimBehaviour; `at` names the member.
  std::optional<Extrapolation> behaviour(aiAnimBehaviour state, bool rotation,
                                         const std::string& at, bool& held_default) {
    switch (state) {
      case aiAnimBehaviour_DEFAULT: held_default = true; return Extrapolation::hold;
      case aiAnimBehaviour_CONSTANT: return Extrapolation::hold;
      case aiAnimBehaviour_LINEAR:
        if (rotation) {
          sink_.at(ErrorKind::unsupported, at,
                   "aiAnimBehaviour_LINEAR on a rotation: a quaternion track cannot extrapolate "
                   "linearly (hold, cycle and oscillate have no such meaning either)");
          return std::nullopt;
        }
        return Extrapolation::linear;
      case aiAnimBehaviour_REPEAT: return Extrapolation::cycle;
      default:
        sink_.at(ErrorKind::range, at,
                 "unknown aiAnimBehaviour " + std::to_string(static_cast<int>(state)) +
                     " (DEFAULT 0, CONSTANT 1, LINEAR 2, REPEAT 3)");
        return std::nullopt;
    }
  }

  // The time of key k in seconds after checking it against the previous key's tick.
  std::optional<double> key_time(double tick, std::size_t k, double previous,
                                 const std::string& at) {
    if (!std::isfinite(tick)) {
      sink_.at(ErrorKind::range, at + "/" + std::to_string(k) + "/mTime",
               "key " + std::to_string(k) + "'s time is " + format_number(tick) +
                   ": key times must be finite");
      return std::nullopt;
    }
    if (k > 0 && !(tick > previous)) {
      sink_.at(ErrorKind::order, at + "/" + std::to_string(k) + "/mTime",
               "key " + std::to_string(k) + " at tick " + format_number(tick) +
                   " is not after key " + std::to_string(k - 1) + " at tick " +
                   format_number(previous) + ": key times must be strictly increasing");
      return std::nullopt;
    }
    const double t = tick / tps_;
    last_ = std::max(last_, t);
    return t;
  }

  bool key_count(unsigned count, const std::string& at) {
    if (count > limits_.max_points) {
      sink_.at(ErrorKind::limit, at,
               std::to_string(count) + " keys are over the limit of " +
                   std::to_string(limits_.max_points) + " (LoadLimits::max_points)");
      return false;
    }
    return true;
  }

  bool finite_values(const double* v, std::size_t n, std::size_t k, const std::string& at) {
    for (std::size_t i = 0; i < n; ++i) {
      if (!std::isfinite(v[i])) {
        sink_.at(ErrorKind::range, at + "/" + std::to_string(k) + "/mValue",
                 "key " + std::to_string(k) + " has the value " + format_number(v[i]) +
                     ": values must be finite");
        return false;
      }
    }
    return true;
  }

  // The keys of a position or scaling track, or nullopt after an error (none when count is 0).
  std::optional<PropertyKeys> vector_keys(const aiVectorKey* keys, unsigned count,
                                          const std::string& at) {
    PropertyKeys out;
    if (!key_count(count, at)) return std::nullopt;
    out.times.reserve(count);
    out.values.reserve(3 * std::size_t{count});
    for (unsigned k = 0; k < count; ++k) {
      const auto t = key_time(keys[k].mTime, k, k ? keys[k - 1].mTime : 0.0, at);
      if (!t) return std::nullopt;
      const double v[3] = {keys[k].mValue.x, keys[k].mValue.y, keys[k].mValue.z};
      if (!finite_values(v, 3, k, at)) return std::nullopt;
      out.times.push_back(*t);
      out.values.insert(out.values.end(), v, v + 3);
    }
    return out;
  }

  // A rotation track's keys as [x, y, z, w] (assimp stores w first).
  std::optional<PropertyKeys> rotation_keys(const aiQuatKey* keys, unsigned count,
                                            const std::string& at) {
    PropertyKeys out;
    if (!key_count(count, at)) return std::nullopt;
    out.times.reserve(count);
    out.values.reserve(4 * std::size_t{count});
    for (unsigned k = 0; k < count; ++k) {
      const auto t = key_time(keys[k].mTime, k, k ? keys[k - 1].mTime : 0.0, at);
      if (!t) return std::nullopt;
      const aiQuaternion& q = keys[k].mValue;
      const double v[4] = {q.x, q.y, q.z, q.w};
      if (!finite_values(v, 4, k, at)) return std::nullopt;
      if (!(v[0] * v[0] + v[1] * v[1] + v[2] * v[2] + v[3] * v[3] > 0.0)) {
        sink_.at(ErrorKind::range, at + "/" + std::to_string(k) + "/mValue",
                 "key " + std::to_string(k) + " is a quaternion of zero length");
        return std::nullopt;
      }
      out.times.push_back(*t);
      out.values.insert(out.values.end(), v, v + 4);
    }
    return out;
  }

  void node_channel(Scene& scene, const aiNodeAnim& channel, const std::string& node,
                    const std::string& at) {
    struct Property {
      const char* path;
      const char* member;
      unsigned count;
      const void* keys;
      bool rotation;
    };
    const Property properties[] = {
        {"translation", "mPositionKeys", channel.mNumPositionKeys, channel.mPositionKeys, false},
        {"rotation", "mRotationKeys", channel.mNumRotationKeys, channel.mRotationKeys, true},
        {"scale", "mScalingKeys", channel.mNumScalingKeys, channel.mScalingKeys, false}};
    for (const Property& p : properties) {
      if (p.count == 0) continue;
      const std::string pat = at + "/" + p.member;
      if (p.keys == nullptr) {
        sink_.at(ErrorKind::missing, pat,
                 "the channel gives " + std::to_string(p.count) + " " + p.member +
                     " but no array of them");
        continue;
      }
      bool held_pre = false, held_post = false;
      const auto pre = behaviour(channel.mPreState, p.rotation, at + "/mPreState", held_pre);
      const auto post = behaviour(channel.mPostState, p.rotation, at + "/mPostState", held_post);
      if (!pre || !post) return;
      const auto keys = p.rotation
                            ? rotation_keys(static_cast<const aiQuatKey*>(p.keys), p.count, pat)
                            : vector_keys(static_cast<const aiVectorKey*>(p.keys), p.count, pat);
      if (!keys) continue;
      ++tracks_;
      if (held_pre || held_post) ++held_default_;
      // One key: nothing to repeat or extend, the value holds.
      const bool single = keys->times.size() == 1;
      add_property(scene, node + "." + p.path, p.rotation ? ValueType::quat : ValueType::vec3,
                   *keys, single ? Extrapolation::hold : *pre, single ? Extrapolation::hold : *post,
                   used_, limits_, pat, sink_);
    }
  }

  // Morph weights: per target (the key's mValues) a float channel NAME.weights.TARGET of the
  // keys that give it a weight.
  void morph_channel(Scene& scene, const aiMeshMorphAnim& channel, const std::string& name,
                     const std::string& at) {
    const std::string kat = at + "/mKeys";
    if (channel.mNumKeys > 0 && channel.mKeys == nullptr) {
      sink_.at(ErrorKind::missing, kat,
               "the channel gives " + std::to_string(channel.mNumKeys) + " keys but no array");
      return;
    }
    if (!key_count(channel.mNumKeys, kat)) return;
    std::map<unsigned, PropertyKeys> targets;
    for (unsigned k = 0; k < channel.mNumKeys; ++k) {
      const aiMeshMorphKey& key = channel.mKeys[k];
      const auto t = key_time(key.mTime, k, k ? channel.mKeys[k - 1].mTime : 0.0, kat);
      if (!t) return;
      if (key.mNumValuesAndWeights > 0 && (key.mValues == nullptr || key.mWeights == nullptr)) {
        sink_.at(ErrorKind::missing, kat + "/" + std::to_string(k),
                 "key " + std::to_string(k) + " gives " + std::to_string(key.mNumValuesAndWeights) +
                     " weights but no arrays of targets and weights");
        return;
      }
      for (unsigned i = 0; i < key.mNumValuesAndWeights; ++i) {
        PropertyKeys& target = targets[key.mValues[i]];
        if (!target.times.empty() && target.times.back() == *t) {
          sink_.at(ErrorKind::duplicate, kat + "/" + std::to_string(k) + "/mValues",
                   "key " + std::to_string(k) + " gives target " + std::to_string(key.mValues[i]) +
                       " two weights");
          return;
        }
        if (!finite_values(&key.mWeights[i], 1, k, kat)) return;
        target.times.push_back(*t);
        target.values.push_back(key.mWeights[i]);
      }
    }
    for (const auto& [target, keys] : targets) {
      ++tracks_;
      if (!add_property(scene, name + ".weights." + std::to_string(target), ValueType::scalar, keys,
                        Extrapolation::hold, Extrapolation::hold, used_, limits_, at, sink_)) {
        return;
      }
    }
  }

  // Mesh switching: the index of the mesh a node shows, held from key to key.
  void mesh_channel(Scene& scene, const aiMeshAnim& channel, const std::string& name,
                    const std::string& at) {
    const std::string kat = at + "/mKeys";
    if (channel.mNumKeys > 0 && channel.mKeys == nullptr) {
      sink_.at(ErrorKind::missing, kat,
               "the channel gives " + std::to_string(channel.mNumKeys) + " keys but no array");
      return;
    }
    if (!key_count(channel.mNumKeys, kat) || channel.mNumKeys == 0) return;
    PropertyKeys keys;
    keys.interp = Interp::held;
    for (unsigned k = 0; k < channel.mNumKeys; ++k) {
      const auto t = key_time(channel.mKeys[k].mTime, k, k ? channel.mKeys[k - 1].mTime : 0.0, kat);
      if (!t) return;
      keys.times.push_back(*t);
      keys.values.push_back(channel.mKeys[k].mValue);
    }
    ++tracks_;
    add_property(scene, name + ".mesh", ValueType::scalar, keys, Extrapolation::hold,
                 Extrapolation::hold, used_, limits_, at, sink_);
  }

  ErrorSink& sink_;
  const LoadLimits& limits_;
  std::set<std::string> used_;
  double tps_ = kDefaultTicksPerSecond;
  double last_ = 0.0;
  std::size_t tracks_ = 0;
  std::size_t held_default_ = 0;
};

// assimp's log of a read that succeeded: warnings, and errors it recovered from (a track it
// skipped, say), each a located warning; at most max_errors, then how many more there were.
std::vector<SceneError> log_warnings(const Collector& log, std::string_view file,
                                     const LoadLimits& limits) {
  std::vector<SceneError> out;
  const std::size_t cap = std::max<std::size_t>(limits.max_errors, 1);
  for (const Collector::Message& m : log.messages) {
    if (out.size() == cap) {
      out.push_back({ErrorKind::limit, std::string(file), 0, 0, "",
                     "and " + std::to_string(log.messages.size() - cap) +
                         " more messages from assimp (LoadLimits::max_errors)"});
      break;
    }
    out.push_back(
        {m.error ? ErrorKind::syntax : ErrorKind::unsupported, std::string(file), 0, 0, "",
         printable((m.error ? "assimp error, recovered from: " : "assimp warning: ") + m.text)});
  }
  return out;
}

}  // namespace

std::span<const std::string_view> assimp_extensions() { return kExtensions; }

bool reads_with_assimp(std::string_view path) {
  const std::string ext = extension_of(path);
  return std::find(std::begin(kExtensions), std::end(kExtensions), ext) != std::end(kExtensions);
}

SceneLoad scene_from_assimp(const aiScene& scene, std::string_view file, std::string_view format,
                            const GltfOptions& options, const LoadLimits& limits) {
  SceneLoad out;
  ErrorSink sink(out.errors, file, limits.max_errors);
  if (scene.mNumAnimations > 0 && scene.mAnimations == nullptr) {
    sink.at(ErrorKind::missing, "/mAnimations",
            "the scene gives " + std::to_string(scene.mNumAnimations) +
                " animations but no array of them");
    return out;
  }
  for (unsigned a = 0; a < scene.mNumAnimations; ++a) {
    const aiAnimation* animation = scene.mAnimations[a];
    out.animations.push_back(animation == nullptr ? std::string() : str(animation->mName));
  }
  if (out.animations.empty()) {
    sink.at(ErrorKind::missing, "",
            "the file has no animation (assimp read " + std::to_string(scene.mNumMeshes) +
                " meshes and no animation of a node, mesh or morph target)");
    return out;
  }
  const auto index = pick_animation(out.animations, options.animation, "/mAnimations", sink);
  if (!index) return out;
  const std::string at = "/mAnimations/" + std::to_string(*index);
  if (scene.mAnimations[*index] == nullptr) {
    sink.at(ErrorKind::missing, at, "animation " + std::to_string(*index) + " is null");
    return out;
  }
  Mapper mapper(sink, limits);
  std::optional<Scene> read = mapper.run(*scene.mAnimations[*index], at, out.notes, format);
  if (read && out.errors.empty()) out.scene = std::move(read);
  if (!out.scene) out.notes.clear();
  return out;
}

SceneLoad load_assimp(const std::string& path, std::string_view file, const GltfOptions& options,
                      const LoadLimits& limits) {
  SceneLoad out;
  try {
    const std::string extension = extension_of(path);
    const std::string format = extension.empty() ? extension : extension.substr(1);
    std::lock_guard<std::mutex> lock(assimp_mutex());
    Collector log;
    Assimp::Importer importer;
    const aiScene* scene = nullptr;
    {
      LogScope scope(log);
      scene = importer.ReadFile(path, 0);
    }
    if (scene == nullptr) {
      ErrorSink sink(out.errors, file, limits.max_errors);
      const std::string reason = importer.GetErrorString();
      bool said = false;
      for (const Collector::Message& m : log.messages) {
        if (!m.error) continue;
        said = said || m.text == reason;
        sink.at(failure_kind(m.text), "", "assimp cannot read the file: " + m.text);
      }
      if (!said) {
        sink.at(failure_kind(reason), "",
                "assimp cannot read the file: " +
                    (reason.empty() ? std::string("it gives no reason") : reason));
      }
      return out;
    }
    out = scene_from_assimp(*scene, file, format, options, limits);
    out.warnings = log_warnings(log, file, limits);
  } catch (const std::bad_alloc&) {
    throw;  // out of memory is the caller's to report, as what it is
  } catch (const std::exception& e) {
    out = SceneLoad{};
    out.errors.push_back({ErrorKind::syntax, std::string(file), 0, 0, "",
                          printable(std::string("assimp cannot read the file: ") + e.what())});
  } catch (...) {
    out = SceneLoad{};
    out.errors.push_back(
        {ErrorKind::syntax, std::string(file), 0, 0, "", "assimp cannot read the file"});
  }
  return out;
}

}  // namespace animcurve::detail
