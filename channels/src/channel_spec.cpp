#include <animcurve/channels/channel_spec.hpp>

#include <cstddef>
#include <iterator>

namespace animcurve {
namespace {

template <class Enum, std::size_t N>
std::optional<Enum> parse_name(const std::string_view (&names)[N], std::string_view name) {
  for (std::size_t i = 0; i < N; ++i) {
    if (names[i] == name) return static_cast<Enum>(i);
  }
  return std::nullopt;
}

}  // namespace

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
