// The check of a built scene: what `animcurve check` prints (as text or --format json) and
// Python's animcurve.check returns — per channel what building it did (repairs, value jumps, a
// dropped closing key), its time resolution warning and, for a loop, the seam at t = L → 0; and
// the verdict. Both print or convert this one report; neither recomputes any of it.
#pragma once

#include <cstddef>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include <animcurve/channels/channel.hpp>
#include <animcurve/channels/report.hpp>
#include <animcurve/io/scene.hpp>

namespace animcurve {

// One channel's part of the report: its findings (report.hpp) and the channel they are about.
struct ChannelCheck : ChannelFindings {
  const Channel* channel = nullptr;  // the checked channel, owned by the caller
  std::string warning;               // time_resolution_warning, "" when there is none
};

struct CheckReport {
  // The scene's.
  std::string name;
  double duration = 1.0;
  double fps = 30.0;
  bool loop = false;  // played as a loop: each channel has a seam
  bool strict = false;
  bool ok = true;  // SceneFindings::ok(strict): no pop (strict: and no kink, no repair)
  std::vector<ChannelCheck> channels;  // in scene order
  std::vector<SignFlip> sign_flips;    // of the scene's quaternion tracks (report.hpp)
  // How many channels pop and kink at the seam, and the repairs made in all channels.
  std::size_t pops = 0, kinks = 0, repairs = 0;
};

// The report of `channels`, built from `scene` (its tracks and timing): played as a loop when
// `loop` says so, else when the scene loops; `strict` also fails a kink or a repair. The
// report points into `channels`, which must outlive it.
CheckReport check_scene(const Scene& scene, std::span<const Channel> channels,
                        std::optional<bool> loop, bool strict);

}  // namespace animcurve
