// Baked blobs (Sampler::save, Sampler::load; docs/baked-format.md): a loaded sampler gives the
// compiled one's floats bit for bit — every sample scene, channels of every curve type,
// extrapolation and key-form kind, through fresh and reused cursors, subsets and sample_frames —
// and load refuses every damaged or hostile blob with its reason, checked against an
// independent CRC-32 and an independent reading of the header.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include <animcurve/animcurve.hpp>

#include "channel_builders.hpp"

namespace animcurve {
namespace {

using test_support::build;
using test_support::points_spec;

constexpr double kInf = std::numeric_limits<double>::infinity();

// CRC-32 bit by bit (IEEE, reflected), independent of the library's table.
std::uint32_t crc32_bitwise(const std::byte* p, std::size_t n) {
  std::uint32_t c = 0xFFFFFFFFu;
  for (std::size_t i = 0; i < n; ++i) {
    c ^= static_cast<std::uint32_t>(p[i]);
    for (int k = 0; k < 8; ++k) c = (c >> 1) ^ (0xEDB88320u & (0u - (c & 1u)));
  }
  return ~c;
}

std::uint32_t get_u32(const std::vector<std::byte>& b, std::size_t at) {
  std::uint32_t v = 0;
  for (int k = 0; k < 4; ++k) v |= std::uint32_t{static_cast<std::uint8_t>(b[at + k])} << (8 * k);
  return v;
}
void put_u32(std::vector<std::byte>& b, std::size_t at, std::uint32_t v) {
  for (int k = 0; k < 4; ++k) b[at + k] = static_cast<std::byte>(v >> (8 * k));
}
void put_f64(std::vector<std::byte>& b, std::size_t at, double d) {
  const auto v = std::bit_cast<std::uint64_t>(d);
  for (int k = 0; k < 8; ++k) b[at + k] = static_cast<std::byte>(v >> (8 * k));
}
// The header's checksum made right again after a change to the payload.
void reseal(std::vector<std::byte>& b) {
  put_u32(b, 24, crc32_bitwise(b.data() + 32, b.size() - 32));
}

std::string refusal(const std::vector<std::byte>& blob) {
  try {
    (void)Sampler::load(blob);
  } catch (const SamplerBlobError& e) {
    return e.what();
  }
  return "(loaded)";
}

// Times that exercise every path: keys and their neighbours, between keys, far outside the
// range (repetitions, windows, huge and negative), in a forward run and random order.
std::vector<double> probe_times(const std::vector<Channel>& channels) {
  std::vector<double> times;
  for (const Channel& ch : channels) {
    for (const auto& k : ch.keys()) {
      times.push_back(k.x);
      times.push_back(std::nextafter(k.x, kInf));
      times.push_back(std::nextafter(k.x, -kInf));
    }
  }
  for (double t = -7.0; t < 12.0; t += 0.0137) times.push_back(t);
  for (const double t : {-1e300, -1e12, -123456.789, 1e9 + 0.25, 3e15, 1e300, 0.0, -0.0}) {
    times.push_back(t);
  }
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> any(-50.0, 50.0);
  for (int k = 0; k < 200; ++k) times.push_back(any(rng));
  return times;
}

void expect_same_bits(float a, float b, const std::string& where) {
  ASSERT_EQ(std::bit_cast<std::uint32_t>(a), std::bit_cast<std::uint32_t>(b)) << where;
}

// The loaded sampler against the compiled one: sample (one cursor each, reused across all times),
// a subset in reverse order, sample_frames, and a fresh cursor per time.
void expect_identical(const Sampler& compiled, const Sampler& loaded,
                      const std::vector<double>& times, const std::string& what) {
  ASSERT_EQ(compiled.channel_count(), loaded.channel_count()) << what;
  EXPECT_EQ(std::string(compiled.kernel()), std::string(loaded.kernel())) << what;
  EXPECT_EQ(compiled.segment_count(), loaded.segment_count()) << what;
  EXPECT_EQ(compiled.tolerance(), loaded.tolerance()) << what;
  EXPECT_EQ(compiled.fit_error(), loaded.fit_error()) << what;
  const std::size_t n = compiled.channel_count();
  SamplerCursor ca = compiled.make_cursor(), cb = loaded.make_cursor();
  SamplerCursor sa, sb;
  std::vector<float> a(n), b(n), fa(n), fb(n);
  std::vector<std::uint32_t> subset;
  for (std::size_t i = n; i-- > 0;) subset.push_back(static_cast<std::uint32_t>(i));
  std::vector<float> ua(n), ub(n);
  for (const double t : times) {
    compiled.sample(t, ca, a);
    loaded.sample(t, cb, b);
    SamplerCursor fresh_a, fresh_b;
    compiled.sample(t, fresh_a, fa);
    loaded.sample(t, fresh_b, fb);
    compiled.sample(t, sa, subset, ua);
    loaded.sample(t, sb, subset, ub);
    for (std::size_t c = 0; c < n; ++c) {
      const std::string where =
          what + ": channel " + std::to_string(c) + " at t = " + std::to_string(t);
      expect_same_bits(a[c], b[c], where + " (sample)");
      expect_same_bits(fa[c], fb[c], where + " (fresh cursor)");
      expect_same_bits(ua[c], ub[c], where + " (subset)");
      ASSERT_TRUE(std::isfinite(b[c])) << where;
    }
  }
  std::vector<float> frames_a(times.size() * n), frames_b(times.size() * n);
  SamplerCursor fa_cursor, fb_cursor;
  compiled.sample_frames(times, fa_cursor, frames_a);
  loaded.sample_frames(times, fb_cursor, frames_b);
  ASSERT_EQ(0, std::memcmp(frames_a.data(), frames_b.data(), frames_a.size() * sizeof(float)))
      << what << " (sample_frames)";
}

std::vector<std::filesystem::path> sample_scenes() {
  std::vector<std::filesystem::path> out;
  for (const auto& e : std::filesystem::directory_iterator(ANIMCURVE_SOURCE_DIR "/samples")) {
    const auto ext = e.path().extension();
    if (ext == ".json" || ext == ".glb" || ext == ".gltf") out.push_back(e.path());
  }
  return out;
}

TEST(BakedBlob, EverySampleSceneLoadsBitForBit) {
  const auto scenes = sample_scenes();
  ASSERT_GE(scenes.size(), 7u);
  for (const auto& path : scenes) {
    const LoadedChannels lc = load_channels(path.string());
    ASSERT_TRUE(lc.ok()) << path;
    const Sampler compiled = SamplerBuilder::build(lc.channels, lc.tracks);
    const BakeInfo info{lc.names(), lc.scene->duration, lc.scene->fps};
    const std::vector<std::byte> blob = compiled.save(info);
    const Sampler loaded = Sampler::load(blob);
    EXPECT_EQ(loaded.info().channel_names, lc.names()) << path;
    EXPECT_EQ(loaded.info().duration, lc.scene->duration) << path;
    EXPECT_EQ(loaded.info().fps, lc.scene->fps) << path;
    expect_identical(compiled, loaded, probe_times(lc.channels), path.filename().string());
    // Saving the loaded sampler gives the same bytes.
    EXPECT_EQ(loaded.save(info), blob) << path;
  }
}

// Every curve type and extrapolation (open and wrapped), and key-form channels of every
// interpolation, in one sampler.
std::vector<Channel> every_kind() {
  std::vector<Channel> out;
  const std::vector<glm::dvec2> pts = {{0.0, 0.0},  {0.5, 1.0}, {1.0, -0.5}, {1.5, 2.0},
                                       {2.0, 0.25}, {2.5, 1.5}, {3.0, 0.0}};
  for (const CurveType curve : kCurveTypes) {
    for (const Extrapolation pre : kExtrapolations) {
      for (const Extrapolation post : kExtrapolations) {
        ChannelSpec s = points_spec(curve, pts);
        s.name = "c" + std::to_string(out.size());
        if (curve == CurveType::hermite) s.slopes.assign(pts.size(), KeySlope{0.5, 0.5});
        s.pre = pre;
        s.post = post;
        s.period = 4.0;
        out.push_back(build(s));
      }
    }
    ChannelSpec w = points_spec(curve, pts);
    w.name = "w" + std::to_string(out.size());
    if (curve == CurveType::hermite) w.slopes.assign(pts.size(), KeySlope{0.5, 0.5});
    w.wrap = true;
    w.period = 4.0;
    w.points.back().y = w.points.front().y;
    out.push_back(build(w));
  }
  for (int interp = 0; interp <= static_cast<int>(Interp::elastic); ++interp) {
    for (const bool wrap : {false, true}) {
      ChannelSpec s;
      s.name = "k" + std::to_string(out.size());
      for (int k = 0; k < 5; ++k) {
        Key key;
        key.t = 0.3 + 0.7 * k;
        key.v = std::sin(1.7 * k) * 2.0;
        key.interp = static_cast<Interp>(interp);
        s.keys.push_back(key);
      }
      s.period = 4.0;
      s.wrap = wrap;
      s.pre = wrap ? Extrapolation::hold : Extrapolation::cycle_offset;
      s.post = wrap ? Extrapolation::hold : Extrapolation::oscillate;
      out.push_back(build(s));
    }
  }
  return out;
}

TEST(BakedBlob, EveryCurveTypeAndKeyFormKindLoadsBitForBit) {
  const std::vector<Channel> channels = every_kind();
  for (const SamplerKernel kernel : {SamplerKernel::automatic, SamplerKernel::portable}) {
    const Sampler compiled = SamplerBuilder::build(channels, {}, {.kernel = kernel});
    const Sampler loaded = Sampler::load(compiled.save(), kernel);
    EXPECT_TRUE(loaded.info().channel_names.empty());
    expect_identical(compiled, loaded, probe_times(channels), to_string(kernel));
  }
}

// A wrapped B-spline whose layout on [0, period) starts its first piece a rounding past 0 (the
// fuzzer's find): load must take the compiler's own gap, however small the piece after it.
TEST(BakedBlob, WrappedLayoutStartingARoundingPastZeroLoads) {
  ChannelSpec s =
      points_spec(CurveType::b_spline, {{0.0, 0.0}, {0.3, 2.0}, {0.6, -1.0}, {0.9, 0.5}});
  s.name = "w";
  s.wrap = true;
  s.period = 1.2;
  const std::vector<Channel> channels = {build(s)};
  const Sampler compiled = SamplerBuilder::build(channels);
  const Sampler loaded = Sampler::load(compiled.save());
  expect_identical(compiled, loaded, probe_times(channels), "wrapped b-spline");
}

TEST(BakedBlob, EmptySamplerRoundTrips) {
  const Sampler loaded = Sampler::load(Sampler().save());
  EXPECT_EQ(loaded.channel_count(), 0u);
}

TEST(BakedBlob, NamesMustMatchTheChannels) {
  const std::vector<Channel> channels = every_kind();
  const Sampler s = SamplerBuilder::build(channels);
  EXPECT_THROW((void)s.save(BakeInfo{{"only one"}, 1.0, 30.0}), std::invalid_argument);
}

// A small blob of a few kinds (open, wrapped in a slot, mapped) to damage.
std::vector<std::byte> small_blob() {
  const LoadedChannels lc = load_channels(ANIMCURVE_SOURCE_DIR "/samples/walk_cycle.json");
  const Sampler s = SamplerBuilder::build(lc.channels, lc.tracks);
  return s.save({lc.names(), lc.scene->duration, lc.scene->fps});
}

TEST(BakedBlob, HeaderIsAsDocumented) {
  const std::vector<std::byte> b = small_blob();
  const unsigned char magic[] = {0x89, 'A', 'C', 'B', '\r', '\n', 0x1a, '\n'};
  ASSERT_EQ(0, std::memcmp(b.data(), magic, 8));
  EXPECT_TRUE(Sampler::is_blob(b));
  EXPECT_EQ(get_u32(b, 8), 2u);    // version
  EXPECT_EQ(get_u32(b, 12), 32u);  // header size
  EXPECT_EQ(get_u32(b, 16) + (std::uint64_t{get_u32(b, 20)} << 32), b.size() - 32);
  EXPECT_EQ(get_u32(b, 24), crc32_bitwise(b.data() + 32, b.size() - 32));
  EXPECT_EQ(get_u32(b, 28), 0u);
}

TEST(BakedBlob, EveryTruncationIsRefused) {
  const std::vector<std::byte> b = small_blob();
  for (std::size_t len = 0; len < b.size(); ++len) {
    const std::vector<std::byte> cut(b.begin(), b.begin() + static_cast<std::ptrdiff_t>(len));
    const std::string why = refusal(cut);
    ASSERT_NE(why.find("truncated"), std::string::npos) << len << ": " << why;
  }
}

TEST(BakedBlob, DamagedHeadersAreRefusedWithTheirReason) {
  const std::vector<std::byte> good = small_blob();
  auto with = [&](auto change) {
    std::vector<std::byte> b = good;
    change(b);
    return refusal(b);
  };
  EXPECT_NE(with([](auto& b) { b[1] = std::byte{'X'}; }).find("wrong magic"), std::string::npos);
  EXPECT_NE(with([](auto& b) { put_u32(b, 8, 3); }).find("version 3, this library reads 2"),
            std::string::npos);
  EXPECT_NE(with([](auto& b) { b[40] ^= std::byte{1}; }).find("checksum mismatch"),
            std::string::npos);
  EXPECT_NE(with([](auto& b) { b.push_back(std::byte{0}); }).find("bytes after the payload"),
            std::string::npos);
  EXPECT_NE(with([](auto& b) { put_u32(b, 28, 1); }).find("unknown flags"), std::string::npos);
}

// The payload's offsets of the walk cycle's blob, read independently of the library: 4 doubles,
// the channel count, the names flag, the names, then first[] (n + 1 u32).
struct Layout {
  std::size_t n = 0, first = 0, coef_first = 0, shapes = 0, slots = 0, aux = 0, blocks = 0,
              start_count = 0;
};
Layout layout(const std::vector<std::byte>& b) {
  Layout l;
  std::size_t at = 32 + 32;
  l.n = get_u32(b, at);
  at += 4;
  const bool named = b[at] != std::byte{0};
  at += 1;
  if (named) {
    for (std::size_t i = 0; i < l.n; ++i) at += 4 + get_u32(b, at);
  }
  l.first = at;
  l.coef_first = l.first + 4 * (l.n + 1);
  l.shapes = l.coef_first + 4 * (l.n + 1);
  l.slots = l.shapes + l.n;
  l.aux = l.slots + l.n;
  l.blocks = l.aux + 4 * l.n;
  l.start_count = l.blocks + 16 * ((l.n + 63) / 64);
  return l;
}

TEST(BakedBlob, HostileButSealedBlobsAreRefused) {
  const std::vector<std::byte> good = small_blob();
  const Layout l = layout(good);
  ASSERT_GT(l.n, 2u);
  auto sealed = [&](auto change) {
    std::vector<std::byte> b = good;
    change(b);
    reseal(b);
    return refusal(b);
  };
  // A piece index past the start times.
  EXPECT_NE(sealed([&](auto& b) {
              put_u32(b, l.first + 4 * 2, 0xFFFFFF00u);
            }).find("piece index out of range in channel 1"),
            std::string::npos);
  // A coefficient offset off by one.
  EXPECT_NE(sealed([&](auto& b) {
              put_u32(b, l.coef_first + 4 * 1, get_u32(b, l.coef_first + 4) + 1);
            }).find("coefficient offset out of range in channel 0"),
            std::string::npos);
  // A coefficient count of 9 and of 0.
  EXPECT_NE(sealed([&](auto& b) { b[l.shapes] = std::byte{9}; }).find("bad coefficient shape"),
            std::string::npos);
  EXPECT_NE(sealed([&](auto& b) { b[l.shapes] = std::byte{0}; }).find("bad coefficient shape"),
            std::string::npos);
  // A time slot no slot table holds.
  EXPECT_NE(sealed([&](auto& b) { b[l.slots] = std::byte{200}; }).find("slot out of range"),
            std::string::npos);
  // A huge channel count.
  EXPECT_NE(sealed([&](auto& b) { put_u32(b, 64, 0xFFFFFFFFu); }).find("truncated"),
            std::string::npos);
  // A huge start-time count.
  EXPECT_NE(sealed([&](auto& b) { put_u32(b, l.start_count, 0x7FFFFFFFu); }).find("truncated"),
            std::string::npos);
  // A NaN start time, and a start time before the one before it.
  const std::size_t start0 = l.start_count + 4;
  EXPECT_NE(sealed([&](auto& b) {
              put_f64(b, start0 + 8, std::nan(""));
            }).find("start times not increasing in channel 0"),
            std::string::npos);
  EXPECT_NE(sealed([&](auto& b) {
              put_f64(b, start0 + 16, -1e300);
            }).find("start times not increasing in channel 0"),
            std::string::npos);
  // A NaN tolerance.
  EXPECT_NE(sealed([&](auto& b) { put_f64(b, 32 + 16, std::nan("")); }).find("tolerance"),
            std::string::npos);
}

TEST(BakedBlob, RandomDamageNeverLoadsIntoNonFiniteSamples) {
  // Single-byte changes anywhere in a resealed payload: each is refused or loads a sampler whose
  // samples are finite everywhere probed.
  const std::vector<std::byte> good = small_blob();
  std::mt19937 rng(11);
  std::uniform_int_distribution<std::size_t> at(32, good.size() - 1);
  std::uniform_int_distribution<int> byte(0, 255);
  const std::vector<double> times = {-1e300, -5.0, 0.0, 0.5, 1.0, 2.25, 7.0, 1e9, 1e300};
  int loaded = 0;
  for (int k = 0; k < 3000; ++k) {
    std::vector<std::byte> b = good;
    b[at(rng)] = static_cast<std::byte>(byte(rng));
    reseal(b);
    try {
      const Sampler s = Sampler::load(b);
      ++loaded;
      std::vector<float> out(s.channel_count());
      SamplerCursor c;
      for (const double t : times) {
        s.sample(t, c, out);
        for (const float v : out) ASSERT_TRUE(std::isfinite(v)) << "change " << k << " t " << t;
      }
    } catch (const SamplerBlobError&) {
    }
  }
  EXPECT_GT(loaded, 0);  // some changes (a coefficient, a name) are harmless
}

}  // namespace
}  // namespace animcurve
