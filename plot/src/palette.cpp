// The colours of channels in pictures (animcurve/plot/palette.hpp).
#include <animcurve/plot/palette.hpp>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <limits>
#include <numbers>
#include <utility>

namespace animcurve {

namespace {

using Lab = std::array<double, 3>;

constexpr double kDeg = std::numbers::pi / 180.0;

// The lightness, chroma and hue (degrees) a channel's colour aims at, and the ranges searched.
constexpr double kLightnessMin = 52, kLightnessMax = 80, kLightnessStep = 2;
constexpr double kChromaMin = 20, kChromaMax = 80, kChromaStep = 5;
constexpr double kHueStep = 4;
constexpr double kTargetChroma = 52;
constexpr std::size_t kWindow = 23;   // the channels before one that it must differ from
constexpr std::size_t kNearest = 24;  // the nearest candidates that fit, ranked by CIEDE2000
// The colours are picked half a unit apart beyond kPaletteMinDelta, so that another sRGB to
// CIELAB conversion (rounded matrices, another white) still finds them ΔE00 ≥ 10 apart.
constexpr double kPickDelta = kPaletteMinDelta + 0.5;

double linear(double c) { return c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4); }
double gamma(double c) {
  return c <= 0.0031308 ? 12.92 * c : 1.055 * std::pow(c, 1.0 / 2.4) - 0.055;
}

// D65 reference white; the CIE constants of the L*a*b* transfer function.
constexpr double kXn = 0.95047, kYn = 1.0, kZn = 1.08883;
constexpr double kEpsilon = 216.0 / 24389.0, kKappa = 24389.0 / 27.0;

double f_lab(double t) { return t > kEpsilon ? std::cbrt(t) : (kKappa * t + 16.0) / 116.0; }
double f_inverse(double f) {
  const double cube = f * f * f;
  return cube > kEpsilon ? cube : (116.0 * f - 16.0) / kKappa;
}

Lab rgb_to_lab(double r, double g, double b) {
  r = linear(r);
  g = linear(g);
  b = linear(b);
  const double x = 0.4124564 * r + 0.3575761 * g + 0.1804375 * b;
  const double y = 0.2126729 * r + 0.7151522 * g + 0.0721750 * b;
  const double z = 0.0193339 * r + 0.1191920 * g + 0.9503041 * b;
  const double fx = f_lab(x / kXn), fy = f_lab(y / kYn), fz = f_lab(z / kZn);
  return {116.0 * fy - 16.0, 500.0 * (fx - fy), 200.0 * (fy - fz)};
}

// The sRGB colour of a CIELAB one, false when it lies outside the gamut.
bool lab_to_rgb(const Lab& lab, std::array<double, 3>& rgb) {
  const double fy = (lab[0] + 16.0) / 116.0;
  const double fx = fy + lab[1] / 500.0, fz = fy - lab[2] / 200.0;
  const double x = kXn * f_inverse(fx), y = kYn * f_inverse(fy), z = kZn * f_inverse(fz);
  const double lin[3] = {3.2404542 * x - 1.5371385 * y - 0.4985314 * z,
                         -0.9692660 * x + 1.8760108 * y + 0.0415560 * z,
                         0.0556434 * x - 0.2040259 * y + 1.0572252 * z};
  for (int k = 0; k < 3; ++k) {
    if (!(lin[k] >= 0.0 && lin[k] <= 1.0)) return false;
    rgb[static_cast<std::size_t>(k)] = gamma(lin[k]);
  }
  return true;
}

std::string hex(const std::array<int, 3>& rgb) {
  char buffer[8];
  std::snprintf(buffer, sizeof buffer, "#%02x%02x%02x", rgb[0], rgb[1], rgb[2]);
  return buffer;
}

Lab lch(double l, double c, double h_degrees) {
  return {l, c * std::cos(h_degrees * kDeg), c * std::sin(h_degrees * kDeg)};
}

struct Candidate {
  std::string hex;
  Lab lab;
};

// Every in-gamut colour of the search grid (as 8-bit sRGB, its L*a*b* recomputed from the
// rounded bytes) that stays visible on both backgrounds.
const std::vector<Candidate>& candidates() {
  static const std::vector<Candidate> all = [] {
    std::vector<Candidate> out;
    const Lab dark = srgb_to_lab(kViewBackground), white = srgb_to_lab("#ffffff");
    for (double l = kLightnessMin; l <= kLightnessMax; l += kLightnessStep) {
      for (double c = kChromaMin; c <= kChromaMax; c += kChromaStep) {
        for (double h = 0; h < 360; h += kHueStep) {
          std::array<double, 3> rgb{};
          if (!lab_to_rgb(lch(l, c, h), rgb)) continue;
          std::array<int, 3> bytes{};
          for (std::size_t k = 0; k < 3; ++k) {
            bytes[k] = static_cast<int>(std::lround(std::clamp(rgb[k], 0.0, 1.0) * 255));
          }
          Candidate cand{hex(bytes), {}};
          cand.lab = srgb_to_lab(cand.hex);
          if (ciede2000(cand.lab, dark) < kPaletteMinDeltaDark ||
              ciede2000(cand.lab, white) < kPaletteMinDeltaWhite)
            continue;
          out.push_back(std::move(cand));
        }
      }
    }
    return out;
  }();
  return all;
}

}  // namespace

std::string_view palette_node(std::string_view name) { return name.substr(0, name.find('.')); }

std::array<double, 3> srgb_to_lab(std::string_view h) {
  auto byte = [&](std::size_t at) {
    unsigned value = 0;
    for (std::size_t k = at; k < at + 2 && k < h.size(); ++k) {
      const char c = h[k];
      value = value * 16 + static_cast<unsigned>(c >= '0' && c <= '9'   ? c - '0'
                                                 : c >= 'a' && c <= 'f' ? c - 'a' + 10
                                                 : c >= 'A' && c <= 'F' ? c - 'A' + 10
                                                                        : 0);
    }
    return value / 255.0;
  };
  const std::size_t at = !h.empty() && h[0] == '#' ? 1 : 0;
  return rgb_to_lab(byte(at), byte(at + 2), byte(at + 4));
}

double ciede2000(const Lab& p, const Lab& q) {
  const double pow25_7 = 6103515625.0;  // 25^7
  const double c1 = std::hypot(p[1], p[2]), c2 = std::hypot(q[1], q[2]);
  const double c_mean7 = std::pow(0.5 * (c1 + c2), 7.0);
  const double g = 0.5 * (1.0 - std::sqrt(c_mean7 / (c_mean7 + pow25_7)));
  const double a1 = (1.0 + g) * p[1], a2 = (1.0 + g) * q[1];
  const double cp1 = std::hypot(a1, p[2]), cp2 = std::hypot(a2, q[2]);
  auto hue = [](double b, double a) {
    if (a == 0.0 && b == 0.0) return 0.0;
    const double h = std::atan2(b, a) / kDeg;
    return h < 0 ? h + 360.0 : h;
  };
  const double h1 = hue(p[2], a1), h2 = hue(q[2], a2);
  const double dl = q[0] - p[0], dc = cp2 - cp1;
  double dh = 0.0;
  if (cp1 * cp2 != 0.0) {
    dh = h2 - h1;
    if (dh > 180.0) dh -= 360.0;
    if (dh < -180.0) dh += 360.0;
  }
  const double d_big_h = 2.0 * std::sqrt(cp1 * cp2) * std::sin(0.5 * dh * kDeg);
  const double l_mean = 0.5 * (p[0] + q[0]), c_mean = 0.5 * (cp1 + cp2);
  double h_mean = h1 + h2;
  if (cp1 * cp2 != 0.0) {
    if (std::abs(h1 - h2) <= 180.0) {
      h_mean = 0.5 * (h1 + h2);
    } else {
      h_mean = h1 + h2 < 360.0 ? 0.5 * (h1 + h2 + 360.0) : 0.5 * (h1 + h2 - 360.0);
    }
  }
  const double t =
      1.0 - 0.17 * std::cos((h_mean - 30.0) * kDeg) + 0.24 * std::cos(2.0 * h_mean * kDeg) +
      0.32 * std::cos((3.0 * h_mean + 6.0) * kDeg) - 0.20 * std::cos((4.0 * h_mean - 63.0) * kDeg);
  const double d_theta = 30.0 * std::exp(-std::pow((h_mean - 275.0) / 25.0, 2.0));
  const double c_mean_7 = std::pow(c_mean, 7.0);
  const double rc = 2.0 * std::sqrt(c_mean_7 / (c_mean_7 + pow25_7));
  const double l50 = (l_mean - 50.0) * (l_mean - 50.0);
  const double sl = 1.0 + 0.015 * l50 / std::sqrt(20.0 + l50);
  const double sc = 1.0 + 0.045 * c_mean;
  const double sh = 1.0 + 0.015 * c_mean * t;
  const double rt = -std::sin(2.0 * d_theta * kDeg) * rc;
  const double x = dl / sl, y = dc / sc, z = d_big_h / sh;
  return std::sqrt(std::max(0.0, x * x + y * y + z * z + rt * y * z));
}

std::vector<std::string> channel_colours(std::span<const std::string> names) {
  // The nodes in the order of their first channel, and each channel's place in its node.
  std::vector<std::string_view> nodes;
  std::vector<std::size_t> node_of(names.size()), member(names.size());
  std::vector<std::size_t> node_size;
  for (std::size_t i = 0; i < names.size(); ++i) {
    const std::string_view node = palette_node(names[i]);
    auto it = std::find(nodes.begin(), nodes.end(), node);
    if (it == nodes.end()) {
      nodes.push_back(node);
      node_size.push_back(0);
      it = nodes.end() - 1;
    }
    node_of[i] = static_cast<std::size_t>(it - nodes.begin());
    member[i] = node_size[node_of[i]]++;
  }
  const double node_count = static_cast<double>(std::max<std::size_t>(1, nodes.size()));
  const double spacing = nodes.size() <= 12 ? 360.0 / node_count : 137.508;
  const double spread = std::min(40.0, 0.6 * std::min(spacing, 360.0 / 12.0 * 2.0));

  const std::vector<Candidate>& all = candidates();
  std::vector<std::string> out;
  std::vector<Lab> chosen;
  out.reserve(names.size());
  for (std::size_t i = 0; i < names.size(); ++i) {
    const double n = static_cast<double>(node_size[node_of[i]]), m = static_cast<double>(member[i]);
    const double node_hue = 20.0 + spacing * static_cast<double>(node_of[i]);
    const double offset = n > 1 ? (m / (n - 1) - 0.5) * spread : 0.0;
    const double lightness = 58.0 + 9.0 * static_cast<double>(member[i] % 3);
    const Lab target = lch(lightness, kTargetChroma, std::fmod(node_hue + offset, 360.0));
    // Of the candidates that differ enough from the window before it, the nearest to the
    // target: the first kNearest of them in CIELAB distance, ranked by CIEDE2000. When none
    // differs enough, the one that differs most.
    const std::size_t from = chosen.size() > kWindow ? chosen.size() - kWindow : 0;
    auto differs = [&](std::size_t k) {
      for (std::size_t j = from; j < chosen.size(); ++j) {
        if (ciede2000(all[k].lab, chosen[j]) < kPickDelta) return false;
      }
      return true;
    };
    std::vector<std::pair<double, std::size_t>> near(all.size());
    for (std::size_t k = 0; k < all.size(); ++k) {
      const Lab& c = all[k].lab;
      const double d0 = c[0] - target[0], d1 = c[1] - target[1], d2 = c[2] - target[2];
      near[k] = {d0 * d0 + d1 * d1 + d2 * d2, k};
    }
    std::sort(near.begin(), near.end());
    std::size_t pick = all.size(), passed = 0;
    double best = std::numeric_limits<double>::infinity();
    for (std::size_t r = 0; r < near.size() && passed < kNearest; ++r) {
      const std::size_t k = near[r].second;
      if (!differs(k)) continue;
      ++passed;
      if (const double d = ciede2000(all[k].lab, target); d < best) {
        best = d;
        pick = k;
      }
    }
    if (pick == all.size()) {
      double widest = -1;
      for (std::size_t k = 0; k < all.size(); ++k) {
        double gap = std::numeric_limits<double>::infinity();
        for (std::size_t j = from; j < chosen.size(); ++j) {
          gap = std::min(gap, ciede2000(all[k].lab, chosen[j]));
        }
        if (gap > widest) {
          widest = gap;
          pick = k;
        }
      }
    }
    out.push_back(all[pick].hex);
    chosen.push_back(all[pick].lab);
  }
  return out;
}

std::vector<std::string> channel_colours(std::span<const Channel> channels) {
  std::vector<std::string> names;
  names.reserve(channels.size());
  for (const Channel& c : channels) names.push_back(c.name());
  return channel_colours(names);
}

}  // namespace animcurve
