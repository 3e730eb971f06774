// The check of a built scene (check.hpp).
#include <animcurve/io/check.hpp>

namespace animcurve {

CheckReport check_scene(const Scene& scene, std::span<const Channel> channels,
                        std::optional<bool> loop, bool strict) {
  CheckReport out;
  out.name = scene.name;
  out.duration = scene.duration;
  out.fps = scene.fps;
  out.loop = loop.value_or(scene.loop);
  out.strict = strict;
  // A quaternion track's components all changing sign is the same rotation: no jump, and at the
  // seam the rotation is compared (report.hpp, channel_findings).
  SceneFindings findings = scene_findings(
      channels, scene.tracks, out.loop ? std::optional<double>(scene.duration) : std::nullopt);
  out.ok = findings.ok(strict);
  out.sign_flips = sign_flips(channels, scene.tracks);
  out.channels.resize(channels.size());
  for (std::size_t i = 0; i < channels.size(); ++i) {
    ChannelCheck& c = out.channels[i];
    static_cast<ChannelFindings&>(c) = std::move(findings.channels[i]);
    c.channel = &channels[i];
    c.warning = time_resolution_warning(channels[i]);
    out.pops += c.pops();
    out.kinks += c.kinks();
    out.repairs += channels[i].repairs().size();
  }
  return out;
}

}  // namespace animcurve
