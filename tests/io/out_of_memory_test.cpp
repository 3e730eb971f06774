// Out of memory is std::bad_alloc through io/ and channels/: loading and building a scene
// either finish or throw std::bad_alloc, never report it as an error of the scene
// (which a caller could not tell from a bad file) and never end the process. Each allocation
// of the call is made to fail in turn by this binary's replacement of operator new, which does
// nothing until a test arms it.
#include <gtest/gtest.h>

#include <cstddef>
#include <cstdlib>
#include <new>
#include <string>

#include <animcurve/io/scene.hpp>

#if defined(__SANITIZE_ADDRESS__)
#define ANIMCURVE_TEST_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define ANIMCURVE_TEST_ASAN 1
#endif
#endif

namespace {

// The allocations left before the one that fails; negative: none fails. Counted per thread
// so that nothing but the armed call is affected.
thread_local long g_allocations_left = -1;
thread_local long g_allocations_made = 0;

}  // namespace

#ifndef ANIMCURVE_TEST_ASAN
void* operator new(std::size_t size) {
  ++g_allocations_made;
  if (g_allocations_left >= 0 && g_allocations_left-- == 0) throw std::bad_alloc();
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
#endif

namespace animcurve {
namespace {

// A scene that uses the paths that allocate: keys and points, a track, every curve type
// that builds through a solver, and a member name that is looked up as a typo.
const std::string kScene = R"({"animcurve": 2, "name": "oom", "duration": 2, "fps": 24,
  "channels": [
    {"name": "arm.translate_x", "curve": "catmull-rom", "points": [[0, 0], [1, 2], [1.5, 1]]},
    {"name": "arm.rotate_z", "curve": "c2-interpolating", "points": [[0, 0], [1, 90], [2, 0]]},
    {"name": "arm.scale", "type": "vec3", "keys": [
      {"t": 0, "v": [1, 1, 1], "interp": "linear"}, {"t": 2, "v": [2, 1, 0.5]}]},
    {"name": "bounce", "keys": [{"t": 0, "v": 0, "interp": "elastic"}, {"t": 1, "v": 1}]}]})";

// Runs `call` with the n-th allocation failing, for every n until one run allocates no more
// than n times (nothing failed): each run must either throw std::bad_alloc or succeed.
template <class Call>
void fail_each_allocation(const Call& call, long& failures) {
  for (long n = 0;; ++n) {
    SCOPED_TRACE("allocation " + std::to_string(n) + " fails");
    g_allocations_made = 0;
    g_allocations_left = n;
    bool threw = false;
    try {
      call();
    } catch (const std::bad_alloc&) {
      threw = true;
    }
    g_allocations_left = -1;
    if (threw) {
      ++failures;
    } else if (g_allocations_made <= n) {
      return;  // the whole call ran without reaching the failing allocation
    }
  }
}

TEST(OutOfMemory, LoadingAndBuildingThrowBadAllocAndReportNoSceneError) {
#ifdef ANIMCURVE_TEST_ASAN
  GTEST_SKIP() << "AddressSanitizer provides operator new itself: it cannot be made to fail";
#endif
  // Without a failure the scene is valid, so any error below would be the allocation's.
  const SceneLoad good = load_scene_text(kScene, "oom.json");
  ASSERT_TRUE(good.ok());
  const SceneChannels good_built = build_channels(*good.scene, "oom.json");
  ASSERT_TRUE(good_built.ok());

  long failures = 0;
  fail_each_allocation(
      [&] {
        const SceneLoad load = load_scene_text(kScene, "oom.json");
        EXPECT_TRUE(load.ok()) << (load.errors.empty() ? "" : load.errors[0].format());
      },
      failures);
  EXPECT_GT(failures, 100);  // the loader allocates for each member it reads

  failures = 0;
  fail_each_allocation(
      [&] {
        const SceneChannels built = build_channels(*good.scene, "oom.json");
        EXPECT_TRUE(built.ok()) << (built.errors.empty() ? "" : built.errors[0].format());
      },
      failures);
  EXPECT_GT(failures, 10);
}

}  // namespace
}  // namespace animcurve
