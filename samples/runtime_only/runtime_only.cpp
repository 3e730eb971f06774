// The runtime alone: loads a baked Sampler (animcurve bake SCENE -o FILE.acb) given on the command
// line and prints its channels as CSV at every frame of the scene's duration, at its fps — what a
// game does at start (load, no compiling) and in its frame loop (one cursor, one sample a frame).
//   sample_runtime_only walk_cycle.acb
#include <cstddef>
#include <cstdio>
#include <exception>
#include <fstream>
#include <iterator>
#include <span>
#include <vector>

#include <animcurve/runtime/sampler.hpp>

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s FILE.acb\n", argv[0]);
    return 2;
  }
  std::ifstream in(argv[1], std::ios::binary);
  const std::vector<char> bytes((std::istreambuf_iterator<char>(in)),
                                std::istreambuf_iterator<char>());
  if (!in.eof() && !in) {
    std::fprintf(stderr, "%s: cannot read the file\n", argv[1]);
    return 2;
  }
  try {
    // Every index and value is checked here; the bytes may be freed afterwards.
    const animcurve::Sampler sampler =
        animcurve::Sampler::load(std::as_bytes(std::span<const char>(bytes)));
    const animcurve::BakeInfo& info = sampler.info();
    std::printf("time");
    for (std::size_t c = 0; c < sampler.channel_count(); ++c) {
      if (c < info.channel_names.size()) {
        std::printf(",%s", info.channel_names[c].c_str());
      } else {
        std::printf(",channel %zu", c);
      }
    }
    std::printf("\n");
    const double fps = info.fps > 0.0 ? info.fps : 30.0;
    const auto frames = static_cast<std::size_t>(info.duration * fps + 1e-9) + 1;
    animcurve::SamplerCursor cursor = sampler.make_cursor();
    std::vector<float> values(sampler.channel_count());
    for (std::size_t f = 0; f < frames; ++f) {
      const double t = static_cast<double>(f) / fps;
      sampler.sample(t, cursor, values);
      std::printf("%.9g", t);
      for (const float v : values) std::printf(",%.9g", static_cast<double>(v));
      std::printf("\n");
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: %s\n", argv[1], e.what());
    return 2;
  }
  return 0;
}
