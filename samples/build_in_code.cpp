// Builds channels in code — no JSON — and evaluates them: a looping Catmull-Rom, a Bézier with
// a regressive handle that the build repairs (and reports), and a Hermite with glTF-style
// slopes; prints their values over one loop length.
//   sample_build_in_code
#include <cstdio>
#include <string>
#include <vector>

#include <animcurve/animcurve.hpp>

namespace {

animcurve::ChannelSpec spec(const char* name, animcurve::CurveType curve,
                            std::vector<glm::dvec2> points) {
  animcurve::ChannelSpec s;
  s.name = name;
  s.curve = curve;
  s.points = std::move(points);
  return s;
}

}  // namespace

int main() {
  constexpr double kLength = 2.0;  // the animation (loop) length L in seconds

  std::vector<animcurve::ChannelSpec> specs;

  // A loop: phantom keys make the seam as smooth as any other key (C1 for Catmull-Rom).
  animcurve::ChannelSpec sway =
      spec("sway", animcurve::CurveType::catmull_rom, {{0, 0}, {0.5, 10}, {1, 0}, {1.5, -10}});
  sway.wrap = true;
  sway.period = kLength;
  specs.push_back(sway);

  // A Bézier whose first handle reaches past the next key: t(u) would run backwards, so the
  // build scales the handles back (keep-ratio) and reports it.
  animcurve::ChannelSpec ease =
      spec("ease", animcurve::CurveType::bezier, {{0, 0}, {1.4, 0}, {0.6, 1}, {1, 1}});
  ease.post = animcurve::Extrapolation::hold;
  specs.push_back(ease);

  // Hermite keys with slopes dθ/dt, as glTF CUBICSPLINE or Unity store them; cycles after.
  animcurve::ChannelSpec bounce =
      spec("bounce", animcurve::CurveType::hermite, {{0, 0}, {0.5, 1}, {1, 0}});
  bounce.slope_rule = animcurve::SlopeRule::given;
  bounce.slopes = {{0, 4}, {0, 0}, {-4, 0}};
  bounce.post = animcurve::Extrapolation::cycle;
  specs.push_back(bounce);

  std::vector<animcurve::Channel> channels;
  for (const animcurve::ChannelSpec& s : specs) {
    animcurve::ChannelBuild b = animcurve::Channel::build(s);
    if (!b.ok()) {
      for (const animcurve::SpecError& e : b.errors) {
        std::fprintf(stderr, "%s: %s: %s\n", s.name.c_str(), e.where.c_str(), e.message.c_str());
      }
      return 2;
    }
    for (const animcurve::Repair& r : b.channel->repairs()) {
      std::printf("%s: segment %zu repaired (%s): widths (%g, %g) -> (%g, %g)\n", s.name.c_str(),
                  r.segment, std::string(animcurve::to_string(r.mode)).c_str(), r.old_l1, r.old_l2,
                  r.new_l1, r.new_l2);
    }
    channels.push_back(std::move(*b.channel));
  }

  for (const animcurve::Channel& c : channels) {
    // Only a wrapped channel loops; the others are clips with extrapolation.
    const std::string kind =
        c.wraps() ? "loop, seam " + std::string(animcurve::to_string(
                                        animcurve::analyze_loop_seam(c, kLength).continuity))
                  : "clip";
    std::printf("%-7s %-14s", c.name().c_str(), kind.c_str());
    for (double t = 0; t <= kLength + 1e-9; t += 0.25) std::printf(" %7.3f", c.value(t));
    std::printf("\n");
  }
  return 0;
}
