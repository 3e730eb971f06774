// The corpus of assimp-testmodels (tests/data/assimp-corpus.txt): every listed file loads —
// each of its animations —, builds, checks and evaluates at every frame to finite values with
// unit rotations, or is refused with the stated reason and the file's name; every other file of
// the package that load_scene_file reads as glTF or through assimp is refused, so the list
// holds all the animated files. `export` of the listed files is validated in tests/gltf.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <string>
#include <vector>

#include <animcurve/channels/frames.hpp>
#include <animcurve/channels/track.hpp>
#include <animcurve/io/check.hpp>
#include <animcurve/io/scene.hpp>

#include "../../io/src/assimp.hpp"

namespace animcurve {
namespace {

const std::string kModels = "/usr/share/assimp/models/";

struct Entry {
  std::string path;     // relative to kModels
  std::string read;     // "ok" or the reason after "refused: "
  std::string export_;  // "ok", "-" or the reason after "refused: "
  bool read_ok() const { return read == "ok"; }
};

std::string trimmed(const std::string& s) {
  const std::size_t a = s.find_first_not_of(' ');
  const std::size_t b = s.find_last_not_of(' ');
  return a == std::string::npos ? "" : s.substr(a, b - a + 1);
}

std::vector<Entry> corpus() {
  std::ifstream in(std::string(ANIMCURVE_SOURCE_DIR) + "/tests/data/assimp-corpus.txt");
  EXPECT_TRUE(in) << "tests/data/assimp-corpus.txt";
  std::vector<Entry> out;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    const std::size_t a = line.find(" | "), b = line.find(" | ", a + 3);
    EXPECT_NE(b, std::string::npos) << line;
    if (b == std::string::npos) continue;
    Entry e{trimmed(line.substr(0, a)), trimmed(line.substr(a + 3, b - a - 3)),
            trimmed(line.substr(b + 3))};
    for (std::string* field : {&e.read, &e.export_}) {
      if (field->starts_with("refused: ")) *field = field->substr(9);
    }
    out.push_back(e);
  }
  return out;
}

std::string all_errors(const std::vector<SceneError>& errors) {
  std::string out;
  for (const SceneError& e : errors) out += e.format() + "\n";
  return out;
}

bool is_gltf(const std::string& path) {
  const std::string ext = std::filesystem::path(path).extension().string();
  return ext == ".gltf" || ext == ".glb";
}

TEST(AssimpCorpus, TheListHoldsTheAnimatedFilesOfElevenFormats) {
  const std::vector<Entry> entries = corpus();
  std::set<std::string> formats;
  std::size_t animated = 0;
  for (const Entry& e : entries) {
    EXPECT_TRUE(std::filesystem::is_regular_file(kModels + e.path)) << e.path;
    formats.insert(e.path.substr(0, e.path.find('/')));
    if (e.read_ok()) ++animated;
    EXPECT_EQ(e.read_ok(), e.export_ != "-") << e.path;
  }
  // 3DS, ASE, BVH, CSM, Collada, FBX, LWS, MDL, SMD, X and glTF 2.0.
  EXPECT_EQ(formats.size(), 11u);
  EXPECT_GE(animated, 50u);
}

// Each listed file: every animation loads, builds, checks and evaluates.
TEST(AssimpCorpus, EveryFileIsReadOrRefusedAsListed) {
  for (const Entry& e : corpus()) {
    SCOPED_TRACE(e.path);
    const std::string path = kModels + e.path;
    SceneLoad first = load_scene_file(path);
    if (!e.read_ok()) {
      ASSERT_FALSE(first.ok());
      ASSERT_FALSE(first.errors.empty());
      EXPECT_EQ(first.errors[0].file, path);
      EXPECT_NE(all_errors(first.errors).find(e.read), std::string::npos)
          << all_errors(first.errors);
      continue;
    }
    ASSERT_TRUE(first.ok()) << all_errors(first.errors);
    ASSERT_FALSE(first.animations.empty());
    // The glTF reader's files have no notes; assimp's say at least the tick rate.
    EXPECT_EQ(first.notes.empty(), is_gltf(path));
    for (std::size_t a = 0; a < first.animations.size(); ++a) {
      SCOPED_TRACE("animation " + std::to_string(a));
      GltfOptions options;
      options.animation = std::to_string(a);
      SceneLoad load = load_scene_file(path, {}, options);
      ASSERT_TRUE(load.ok()) << all_errors(load.errors);
      const Scene& scene = *load.scene;
      SceneChannels built = build_channels(scene, path);
      ASSERT_TRUE(built.ok()) << all_errors(built.errors);
      ASSERT_FALSE(built.channels.empty());
      EXPECT_GT(scene.duration, 0.0);
      EXPECT_GT(scene.fps, 0.0);
      const CheckReport report = check_scene(scene, built.channels, true, false);
      EXPECT_EQ(report.channels.size(), built.channels.size());
      // Every frame of [0, duration], and a little before and after (pre and post states).
      std::vector<double> times = frame_times(0.0, scene.duration, scene.fps);
      times.push_back(-0.5);
      times.push_back(scene.duration + 0.5);
      std::size_t bad = 0;
      for (const double t : times) {
        for (const Channel& c : built.channels) {
          const double v = c.evaluate(t).value;
          if (!std::isfinite(v)) ++bad;
        }
        for (const Track& track : scene.tracks) {
          if (track.type != ValueType::quat) continue;
          const glm::dquat q = evaluate_rotation(built.channels, track, t);
          if (!(std::abs(glm::length(q) - 1.0) < 1e-12)) ++bad;
        }
      }
      EXPECT_EQ(bad, 0u) << "values not finite, or rotations not of unit length";
    }
  }
}

// Every other file the package has that load_scene_file reads as glTF or through assimp, so
// that the list misses no animated file.
TEST(AssimpCorpus, EveryOtherFileOfThePackageIsRefused) {
  std::set<std::string> listed;
  for (const Entry& e : corpus()) listed.insert(e.path);
  std::size_t others = 0;
  for (const auto& item : std::filesystem::recursive_directory_iterator(kModels)) {
    if (!item.is_regular_file()) continue;
    const std::string relative = std::filesystem::relative(item.path(), kModels).generic_string();
    if (relative.starts_with("invalid/") || listed.count(relative) > 0) continue;
    if (!detail::reads_with_assimp(relative) && !is_gltf(relative)) continue;
    ++others;
    SCOPED_TRACE(relative);
    SceneLoad load = load_scene_file(item.path().string());
    EXPECT_FALSE(load.ok()) << "an animated file missing from tests/data/assimp-corpus.txt";
    EXPECT_FALSE(load.errors.empty());
  }
  EXPECT_GT(others, 100u);
}

}  // namespace
}  // namespace animcurve
