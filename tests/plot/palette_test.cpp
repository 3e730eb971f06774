// The channels' colours (animcurve/plot/palette.hpp) judged with a CIEDE2000 computed here from
// the formula of Sharma, Wu and Dalal (2005), itself checked against the 34 test pairs of their
// Table 1: any two of the first 24 channels differ by ΔE00 ≥ 10, every colour stands out from
// the view's background, and the channels of one node keep to one hue family. The plot's overlay
// and the view's data use these colours.
#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <regex>
#include <set>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <animcurve/io/scene.hpp>
#include <animcurve/plot/palette.hpp>
#include <animcurve/plot/svg.hpp>
#include <animcurve/plot/view.hpp>

namespace animcurve {
namespace {

using Lab = std::array<double, 3>;
constexpr double kPi = std::numbers::pi;

double degrees(double radians) { return radians * 180.0 / kPi; }
double radians(double degrees) { return degrees * kPi / 180.0; }

// CIEDE2000, written from the paper's equations (1)–(24).
double delta_e_2000(const Lab& x, const Lab& y) {
  const double L1 = x[0], a1 = x[1], b1 = x[2], L2 = y[0], a2 = y[1], b2 = y[2];
  const double Cab = (std::sqrt(a1 * a1 + b1 * b1) + std::sqrt(a2 * a2 + b2 * b2)) / 2;
  const double G = 0.5 * (1 - std::sqrt(std::pow(Cab, 7) / (std::pow(Cab, 7) + std::pow(25.0, 7))));
  const double ap1 = (1 + G) * a1, ap2 = (1 + G) * a2;
  const double Cp1 = std::sqrt(ap1 * ap1 + b1 * b1), Cp2 = std::sqrt(ap2 * ap2 + b2 * b2);
  auto h = [](double b, double ap) {
    if (b == 0 && ap == 0) return 0.0;
    double v = degrees(std::atan2(b, ap));
    return v < 0 ? v + 360 : v;
  };
  const double hp1 = h(b1, ap1), hp2 = h(b2, ap2);
  const double dLp = L2 - L1, dCp = Cp2 - Cp1;
  double dhp = 0;
  if (Cp1 * Cp2 != 0) {
    dhp = hp2 - hp1;
    if (dhp > 180) {
      dhp -= 360;
    } else if (dhp < -180) {
      dhp += 360;
    }
  }
  const double dHp = 2 * std::sqrt(Cp1 * Cp2) * std::sin(radians(dhp / 2));
  const double Lp = (L1 + L2) / 2, Cp = (Cp1 + Cp2) / 2;
  double hp = hp1 + hp2;
  if (Cp1 * Cp2 != 0) {
    if (std::abs(hp1 - hp2) <= 180) {
      hp = (hp1 + hp2) / 2;
    } else if (hp1 + hp2 < 360) {
      hp = (hp1 + hp2 + 360) / 2;
    } else {
      hp = (hp1 + hp2 - 360) / 2;
    }
  }
  const double T = 1 - 0.17 * std::cos(radians(hp - 30)) + 0.24 * std::cos(radians(2 * hp)) +
                   0.32 * std::cos(radians(3 * hp + 6)) - 0.20 * std::cos(radians(4 * hp - 63));
  const double dtheta = 30 * std::exp(-((hp - 275) / 25) * ((hp - 275) / 25));
  const double RC = 2 * std::sqrt(std::pow(Cp, 7) / (std::pow(Cp, 7) + std::pow(25.0, 7)));
  const double SL = 1 + 0.015 * (Lp - 50) * (Lp - 50) / std::sqrt(20 + (Lp - 50) * (Lp - 50));
  const double SC = 1 + 0.045 * Cp, SH = 1 + 0.015 * Cp * T;
  const double RT = -std::sin(radians(2 * dtheta)) * RC;
  return std::sqrt((dLp / SL) * (dLp / SL) + (dCp / SC) * (dCp / SC) + (dHp / SH) * (dHp / SH) +
                   RT * (dCp / SC) * (dHp / SH));
}

// sRGB (IEC 61966-2-1) to CIELAB with the D65 white of the sRGB primaries.
Lab lab_of(const std::string& hex) {
  EXPECT_TRUE(std::regex_match(hex, std::regex("#[0-9a-f]{6}"))) << hex;
  double rgb[3];
  for (int k = 0; k < 3; ++k) {
    const double c = std::stoi(hex.substr(1 + 2 * k, 2), nullptr, 16) / 255.0;
    rgb[k] = c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4);
  }
  const double X = 0.4124 * rgb[0] + 0.3576 * rgb[1] + 0.1805 * rgb[2];
  const double Y = 0.2126 * rgb[0] + 0.7152 * rgb[1] + 0.0722 * rgb[2];
  const double Z = 0.0193 * rgb[0] + 0.1192 * rgb[1] + 0.9505 * rgb[2];
  auto f = [](double t) {
    return t > std::pow(6.0 / 29, 3) ? std::cbrt(t) : t / (3 * std::pow(6.0 / 29, 2)) + 4.0 / 29;
  };
  const double fx = f(X / 0.9505), fy = f(Y), fz = f(Z / 1.0890);
  return {116 * fy - 16, 500 * (fx - fy), 200 * (fy - fz)};
}

TEST(Palette, DeltaE2000OfTheTestPairsOfSharmaWuDalal) {
  struct Pair {
    Lab a, b;
    double de;
  };
  const Pair pairs[] = {
      {{50.0000, 2.6772, -79.7751}, {50.0000, 0.0000, -82.7485}, 2.0425},
      {{50.0000, 3.1571, -77.2803}, {50.0000, 0.0000, -82.7485}, 2.8615},
      {{50.0000, 2.8361, -74.0200}, {50.0000, 0.0000, -82.7485}, 3.4412},
      {{50.0000, -1.3802, -84.2814}, {50.0000, 0.0000, -82.7485}, 1.0000},
      {{50.0000, -1.1848, -84.8006}, {50.0000, 0.0000, -82.7485}, 1.0000},
      {{50.0000, -0.9009, -85.5211}, {50.0000, 0.0000, -82.7485}, 1.0000},
      {{50.0000, 0.0000, 0.0000}, {50.0000, -1.0000, 2.0000}, 2.3669},
      {{50.0000, -1.0000, 2.0000}, {50.0000, 0.0000, 0.0000}, 2.3669},
      {{50.0000, 2.4900, -0.0010}, {50.0000, -2.4900, 0.0009}, 7.1792},
      {{50.0000, 2.4900, -0.0010}, {50.0000, -2.4900, 0.0010}, 7.1792},
      {{50.0000, 2.4900, -0.0010}, {50.0000, -2.4900, 0.0011}, 7.2195},
      {{50.0000, 2.4900, -0.0010}, {50.0000, -2.4900, 0.0012}, 7.2195},
      {{50.0000, -0.0010, 2.4900}, {50.0000, 0.0009, -2.4900}, 4.8045},
      {{50.0000, -0.0010, 2.4900}, {50.0000, 0.0010, -2.4900}, 4.8045},
      {{50.0000, -0.0010, 2.4900}, {50.0000, 0.0011, -2.4900}, 4.7461},
      {{50.0000, 2.5000, 0.0000}, {50.0000, 0.0000, -2.5000}, 4.3065},
      {{50.0000, 2.5000, 0.0000}, {73.0000, 25.0000, -18.0000}, 27.1492},
      {{50.0000, 2.5000, 0.0000}, {61.0000, -5.0000, 29.0000}, 22.8977},
      {{50.0000, 2.5000, 0.0000}, {56.0000, -27.0000, -3.0000}, 31.9030},
      {{50.0000, 2.5000, 0.0000}, {58.0000, 24.0000, 15.0000}, 19.4535},
      {{50.0000, 2.5000, 0.0000}, {50.0000, 3.1736, 0.5854}, 1.0000},
      {{50.0000, 2.5000, 0.0000}, {50.0000, 3.2972, 0.0000}, 1.0000},
      {{50.0000, 2.5000, 0.0000}, {50.0000, 1.8634, 0.5757}, 1.0000},
      {{50.0000, 2.5000, 0.0000}, {50.0000, 3.2592, 0.3350}, 1.0000},
      {{60.2574, -34.0099, 36.2677}, {60.4626, -34.1751, 39.4387}, 1.2644},
      {{63.0109, -31.0961, -5.8663}, {62.8187, -29.7946, -4.0864}, 1.2630},
      {{61.2901, 3.7196, -5.3901}, {61.4292, 2.2480, -4.9620}, 1.8731},
      {{35.0831, -44.1164, 3.7933}, {35.0232, -40.0716, 1.5901}, 1.8645},
      {{22.7233, 20.0904, -46.6940}, {23.0331, 14.9730, -42.5619}, 2.0373},
      {{36.4612, 47.8580, 18.3852}, {36.2715, 50.5065, 21.2231}, 1.4146},
      {{90.8027, -2.0831, 1.4410}, {91.1528, -1.6435, 0.0447}, 1.4441},
      {{90.9257, -0.5406, -0.9208}, {88.6381, -0.8985, -0.7239}, 1.5381},
      {{6.7747, -0.2908, -2.4247}, {5.8714, -0.0985, -2.2286}, 0.6377},
      {{2.0776, 0.0795, -1.1350}, {0.9033, -0.0636, -0.5514}, 0.9082},
  };
  for (std::size_t i = 0; i < std::size(pairs); ++i) {
    const Pair& p = pairs[i];
    EXPECT_NEAR(delta_e_2000(p.a, p.b), p.de, 5e-5) << "pair " << i + 1;
    EXPECT_NEAR(delta_e_2000(p.b, p.a), p.de, 5e-5) << "pair " << i + 1 << " swapped";
    // The library's own ΔE, which picks the colours, agrees.
    EXPECT_NEAR(ciede2000(p.a, p.b), p.de, 5e-5) << "pair " << i + 1;
  }
}

// The hue angle of a colour in CIELAB, degrees.
double hue(const Lab& c) { return std::fmod(degrees(std::atan2(c[2], c[1])) + 360, 360); }
double hue_distance(double a, double b) {
  const double d = std::fmod(std::abs(a - b), 360);
  return std::min(d, 360 - d);
}

void expect_a_good_palette(const std::vector<std::string>& names) {
  const std::vector<std::string> colours = channel_colours(names);
  ASSERT_EQ(colours.size(), names.size());
  const Lab background = lab_of("#23262b");
  const std::size_t n = std::min<std::size_t>(24, colours.size());
  double worst = 1e9;
  for (std::size_t i = 0; i < colours.size(); ++i) {
    EXPECT_GE(delta_e_2000(lab_of(colours[i]), background), 25.0) << names[i] << colours[i];
    if (i >= n) continue;
    for (std::size_t j = 0; j < i; ++j) {
      const double d = delta_e_2000(lab_of(colours[i]), lab_of(colours[j]));
      worst = std::min(worst, d);
      EXPECT_GE(d, 10.0) << names[i] << " " << colours[i] << " and " << names[j] << " "
                         << colours[j];
    }
  }
  // The same names, the same colours.
  EXPECT_EQ(channel_colours(names), colours);
}

std::vector<std::string> channel_names(const std::string& sample) {
  const std::string path = std::string(ANIMCURVE_SOURCE_DIR) + "/samples/" + sample;
  SceneLoad load = load_scene_file(path);
  EXPECT_TRUE(load.ok()) << path;
  if (!load.ok()) return {};
  SceneChannels built = build_channels(*load.scene, path);
  std::vector<std::string> names;
  for (const Channel& c : built.channels) names.push_back(c.name());
  return names;
}

TEST(Palette, TheFirst24ChannelsDifferClearly) {
  for (const char* sample : {"robot_arm.glb", "walk_cycle.json", "tracks.json", "pendulum.json"}) {
    SCOPED_TRACE(sample);
    expect_a_good_palette(channel_names(sample));
  }
  // Many channels of a few nodes, one node of 24, and 60 nodes of one channel each.
  std::vector<std::string> few, one, many;
  for (int node = 0; node < 4; ++node) {
    for (const char* p : {"t.x", "t.y", "t.z", "r.x", "r.y", "r.z", "r.w", "s.x", "s.y", "s.z"})
      few.push_back("node" + std::to_string(node) + "." + p);
  }
  for (int k = 0; k < 24; ++k) one.push_back("hips.weights." + std::to_string(k));
  for (int k = 0; k < 60; ++k) many.push_back("joint" + std::to_string(k));
  for (const auto* names : {&few, &one, &many}) expect_a_good_palette(*names);
}

// A node's channels keep to its hue family: each channel's hue is nearer its own node's mean
// hue than any other node's.
TEST(Palette, ANodesChannelsShareAHueFamily) {
  for (const char* sample : {"robot_arm.glb", "tracks.json"}) {
    SCOPED_TRACE(sample);
    const std::vector<std::string> names = channel_names(sample);
    const std::vector<std::string> colours = channel_colours(names);
    std::vector<std::string> nodes;
    for (const std::string& name : names) {
      const std::string node = name.substr(0, name.find('.'));
      if (std::find(nodes.begin(), nodes.end(), node) == nodes.end()) nodes.push_back(node);
    }
    ASSERT_GT(nodes.size(), 1u);
    std::vector<double> mean(nodes.size());
    for (std::size_t k = 0; k < nodes.size(); ++k) {
      double x = 0, y = 0;
      for (std::size_t i = 0; i < names.size(); ++i) {
        if (names[i].substr(0, names[i].find('.')) != nodes[k]) continue;
        x += std::cos(radians(hue(lab_of(colours[i]))));
        y += std::sin(radians(hue(lab_of(colours[i]))));
      }
      mean[k] = std::fmod(degrees(std::atan2(y, x)) + 360, 360);
    }
    for (std::size_t i = 0; i < names.size(); ++i) {
      const std::string node = names[i].substr(0, names[i].find('.'));
      const std::size_t own =
          static_cast<std::size_t>(std::find(nodes.begin(), nodes.end(), node) - nodes.begin());
      const double h = hue(lab_of(colours[i]));
      for (std::size_t k = 0; k < nodes.size(); ++k) {
        if (k == own) continue;
        EXPECT_LT(hue_distance(h, mean[own]), hue_distance(h, mean[k]))
            << names[i] << " " << colours[i] << " is nearer " << nodes[k];
      }
    }
  }
}

// The overlay's curves and the view's data carry exactly these colours.
TEST(Palette, OverlayAndViewUseThePalette) {
  const std::string path = std::string(ANIMCURVE_SOURCE_DIR) + "/samples/walk_cycle.json";
  SceneLoad load = load_scene_file(path);
  ASSERT_TRUE(load.ok());
  SceneChannels built = build_channels(*load.scene, path);
  const std::vector<Channel>& channels = built.channels;
  const std::vector<std::string> want = channel_colours(channels);
  PlotOptions o;
  o.overlay = true;
  o.start = 0;
  o.end = 1;
  const std::string svg = plot_svg(channels, o);
  const std::regex curve(
      "<path class=\"curve\" data-channel=\"([^\"]*)\"[^>]* stroke=\"(#[0-9a-f]{6})\"");
  std::size_t found = 0;
  for (auto it = std::sregex_iterator(svg.begin(), svg.end(), curve); it != std::sregex_iterator();
       ++it, ++found) {
    ASSERT_LT(found, channels.size());
    EXPECT_EQ((*it)[1], channels[found].name());
    EXPECT_EQ((*it)[2], want[found]) << channels[found].name();
  }
  EXPECT_EQ(found, channels.size());

  ViewOptions v;
  const std::string html = view_html(channels, v);
  const std::string open = "<script type=\"application/json\" id=\"animcurve-data\">";
  const std::size_t start = html.find(open) + open.size();
  const nlohmann::json data =
      nlohmann::json::parse(html.substr(start, html.find("</script>", start) - start));
  ASSERT_EQ(data.at("channels").size(), channels.size());
  for (std::size_t i = 0; i < channels.size(); ++i) {
    EXPECT_EQ(data["channels"][i].at("colour"), want[i]);
  }
}

}  // namespace
}  // namespace animcurve
