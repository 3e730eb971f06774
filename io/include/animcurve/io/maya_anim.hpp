// Writing a scene as Maya animation curves (.anim, animImportExport's ASCII format, animVersion
// 1.1; docs/interop.md, "Maya .anim"). Reading .anim is load_scene_file's (io/scene.hpp): a file
// named *.anim is read as one.
//
// Every scalar channel becomes one anim curve NODE.ATTRIBUTE (the name split at its first '.')
// with weighted fixed tangents at every knot of the built channel, so Maya reproduces each
// segment that is a cubic Bézier in time exactly: Bézier, Hermite, and the B-spline, C2 and
// Catmull-Rom curves through their Bézier segments. Held and held-next segments become step and
// stepnext keys, linear ones linear tangents; easing and slerp segments are baked into Hermite
// pieces within a tolerance.
#pragma once

#include <cstddef>
#include <span>
#include <string>
#include <vector>

#include <animcurve/channels/channel.hpp>
#include <animcurve/io/scene.hpp>

namespace animcurve {

struct MayaAnimExportOptions {
  // A baked segment deviates from the exact curve by at most tolerance × (1 + the channel's
  // value range over its keyed span).
  double tolerance = 1e-5;
  std::string maya_version;  // the header's mayaVersion, one word ("" writes "animcurve")
};

// How one channel was written.
struct MayaAnimChannelReport {
  std::string name;    // the scene's channel name
  std::string curve;   // NODE.ATTRIBUTE as written
  std::string output;  // "linear", "angular" or "unitless"
  // The curve type whose Bézier segments were written when the channel is a b-spline,
  // catmull-rom or c2-interpolating curve (to_string(CurveType)); "" otherwise.
  std::string converted;
  std::size_t keys = 0;    // keys written
  bool exact = true;       // false when a segment was baked or a dual value dropped
  std::size_t baked = 0;   // easing and slerp segments baked
  double range = 0.0;      // the channel's value range over its knots
  double deviation = 0.0;  // the largest measured |written − exact| of the baked segments
  std::vector<double> dual_values;
  // Times of jumps inside baked segments (expo easing's at its start): .anim holds none, the
  // written curve passes each within a width of about 1e-12 of the segment, where the
  // deviation is measured beyond the tolerance.
  std::vector<double> jumps;  // times of dual-valued keys written with their value only
};

struct MayaAnimExport {
  std::string text;  // the file, empty after errors
  std::vector<MayaAnimChannelReport> channels;
  // Channels not written: quaternion track components (a rotation is no scalar curve) and
  // names .anim cannot hold (white space, ';', '{', '}', a node or attribute starting with '#' or
  // '//'), each with the reason.
  std::vector<std::string> skipped;
  // Nothing is written when there are errors (their `file` is empty: the caller names it).
  std::vector<SceneError> errors;
  bool ok() const { return errors.empty(); }
};

// Writes the scene's channels as a .anim file: timeUnit from the scene's fps (a named unit
// when one matches, else NNfps), startTime 0 and endTime the duration in frames. `channels`
// are the scene's built channels (build_channels), indexed like scene.channels.
MayaAnimExport export_maya_anim(const Scene& scene, std::span<const Channel> channels,
                                const MayaAnimExportOptions& options = {});

}  // namespace animcurve
