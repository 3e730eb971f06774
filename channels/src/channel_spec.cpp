#include <animcurve/channels/channel_spec.hpp>

#include <algorithm>
#include <cstddef>
#include <iterator>
#include <vector>

namespace animcurve {
namespace {

template <class Enum, std::size_t N>
std::optional<Enum> parse_name(const std::string_view (&names)[N], std::string_view name) {
  for (std::size_t i = 0; i < N; ++i) {
    if (names[i] == name) return static_cast<Enum>(i);
  }
  return std::nullopt;
}

// Case-insensitive edit distance for "did you mean": insertions, deletions, substitutions and
// transpositions of two neighbouring letters ("fsp" for "fps") each count one (the optimal
// string alignment distance).
std::size_t edit_distance(std::string_view a, std::string_view b) {
  const auto lower = [](char c) { return c >= 'A' && c <= 'Z' ? char(c - 'A' + 'a') : c; };
  const std::size_t w = b.size() + 1;
  std::vector<std::size_t> d((a.size() + 1) * w);
  for (std::size_t j = 0; j <= b.size(); ++j) d[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    d[i * w] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const bool same = lower(a[i - 1]) == lower(b[j - 1]);
      std::size_t best =
          std::min({d[(i - 1) * w + j] + 1, d[i * w + j - 1] + 1, d[(i - 1) * w + j - 1] + !same});
      if (i > 1 && j > 1 && lower(a[i - 1]) == lower(b[j - 2]) &&
          lower(a[i - 2]) == lower(b[j - 1])) {
        best = std::min(best, d[(i - 2) * w + j - 2] + 1);
      }
      d[i * w + j] = best;
    }
  }
  return d[a.size() * w + b.size()];
}

}  // namespace

std::string_view closest_name(std::string_view name, std::span<const std::string_view> names) {
  if (name.size() > 32) return {};
  std::string_view best;
  std::size_t best_distance = std::max<std::size_t>(1, std::min<std::size_t>(2, name.size() / 3));
  for (const std::string_view n : names) {
    const std::size_t d = edit_distance(name, n);
    if (d <= best_distance) {
      best = n;
      best_distance = d;
      if (d == 0) break;
    }
  }
  return best;
}

static_assert(std::size(kErrorKindNames) == static_cast<std::size_t>(ErrorKind::io) + 1,
              "one name per ErrorKind");
std::string_view to_string(ErrorKind k) { return kErrorKindNames[static_cast<std::size_t>(k)]; }

std::string_view to_string(CurveType c) { return kCurveNames[static_cast<std::size_t>(c)]; }
std::string_view to_string(Extrapolation e) {
  return kExtrapolationNames[static_cast<std::size_t>(e)];
}
std::string_view to_string(RegressionMode r) {
  return kRegressionNames[static_cast<std::size_t>(r)];
}
std::string_view to_string(SlopeRule s) {
  switch (s) {
    case SlopeRule::given: return "given";
    case SlopeRule::automatic: return "auto";
    case SlopeRule::monotone: return "monotone";
  }
  return "auto";
}

std::string_view to_string(Interp i) {
  if (i == Interp::slerp) return "slerp";
  return kInterpNames[static_cast<std::size_t>(i)];
}
std::string_view to_string(Ease e) { return kEaseNames[static_cast<std::size_t>(e)]; }
std::string_view to_string(TangentRule r) { return kTangentRuleNames[static_cast<std::size_t>(r)]; }
std::string_view to_string(Smoothing s) { return kSmoothingNames[static_cast<std::size_t>(s)]; }

std::optional<Interp> parse_interp(std::string_view name) {
  return parse_name<Interp>(kInterpNames, name);
}
std::optional<Ease> parse_ease(std::string_view name) { return parse_name<Ease>(kEaseNames, name); }
std::optional<TangentRule> parse_tangent_rule(std::string_view name) {
  if (name == "vector") return TangentRule::linear;
  if (name == "given") return std::nullopt;
  return parse_name<TangentRule>(kTangentRuleNames, name);
}
std::optional<Smoothing> parse_smoothing(std::string_view name) {
  return parse_name<Smoothing>(kSmoothingNames, name);
}

std::optional<CurveType> parse_curve_type(std::string_view name) {
  return parse_name<CurveType>(kCurveNames, name);
}
std::optional<Extrapolation> parse_extrapolation(std::string_view name) {
  return parse_name<Extrapolation>(kExtrapolationNames, name);
}
std::optional<RegressionMode> parse_regression_mode(std::string_view name) {
  return parse_name<RegressionMode>(kRegressionNames, name);
}

}  // namespace animcurve
