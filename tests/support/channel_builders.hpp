// Test helpers shared by the suites that build channels in code.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include <animcurve/channels/channel.hpp>

namespace animcurve::test_support {

// The channel a spec builds. When it does not build, the test fails with the first error and
// gets a one-point channel of the same name, so the test goes on without a crash.
inline Channel build(const ChannelSpec& spec) {
  ChannelBuild b = Channel::build(spec);
  if (b.ok()) return std::move(*b.channel);
  ADD_FAILURE() << spec.name << ": build failed"
                << (b.errors.empty() ? std::string()
                                     : ": " + b.errors[0].where + " " + b.errors[0].message);
  ChannelSpec fallback;
  fallback.name = spec.name;
  fallback.points = {{0, 0}};
  return std::move(*Channel::build(fallback).channel);
}

// A curve-and-points spec with every other member at its default.
inline ChannelSpec points_spec(std::string name, CurveType curve, std::vector<glm::dvec2> points) {
  ChannelSpec s;
  s.name = std::move(name);
  s.curve = curve;
  s.points = std::move(points);
  return s;
}
inline ChannelSpec points_spec(CurveType curve, std::vector<glm::dvec2> points) {
  return points_spec("c", curve, std::move(points));
}

}  // namespace animcurve::test_support
