// Plays one second of a scene through the runtime Sampler, the way a game loop would: load and
// build once, compile a Sampler, then one cursor that advances frame by frame.
//   sample_playback [SCENE.json]    (default: the walk cycle from samples/)
#include <cstdio>
#include <string>
#include <vector>

#include <animcurve/animcurve.hpp>

int main(int argc, char** argv) {
  const std::string path =
      argc > 1 ? argv[1] : std::string(ANIMCURVE_SAMPLES_DIR) + "/walk_cycle.json";

  // Authoring side: JSON → specs → channels (validated, repaired, reported), in one call.
  const animcurve::LoadedChannels scene = animcurve::load_channels(path);
  if (!scene.ok()) {
    for (const animcurve::SceneError& e : scene.errors)
      std::fprintf(stderr, "%s\n", e.format().c_str());
    return 2;
  }

  // Runtime side: compiled once, read-only; the cursor is this playback's own state.
  const animcurve::Sampler sampler = animcurve::SamplerBuilder::build(scene.channels);
  animcurve::SamplerCursor cursor = sampler.make_cursor();
  std::vector<float> pose(sampler.channel_count());

  std::printf("%s: %zu channels, %zu compiled segments, %zu bytes\n", path.c_str(),
              sampler.channel_count(), sampler.segment_count(), sampler.memory_bytes());
  std::printf("%8s", "time");
  for (const std::string& name : scene.names()) std::printf(" %s", name.c_str());  // pose order
  std::printf("\n");

  const double fps = scene.scene->fps;
  for (int frame = 0; frame <= static_cast<int>(fps); ++frame) {
    const double t = frame / fps;
    sampler.sample(t, cursor, pose);
    std::printf("%8.4f", t);
    for (float v : pose) std::printf(" %g", static_cast<double>(v));
    std::printf("\n");
  }
  return 0;
}
