// How the pictures (the SVG plot and the HTML view) show a quaternion track's components: as the
// track's normalised rotation, the value `animcurve eval` prints (evaluate_track,
// channels/track.hpp), written hemisphere-continuously (docs/channels.md, "Quaternion tracks in
// pictures"). q and −q are the same rotation; where the track's components arrive at a key as
// −q of the value they leave it with (a slerp taking the shorter arc to a key stored on the
// other hemisphere), the drawing goes on with −q so that the curves do not jump there. Each
// stretch between keys keeps the sign that puts its start on the hemisphere of the stretch
// before it, along the track from its first key (drawn as stored).
#pragma once

#include <cstddef>
#include <span>
#include <string_view>
#include <utility>
#include <vector>

#include <glm/vec3.hpp>

#include <animcurve/channels/channel.hpp>
#include <animcurve/channels/euler.hpp>
#include <animcurve/channels/track.hpp>

namespace animcurve {

class DrawnRotation {
 public:
  // `channels` holds the track's components at track.first; a track that is no quaternion, or
  // does not fit, is not valid() and draws nothing.
  DrawnRotation(std::span<const Channel> channels, const Track& track);
  bool valid() const { return valid_; }
  const Track& track() const { return track_; }
  // The components' channel: x, y, z, w for 0..3.
  const Channel& component(std::size_t c) const { return channels_[track_.first + c]; }

  // ±evaluate_track_sided: the normalised rotation and its slope at t (or its left limit at t),
  // times sign(t, left).
  TrackEvaluation evaluate(double t, bool left = false) const;
  // +1 or −1: the sign the drawing gives evaluate_track's quaternion at t.
  double sign(double t, bool left = false) const;

 private:
  double keyed_sign(double local, bool left) const;

  std::span<const Channel> channels_;
  Track track_;
  bool valid_ = false;
  std::vector<double> times_;     // the knots' times
  std::vector<double> signs_;     // the sign of the stretch leaving knot k
  double repetition_flip_ = 1.0;  // the sign change from one cycled repetition to the next
};

// The Euler angles of a quaternion track in degrees, made continuous (the view's Euler curves):
// quat_to_euler of the normalised rotation (channels/euler.hpp) in `order`, or the other angles
// of the same rotation (a + 180°, 180° − b, c + 180° for the angles a, b, c applied in order),
// each angle moved by whole turns (360°): of these the nearest to the value before it along
// `times`, the reference samples in increasing order (every time a picture evaluates lies among
// them or within a fraction of a turn of the one before it). At a time of `left_times` the
// reference holds the left limit, then the value.
class EulerCurves {
 public:
  EulerCurves(const DrawnRotation& rotation, RotationOrder order, std::span<const double> times,
              std::span<const double> left_times);
  RotationOrder order() const { return order_; }
  const DrawnRotation& rotation() const { return rotation_; }
  // The angles about x, y and z in degrees at t (or the left limit at t), and their slopes
  // (one-sided differences over 1e-6 s into the side's segment).
  glm::dvec3 value(double t, bool left = false) const;
  glm::dvec3 slope(double t, bool left = false) const;

 private:
  glm::dvec3 raw(double t, bool left) const;  // quat_to_euler in degrees
  glm::dvec3 nearest(const glm::dvec3& v, const glm::dvec3& ref) const;
  const DrawnRotation& rotation_;
  RotationOrder order_;
  std::vector<double> times_;
  std::vector<bool> left_;
  std::vector<glm::dvec3> values_;  // the continuous angles at the reference samples
};

// The quaternion tracks of the channels a picture shows: shown channel i is component
// component(i) of rotation(i) when its name is that component's (component_name) in `scene`
// (the channels Track::first indexes), else rotation(i) is null.
class ShownRotations {
 public:
  ShownRotations(std::span<const Channel> shown, std::span<const Channel> scene,
                 std::span<const Track> tracks);
  const DrawnRotation* rotation(std::size_t i) const;
  std::size_t component(std::size_t i) const { return i < which_.size() ? which_[i].second : 0; }

 private:
  std::vector<DrawnRotation> rotations_;
  std::vector<std::pair<std::ptrdiff_t, std::size_t>> which_;  // (index in rotations_ or −1, c)
};

}  // namespace animcurve
