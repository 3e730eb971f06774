// `animcurve bake`: a scene's channels compiled once into the runtime Sampler and written as a
// baked blob (docs/baked-format.md) that a game loads with Sampler::load instead of compiling at
// start; `animcurve eval --runtime FILE.acb` samples it.
#include <string>
#include <string_view>

#include <animcurve/channels/sampler.hpp>

#include "cli.hpp"

namespace animcurve::cli {

int run_bake(const BakeOptions& o) {
  // As every command that writes: the output is checked and opened before any work.
  Output out;
  if (!out.open(o.output, o.force)) return kExitInvalid;
  std::optional<LoadedScene> loaded = load_and_build(o.scene, o.gltf);
  if (!loaded) return kExitInvalid;
  SamplerSettings settings;
  if (o.tolerance) settings.tolerance = *o.tolerance;
  set_stage("compiling the Sampler");
  Sampler sampler;
  try {
    sampler = SamplerBuilder::build(loaded->channels, loaded->scene.tracks, settings);
  } catch (const SamplerRangeError& e) {
    for (const SamplerRefusal& r : e.refused()) {
      print_error("bake: the float runtime cannot represent channel '" + r.name + "' (/channels/" +
                  std::to_string(r.index) + "): " + r.reason);
    }
    return kExitInvalid;
  } catch (const std::invalid_argument& e) {
    print_error(std::string("--tolerance: ") + e.what());
    return kExitInvalid;
  }
  BakeInfo info;
  for (const Channel& ch : loaded->channels) info.channel_names.push_back(ch.name());
  info.duration = loaded->scene.duration;
  info.fps = loaded->scene.fps;
  set_stage("writing the blob");
  const std::vector<std::byte> blob = sampler.save(info);
  out.write(std::string_view(reinterpret_cast<const char*>(blob.data()), blob.size()));
  return out.commit() ? kExitOk : kExitInvalid;
}

}  // namespace animcurve::cli
