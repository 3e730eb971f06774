// The sampler benchmark (docs/performance.md): the runtime Sampler against the
// double-precision reference path and GSL's natural cubic spline on the same points, in ns per
// channel-sample, medians of repetitions; plus the sampler's error (against Channel::value at
// frame and random times, and exactly at every key time), its memory, its hot loop, the same
// frame sampled over and over (no piece changes or time maps: the vectorised loops alone), and a
// memcpy of its per-frame hot bytes as a roofline. One run measures the default workload and,
// built once after it and freed when measured, the same generator at --channels-large
// channels (playback only: the sampler on one and on two threads, and GSL). Run through
// scripts/bench.
//
//   animcurve_bench [--channels N] [--points P] [--channels-large N] [--repetitions R] [--json]
//                   [--kernel auto|avx512|avx2|portable] [Google Benchmark flags]
//
// --channels 10000, --points 16, --channels-large 100000 (0: no large run; its keys are then
// null), --repetitions 5 (the median of R runs of each case), --kernel auto (the Sampler's hot
// loop: SamplerSettings::kernel). Prints Markdown, or with --json
// one JSON object and nothing else on stdout (diagnostics and the load average: stderr).
#include <algorithm>
#include <limits>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <map>
#include <memory>
#include <random>
#include <regex>
#include <string>
#include <string_view>
#include <thread>
#include <vector>

#include <benchmark/benchmark.h>
#include <tbb/global_control.h>

#include <animcurve/channels/channel.hpp>
#include <animcurve/channels/sampler.hpp>
#include <animcurve/runtime/parallel.hpp>

#ifdef ANIMCURVE_HAVE_GSL
#include <gsl/gsl_errno.h>
#include <gsl/gsl_spline.h>
#endif
#ifdef ANIMCURVE_HAVE_BOOST_MATH
#include <boost/math/interpolators/makima.hpp>
#endif

namespace {

using namespace animcurve;

constexpr double kLength = 10.0;  // the scene: 600 frames at 60 fps
constexpr int kFrames = 600;
// The points per channel of the many-points random case (sampler_random_64_ns).
constexpr int kManyPoints = 64;
constexpr double kFps = 60.0;

constexpr const auto& kCurves = kCurveTypes;
constexpr const auto& kModes = kExtrapolations;
// The workload repeats its combinations of curve type (7), wrapping (2), pre (5) and post (5)
// every 350 channels: channel i % 350 has the combination of channel i.
constexpr std::size_t kCombinations = 350;

// The default workload (docs/performance.md): the seven curve types in equal shares, jittered key
// spacing (gaps 0.5–1.5 × the mean), half of them wrapped with period L, the open half with every
// pre/post pair in turn. Points are strictly increasing in t (bezier handles jitter by at
// most 0.15 gaps) so the same points also make a 1-D function for GSL.
std::vector<ChannelSpec> workload(std::size_t channels, int points) {
  std::mt19937 rng(20240501);
  std::uniform_real_distribution<double> gap(0.5, 1.5), value(-1.0, 1.0), start(0.0, 0.05);
  std::uniform_real_distribution<double> handle(-0.15, 0.15);
  std::vector<ChannelSpec> out(channels);
  for (std::size_t i = 0; i < channels; ++i) {
    ChannelSpec& s = out[i];
    s.name = std::to_string(i);  // a number: "c" + … trips GCC 12's false -Wrestrict at -O3
    s.curve = kCurves[i % 7];
    s.wrap = (i / 7) % 2 == 1;
    s.period = kLength;
    s.pre = kModes[(i / 14) % 5];
    s.post = kModes[(i / 70) % 5];
    std::vector<double> gaps(static_cast<std::size_t>(points - 1));
    double total = 0.0;
    for (double& g : gaps) total += g = gap(rng);
    double t = start(rng) * kLength;
    const double span = 0.9 * kLength, mean = span / (points - 1);
    for (int k = 0; k < points; ++k) {
      double x = t;
      if (s.curve == CurveType::bezier && k % 3 != 0 && k + 1 < points) x += handle(rng) * mean;
      s.points.push_back({x, value(rng)});
      if (k + 1 < points) t += span * gaps[static_cast<std::size_t>(k)] / total;
    }
  }
  return out;
}

// One workload: its channels, their sampler, the times sampled (playback, random, the middle
// frame of playback again and again), and GSL's splines of the same points.
struct Setup {
  std::vector<Channel> channels;
  Sampler sampler;
  std::vector<double> playback, random, still;
  std::size_t source_segments = 0;
  double build_ms = 0.0, compile_ms = 0.0;
  // The sampler saved as a baked blob, and the fastest of kLoads loads of it (Sampler::load: the
  // checks and copies a game pays at start instead of compile_ms).
  std::size_t blob_bytes = 0;
  double load_ms = 0.0;
#ifdef ANIMCURVE_HAVE_GSL
  std::vector<gsl_spline*> splines;
  std::vector<gsl_interp_accel*> accels;
  std::vector<double> lo, hi;
#endif
#ifdef ANIMCURVE_HAVE_BOOST_MATH
  // Boost.Math's modified Akima spline over the same points (empty below 4 points, which it
  // refuses), clamped to them as GSL's.
  std::vector<boost::math::interpolators::makima<std::vector<double>>> makimas;
  std::vector<double> makima_lo, makima_hi;
#endif
  Setup() = default;
  Setup(const Setup&) = delete;
  Setup& operator=(const Setup&) = delete;
  ~Setup() {
#ifdef ANIMCURVE_HAVE_GSL
    for (gsl_spline* s : splines) gsl_spline_free(s);
    for (gsl_interp_accel* a : accels) gsl_interp_accel_free(a);
#endif
  }
};

// Builds the workload's channels, compiles the sampler and GSL's splines; nullptr (the error
// on stderr) when a channel does not build.
// The Sampler's settings (--kernel).
SamplerSettings g_settings;

std::unique_ptr<Setup> make_setup(std::size_t channels, int points) {
  using ms = std::chrono::duration<double, std::milli>;
  auto g = std::make_unique<Setup>();
  const auto t_build = std::chrono::steady_clock::now();
  g->channels.reserve(channels);
  for (const ChannelSpec& spec : workload(channels, points)) {
    ChannelBuild b = Channel::build(spec);
    if (!b.ok()) {
      std::fprintf(stderr, "animcurve_bench: channel %s: %s\n", spec.name.c_str(),
                   b.errors.empty() ? "?" : b.errors[0].message.c_str());
      return nullptr;
    }
    g->source_segments += b.channel->segments().size();
    g->channels.push_back(std::move(*b.channel));
  }
  const auto t_compile = std::chrono::steady_clock::now();
  g->sampler = SamplerBuilder::build(g->channels, {}, g_settings);
  const auto t_done = std::chrono::steady_clock::now();
  g->build_ms = ms(t_compile - t_build).count();
  g->compile_ms = ms(t_done - t_compile).count();
  {
    const std::vector<std::byte> blob = g->sampler.save();
    g->blob_bytes = blob.size();
    constexpr int kLoads = 5;
    g->load_ms = std::numeric_limits<double>::infinity();
    for (int k = 0; k < kLoads; ++k) {
      const auto t0 = std::chrono::steady_clock::now();
      const Sampler loaded = Sampler::load(blob, g_settings.kernel);
      const auto t1 = std::chrono::steady_clock::now();
      if (loaded.segment_count() != g->sampler.segment_count()) return nullptr;
      g->load_ms = std::min(g->load_ms, ms(t1 - t0).count());
    }
  }
  for (int f = 0; f < kFrames; ++f) g->playback.push_back(f / kFps);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> when(0.0, kLength);
  for (int f = 0; f < kFrames; ++f) g->random.push_back(when(rng));
  g->still.assign(kFrames, g->playback[kFrames / 2]);
#ifdef ANIMCURVE_HAVE_GSL
  gsl_set_error_handler_off();
  for (const Channel& ch : g->channels) {
    // The channel's own points (less a dropped closing key) as a 1-D function.
    std::vector<double> x, y;
    for (const glm::dvec2& p : ch.points()) {
      x.push_back(p.x);
      y.push_back(p.y);
    }
    gsl_spline* s = gsl_spline_alloc(gsl_interp_cspline, x.size());
    gsl_spline_init(s, x.data(), y.data(), x.size());
    g->splines.push_back(s);
    g->accels.push_back(gsl_interp_accel_alloc());
    g->lo.push_back(x.front());
    g->hi.push_back(x.back());
  }
#endif
#ifdef ANIMCURVE_HAVE_BOOST_MATH
  for (const Channel& ch : g->channels) {
    std::vector<double> x, y;
    for (const glm::dvec2& p : ch.points()) {
      x.push_back(p.x);
      y.push_back(p.y);
    }
    if (x.size() < 4) {
      g->makimas.clear();
      break;
    }
    g->makima_lo.push_back(x.front());
    g->makima_hi.push_back(x.back());
    g->makimas.emplace_back(std::move(x), std::move(y));
  }
#endif
  return g;
}

Setup* g_setup = nullptr;  // the workload the registered benchmarks measure

void playback_benchmark(benchmark::State& state, const std::vector<double>& times, bool parallel) {
  const Sampler& s = g_setup->sampler;
  SamplerCursor cursor = s.make_cursor();
  std::vector<float> out(s.channel_count());
  for (auto _ : state) {
    for (double t : times) {
      if (parallel)
        sample_parallel(s, t, cursor, out);
      else
        s.sample(t, cursor, out);
      benchmark::DoNotOptimize(out.data());
      benchmark::ClobberMemory();
    }
  }
}

// The stateless seek (Sampler::sample without a cursor) at each time.
void seek_benchmark(benchmark::State& state, const std::vector<double>& times) {
  const Sampler& s = g_setup->sampler;
  std::vector<float> out(s.channel_count());
  for (auto _ : state) {
    for (double t : times) {
      s.sample(t, out);
      benchmark::DoNotOptimize(out.data());
      benchmark::ClobberMemory();
    }
  }
}

#ifdef ANIMCURVE_HAVE_BOOST_MATH
void boost_benchmark(benchmark::State& state, const std::vector<double>& times) {
  Setup& g = *g_setup;
  if (g.makimas.empty()) {
    state.SkipWithError("Boost's makima needs 4 points or more");
    return;
  }
  std::vector<double> out(g.makimas.size());
  for (auto _ : state) {
    for (double t : times) {
      for (std::size_t c = 0; c < g.makimas.size(); ++c) {
        out[c] = g.makimas[c](std::clamp(t, g.makima_lo[c], g.makima_hi[c]));
      }
      benchmark::DoNotOptimize(out.data());
      benchmark::ClobberMemory();
    }
  }
}
#endif

void reference_benchmark(benchmark::State& state) {
  const std::vector<Channel>& ch = g_setup->channels;
  std::vector<double> out(ch.size());
  for (auto _ : state) {
    for (double t : g_setup->playback) {
      for (std::size_t c = 0; c < ch.size(); ++c) out[c] = ch[c].value(t);
      benchmark::DoNotOptimize(out.data());
      benchmark::ClobberMemory();
    }
  }
}

#ifdef ANIMCURVE_HAVE_GSL
// GSL evaluates only inside [x_0, x_n]: the caller clamps (hold), as a user would.
void gsl_benchmark(benchmark::State& state, const std::vector<double>& times) {
  Setup& g = *g_setup;
  std::vector<double> out(g.splines.size());
  for (auto _ : state) {
    for (double t : times) {
      for (std::size_t c = 0; c < g.splines.size(); ++c) {
        out[c] = gsl_spline_eval(g.splines[c], std::clamp(t, g.lo[c], g.hi[c]), g.accels[c]);
      }
      benchmark::DoNotOptimize(out.data());
      benchmark::ClobberMemory();
    }
  }
}
#endif

void roofline_benchmark(benchmark::State& state) {
  const std::size_t bytes = g_setup->sampler.hot_bytes_per_frame();
  std::vector<char> src(bytes, 1), dst(bytes);
  for (auto _ : state) {
    for (int f = 0; f < kFrames; ++f) {
      std::memcpy(dst.data(), src.data(), bytes);
      benchmark::DoNotOptimize(dst.data());
      benchmark::ClobberMemory();
    }
  }
}

// Collects the median of each benchmark's repetitions (the one run when there is one);
// prints nothing.
class MedianReporter : public benchmark::BenchmarkReporter {
 public:
  std::map<std::string, double> median_ns;       // per iteration, CPU time of the main thread
  std::map<std::string, double> median_real_ns;  // per iteration, wall clock
  std::vector<std::string> errors;
  bool ReportContext(const Context&) override { return true; }
  void ReportRuns(const std::vector<Run>& runs) override {
    for (const Run& r : runs) {
      if (r.error_occurred) errors.push_back(r.run_name.str() + ": " + r.error_message);
      const bool median = r.run_type == Run::RT_Aggregate && r.aggregate_name == "median";
      const bool single = r.run_type == Run::RT_Iteration && r.repetitions <= 1;
      if (median || single) {
        median_ns[r.run_name.function_name] = r.GetAdjustedCPUTime();
        median_real_ns[r.run_name.function_name] = r.GetAdjustedRealTime();
      }
    }
  }
};

// The largest error against Channel::value over the playback and random times, relative to
// 1 + the channel's value range (the accuracy bound is 1e-5 of that), and absolute.
std::pair<double, double> max_error(const Setup& g) {
  const std::size_t n = g.channels.size();
  std::vector<double> lo(n, INFINITY), hi(n, -INFINITY), worst(n, 0.0);
  std::vector<float> out(n);
  for (const auto* times : {&g.playback, &g.random}) {
    SamplerCursor cursor = g.sampler.make_cursor();
    for (double t : *times) {
      g.sampler.sample(t, cursor, out);
      for (std::size_t c = 0; c < n; ++c) {
        const double ref = g.channels[c].value(t);
        lo[c] = std::min(lo[c], ref);
        hi[c] = std::max(hi[c], ref);
        worst[c] = std::max(worst[c], std::abs(static_cast<double>(out[c]) - ref));
      }
    }
  }
  double rel = 0.0, abs_err = 0.0;
  for (std::size_t c = 0; c < n; ++c) {
    rel = std::max(rel, worst[c] / (1.0 + (hi[c] - lo[c])));
    abs_err = std::max(abs_err, worst[c]);
  }
  return {rel, abs_err};
}

// A time at which a channel's exact value is a key's: what it is for that channel.
enum class KeyKind : std::uint8_t { joint, key, seam };
const char* key_kind_name(KeyKind k) {
  switch (k) {
    case KeyKind::joint: return "segment joint";
    case KeyKind::key: return "key";
    case KeyKind::seam: return "wrap seam";
  }
  return "?";
}

struct KeyTime {
  double t = 0.0;
  std::uint32_t channel = 0;
  KeyKind kind = KeyKind::joint;
};

// Every channel's key times: its segments' start and end times (for a B-spline the segment
// joints, for the others the keys), its keys, and for a wrapped channel the seam (the end of
// its period, start() + period(), where the next repetition begins); sorted by time.
std::vector<KeyTime> key_times(const Setup& g) {
  std::vector<KeyTime> out;
  std::vector<KeyTime> mine;
  for (std::size_t c = 0; c < g.channels.size(); ++c) {
    const Channel& ch = g.channels[c];
    const auto id = static_cast<std::uint32_t>(c);
    mine.clear();
    mine.push_back({ch.start(), id, KeyKind::joint});
    for (const Segment& s : ch.segments()) {
      mine.push_back({s.t0(), id, KeyKind::joint});
      mine.push_back({s.t1(), id, KeyKind::joint});
    }
    for (const glm::dvec2& k : ch.keys()) mine.push_back({k.x, id, KeyKind::key});
    if (ch.wraps()) mine.push_back({ch.start() + ch.period(), id, KeyKind::seam});
    // One entry per time, named by the most specific thing there (seam, then key).
    std::sort(mine.begin(), mine.end(), [](const KeyTime& a, const KeyTime& b) {
      return a.t != b.t ? a.t < b.t : a.kind > b.kind;
    });
    for (std::size_t i = 0; i < mine.size(); ++i) {
      if (i == 0 || mine[i].t != mine[i - 1].t) out.push_back(mine[i]);
    }
  }
  std::stable_sort(out.begin(), out.end(),
                   [](const KeyTime& a, const KeyTime& b) { return a.t < b.t; });
  return out;
}

// The exact-at-keys check: |sample − float(Channel::value(t))| at every channel's key times,
// which the sampler's contract says is 0. Sampled with a fresh cursor in time order and again
// in a random order of the times, through the subset sample (every channel at each of its key
// times) and through the full sample (all channels at the key times of the first 350 channels,
// every combination of curve type, wrapping and extrapolation; no more times than keep the
// check to about 5e7 channel-samples an order). Every sample that is not exact is counted and
// the first ones are printed on stderr.
double key_error(const Setup& g) {
  const std::vector<KeyTime> keys = key_times(g);
  // The distinct times, each with its run [begin, end) of keys.
  struct Run {
    double t;
    std::size_t begin, end;
    bool in_combinations;
  };
  std::vector<Run> runs;
  for (std::size_t i = 0; i < keys.size(); ++i) {
    if (runs.empty() || keys[i].t != runs.back().t) runs.push_back({keys[i].t, i, i, false});
    runs.back().end = i + 1;
    runs.back().in_combinations |= keys[i].channel < kCombinations;
  }
  std::vector<double> exact(keys.size());
  for (std::size_t i = 0; i < keys.size(); ++i) {
    exact[i] = static_cast<float>(g.channels[keys[i].channel].value(keys[i].t));
  }
  std::vector<std::size_t> full;  // the runs the full sample visits
  for (std::size_t r = 0; r < runs.size(); ++r) {
    if (runs[r].in_combinations) full.push_back(r);
  }
  const double budget = 5e7 / static_cast<double>(g.channels.size());
  const std::size_t stride = std::max<std::size_t>(
      1, static_cast<std::size_t>(std::ceil(static_cast<double>(full.size()) / budget)));
  if (stride > 1) {
    std::size_t kept = 0;
    for (std::size_t i = 0; i < full.size(); i += stride) full[kept++] = full[i];
    full.resize(kept);
  }

  double worst = 0.0;
  std::size_t inexact = 0;
  std::map<std::string, std::size_t> inexact_by;  // "kind, path sample, order order" → count
  constexpr std::size_t kPrinted = 20;
  // At a seam, the value at the period's start beside it: the two the seam joins.
  auto seam_note = [&](const KeyTime& k) {
    if (k.kind != KeyKind::seam) return std::string();
    const Channel& ch = g.channels[k.channel];
    char buf[96];
    std::snprintf(buf, sizeof buf, "; float(Channel::value(start() = %.17g)) %.9g", ch.start(),
                  static_cast<double>(static_cast<float>(ch.value(ch.start()))));
    return std::string(buf);
  };
  auto check = [&](float got, std::size_t i, const char* path, const char* order) {
    const double err = std::abs(static_cast<double>(got) - exact[i]);
    if (!(err == 0.0)) {
      if (inexact < kPrinted) {
        const KeyTime& k = keys[i];
        const Channel& ch = g.channels[k.channel];
        std::fprintf(stderr,
                     "animcurve_bench: key_error: channel %u (%s%s, pre %s, post %s) at its %s "
                     "t = %.17g: sample %.9g, float(Channel::value) %.9g, |difference| %.3g "
                     "(%s sample, %s order)%s\n",
                     k.channel, std::string(to_string(ch.curve())).c_str(),
                     ch.wraps() ? ", wrapped" : "", std::string(to_string(ch.pre())).c_str(),
                     std::string(to_string(ch.post())).c_str(), key_kind_name(k.kind), k.t,
                     static_cast<double>(got), exact[i], err, path, order, seam_note(k).c_str());
      }
      ++inexact;
      ++inexact_by[std::string(key_kind_name(keys[i].kind)) + " (" + path + " sample, " + order +
                   " order)"];
      worst = std::max(worst, std::isnan(err) ? INFINITY : err);
    }
  };

  std::vector<std::size_t> time_order(runs.size()), random_order;
  for (std::size_t r = 0; r < runs.size(); ++r) time_order[r] = r;
  random_order = time_order;
  std::mt19937 rng(11);
  std::shuffle(random_order.begin(), random_order.end(), rng);
  std::vector<std::uint32_t> subset;
  std::vector<float> out(g.channels.size());
  using Order = std::pair<const std::vector<std::size_t>*, const char*>;
  for (const Order& o : {Order{&time_order, "time"}, Order{&random_order, "random"}}) {
    const auto& [order, name] = o;
    SamplerCursor cursor = g.sampler.make_cursor();
    for (std::size_t r : *order) {
      subset.clear();
      for (std::size_t i = runs[r].begin; i < runs[r].end; ++i) subset.push_back(keys[i].channel);
      g.sampler.sample(runs[r].t, cursor, subset, std::span(out).first(subset.size()));
      for (std::size_t i = runs[r].begin; i < runs[r].end; ++i) {
        check(out[i - runs[r].begin], i, "subset", name);
      }
    }
  }
  std::vector<std::size_t> full_random = full;
  std::shuffle(full_random.begin(), full_random.end(), rng);
  for (const Order& o : {Order{&full, "time"}, Order{&full_random, "random"}}) {
    const auto& [order, name] = o;
    SamplerCursor cursor = g.sampler.make_cursor();
    for (std::size_t r : *order) {
      g.sampler.sample(runs[r].t, cursor, out);
      for (std::size_t i = runs[r].begin; i < runs[r].end; ++i) {
        check(out[keys[i].channel], i, "full", name);
      }
    }
  }
  if (inexact > 0) {
    std::fprintf(stderr,
                 "animcurve_bench: key_error: %zu samples at key times not exactly "
                 "float(Channel::value) (largest difference %.3g)%s\n",
                 inexact, worst, inexact > kPrinted ? "; the first ones above" : "");
    for (const auto& [what, count] : inexact_by) {
      std::fprintf(stderr, "animcurve_bench: key_error:   %zu at a %s\n", count, what.c_str());
    }
  }
  return worst;
}

// Whether this CPU has AVX-512 (the foundation instructions), whatever the sampler runs.
bool avx512_available() {
#if defined(__x86_64__) || defined(__i386__)
  __builtin_cpu_init();
  return __builtin_cpu_supports("avx512f") != 0;
#else
  return false;
#endif
}

// The 1, 5 and 15 minute load averages: on a shared machine every timing needs them beside it.
std::string load_average() {
  std::FILE* f = std::fopen("/proc/loadavg", "r");
  if (!f) return "unknown";
  double a = 0, b = 0, c = 0;
  const int got = std::fscanf(f, "%lf %lf %lf", &a, &b, &c);
  std::fclose(f);
  if (got != 3) return "unknown";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.2f %.2f %.2f", a, b, c);
  return buf;
}

std::string cpu_model() {
  std::FILE* f = std::fopen("/proc/cpuinfo", "r");
  if (!f) return "unknown";
  char line[512];
  std::string model = "unknown";
  while (std::fgets(line, sizeof line, f)) {
    if (std::strncmp(line, "model name", 10) == 0) {
      const char* colon = std::strchr(line, ':');
      if (colon) {
        model = colon + 2;
        if (!model.empty() && model.back() == '\n') model.pop_back();
      }
      break;
    }
  }
  std::fclose(f);
  return model;
}

// Whether Google Benchmark's --benchmark_filter (a regular expression, "-" in front negating
// it) selects any of these names; true without a filter.
bool filter_selects(const std::string& filter, std::initializer_list<const char*> names) {
  if (filter.empty()) return true;
  const bool negative = filter.front() == '-';
  try {
    const std::regex re(negative ? filter.substr(1) : filter);
    for (const char* name : names) {
      if (std::regex_search(name, re) != negative) return true;
    }
    return false;
  } catch (const std::regex_error&) {
    return true;  // Google Benchmark reports the bad expression itself
  }
}

}  // namespace

int main(int argc, char** argv) {
  std::size_t channels = 10000, channels_large = 100000;
  int points = 16, repetitions = 5;
  bool json = false;
  std::string filter;
  // Repetitions of the cases interleaved in a random order, so that the sampler's and GSL's
  // medians come from the same stretch of the machine's time (this VM's speed drifts by up to
  // 1.7× from one minute to the next); a later --benchmark_enable_random_interleaving=false
  // overrides it.
  static char interleave[] = "--benchmark_enable_random_interleaving=true";
  std::vector<char*> rest{argv[0], interleave};
  for (int i = 1; i < argc; ++i) {
    const std::string_view a = argv[i];
    if (a == "--channels" && i + 1 < argc)
      channels = std::strtoul(argv[++i], nullptr, 10);
    else if (a == "--channels-large" && i + 1 < argc) {
      channels_large = std::strtoul(argv[++i], nullptr, 10);
    } else if (a == "--points" && i + 1 < argc)
      points = std::atoi(argv[++i]);
    else if (a == "--repetitions" && i + 1 < argc)
      repetitions = std::atoi(argv[++i]);
    else if (a == "--json")
      json = true;
    else if (a == "--kernel" && i + 1 < argc) {
      const std::string_view k = argv[++i];
      if (k == "auto")
        g_settings.kernel = SamplerKernel::automatic;
      else if (k == "avx512")
        g_settings.kernel = SamplerKernel::avx512;
      else if (k == "avx2")
        g_settings.kernel = SamplerKernel::avx2;
      else if (k == "portable")
        g_settings.kernel = SamplerKernel::portable;
      else {
        std::fprintf(stderr, "animcurve_bench: --kernel is auto, avx512, avx2 or portable\n");
        return 2;
      }
    } else {
      if (a.starts_with("--benchmark_filter=")) filter = a.substr(19);
      rest.push_back(argv[i]);
    }
  }
  if (channels < 1 || points < 3 || repetitions < 1 || channels_large > 10000000) {
    std::fprintf(stderr,
                 "animcurve_bench: need --channels ≥ 1, --points ≥ 3, --repetitions ≥ 1 and "
                 "--channels-large ≤ 10000000\n");
    return 2;
  }
  const std::string load_before = load_average();
  int bargc = static_cast<int>(rest.size());
  benchmark::Initialize(&bargc, rest.data());
  // The machine's two cores: "2 threads" means exactly two.
  tbb::global_control threads(tbb::global_control::max_allowed_parallelism, 2);

  std::unique_ptr<Setup> setup = make_setup(channels, points);
  if (!setup) return 1;
  Setup& g = *setup;
  g_setup = &g;

  // Per benchmark: the channel-samples an iteration takes, and whether it is timed by the wall
  // clock (two threads) rather than the CPU time of the sampling thread.
  struct Case {
    double samples;
    bool wall;
  };
  std::map<std::string, Case> cases;
  auto add = [&](const char* name, std::size_t n, bool wall, auto&& fn) {
    cases[name] = {static_cast<double>(kFrames) * static_cast<double>(n), wall};
    benchmark::RegisterBenchmark(name, fn)
        ->Repetitions(repetitions)
        ->ReportAggregatesOnly(true)
        ->UseRealTime()
        ->Unit(benchmark::kNanosecond);
  };
  add("sampler_playback", channels, false,
      [](benchmark::State& s) { playback_benchmark(s, g_setup->playback, false); });
  add("sampler_random", channels, false,
      [](benchmark::State& s) { seek_benchmark(s, g_setup->random); });
  add("sampler_random_cursor", channels, false,
      [](benchmark::State& s) { playback_benchmark(s, g_setup->random, false); });
  add("sampler_playback_2t", channels, true,
      [](benchmark::State& s) { playback_benchmark(s, g_setup->playback, true); });
  add("reference_playback", channels, false, [](benchmark::State& s) { reference_benchmark(s); });
#ifdef ANIMCURVE_HAVE_GSL
  add("gsl_playback", channels, false,
      [](benchmark::State& s) { gsl_benchmark(s, g_setup->playback); });
  add("gsl_random", channels, false,
      [](benchmark::State& s) { gsl_benchmark(s, g_setup->random); });
#endif
#ifdef ANIMCURVE_HAVE_BOOST_MATH
  add("boost_playback", channels, false,
      [](benchmark::State& s) { boost_benchmark(s, g_setup->playback); });
  add("boost_random", channels, false,
      [](benchmark::State& s) { boost_benchmark(s, g_setup->random); });
#endif
  add("sampler_still", channels, false,
      [](benchmark::State& s) { playback_benchmark(s, g_setup->still, false); });
  add("roofline", channels, false, [](benchmark::State& s) { roofline_benchmark(s); });

  MedianReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);

  const auto [err_rel, err_abs] = max_error(g);
  const double key_err = key_error(g);

  // The large workload: built once, its playback measured, freed.
  struct LargeStats {
    std::size_t source_segments = 0, pieces = 0, bytes = 0;
    double build_ms = 0.0, compile_ms = 0.0;
  } large_stats;
  const bool large =
      channels_large > 0 &&
      filter_selects(filter, {"sampler_playback_100k", "sampler_playback_2t_100k",
                              "gsl_playback_100k", "sampler_random_100k", "gsl_random_100k"});
  if (large) {
    benchmark::ClearRegisteredBenchmarks();
    std::unique_ptr<Setup> big = make_setup(channels_large, points);
    if (!big) return 1;
    large_stats = {big->source_segments, big->sampler.segment_count(), big->sampler.memory_bytes(),
                   big->build_ms, big->compile_ms};
    g_setup = big.get();
    add("sampler_playback_100k", channels_large, false,
        [](benchmark::State& s) { playback_benchmark(s, g_setup->playback, false); });
    add("sampler_playback_2t_100k", channels_large, true,
        [](benchmark::State& s) { playback_benchmark(s, g_setup->playback, true); });
#ifdef ANIMCURVE_HAVE_GSL
    add("gsl_playback_100k", channels_large, false,
        [](benchmark::State& s) { gsl_benchmark(s, g_setup->playback); });
#endif
    add("sampler_random_100k", channels_large, false,
        [](benchmark::State& s) { seek_benchmark(s, g_setup->random); });
#ifdef ANIMCURVE_HAVE_GSL
    add("gsl_random_100k", channels_large, false,
        [](benchmark::State& s) { gsl_benchmark(s, g_setup->random); });
#endif
    benchmark::RunSpecifiedBenchmarks(&reporter);
    g_setup = &g;
  }
  // Many points per channel (kManyPoints), random access only: built once, measured, freed.
  const bool many = filter_selects(filter, {"sampler_random_64", "gsl_random_64"});
  std::size_t many_pieces = 0;
  if (many) {
    benchmark::ClearRegisteredBenchmarks();
    std::unique_ptr<Setup> dense = make_setup(channels, kManyPoints);
    if (!dense) return 1;
    many_pieces = dense->sampler.segment_count();
    g_setup = dense.get();
    add("sampler_random_64", channels, false,
        [](benchmark::State& s) { seek_benchmark(s, g_setup->random); });
#ifdef ANIMCURVE_HAVE_GSL
    add("gsl_random_64", channels, false,
        [](benchmark::State& s) { gsl_benchmark(s, g_setup->random); });
#endif
    benchmark::RunSpecifiedBenchmarks(&reporter);
    g_setup = &g;
  }
  benchmark::Shutdown();
  for (const std::string& e : reporter.errors)
    std::fprintf(stderr, "animcurve_bench: %s\n", e.c_str());

  // One thread: CPU time, which other processes on the (shared) machine do not inflate. Two
  // threads: wall clock, the only measure of what the second thread buys.
  auto ns = [&](const std::string& name) -> double {
    const auto c = cases.find(name);
    if (c == cases.end()) return NAN;
    const auto& m = c->second.wall ? reporter.median_real_ns : reporter.median_ns;
    const auto it = m.find(name);
    return it == m.end() ? NAN : it->second / c->second.samples;
  };
  auto wall_ns = [&](const std::string& name) -> double {
    const auto c = cases.find(name);
    const auto it = reporter.median_real_ns.find(name);
    return c == cases.end() || it == reporter.median_real_ns.end() ? NAN
                                                                   : it->second / c->second.samples;
  };
  // Bytes per segment: the compiled memory per channel segment
  // (Channel::segments() summed over the channels), whatever the pieces they became.
  const double bytes_per_segment =
      static_cast<double>(g.sampler.memory_bytes()) / static_cast<double>(g.source_segments);
  // The seek's index in that (bytes per segment, and its share of the memory).
  const double index_per_segment =
      static_cast<double>(g.sampler.seek_index_bytes()) / static_cast<double>(g.source_segments);
  const double index_share = static_cast<double>(g.sampler.seek_index_bytes()) /
                             static_cast<double>(g.sampler.memory_bytes());
  const std::string load_after = load_average();
  auto number = [](double x) {
    if (!std::isfinite(x)) return std::string("null");
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.4g", x);
    return std::string(buf);
  };
  const std::string kernel = g.sampler.kernel();
  const bool avx512 = avx512_available();
  // Per channel: compiling the workload, and loading its baked blob.
  const double compile_ns = g.compile_ms * 1e6 / static_cast<double>(channels);
  const double load_ns = g.load_ms * 1e6 / static_cast<double>(channels);

  if (json) {
    // stdout is the JSON object alone; the load beside it goes to stderr.
    std::fprintf(stderr, "animcurve_bench: load average %s before the run, %s after\n",
                 load_before.c_str(), load_after.c_str());
    std::printf(
        "{\"channels\": %zu, \"points\": %d, \"frames\": %d, \"sampler_playback_ns\": %s, "
        "\"sampler_random_ns\": %s, \"sampler_playback_2t_ns\": %s, "
        "\"reference_playback_ns\": %s, \"gsl_playback_ns\": %s, \"gsl_random_ns\": %s, "
        "\"sampler_still_ns\": %s, \"roofline_ns\": %s, \"max_error\": %s, \"key_error\": %s, "
        "\"bytes_per_segment\": %s, "
        "\"channels_large\": %zu, \"sampler_playback_100k_ns\": %s, "
        "\"sampler_playback_2t_100k_ns\": %s, \"gsl_playback_100k_ns\": %s, "
        "\"compile_ns\": %s, \"bake_load_ns\": %s, \"blob_bytes\": %zu, "
        "\"kernel\": \"%s\", \"avx512_available\": %s, "
        "\"sampler_random_cursor_ns\": %s, \"sampler_random_100k_ns\": %s, "
        "\"gsl_random_100k_ns\": %s, \"sampler_random_64_ns\": %s, \"gsl_random_64_ns\": %s, "
        "\"points_64\": %d, \"pieces_64\": %zu, "
        "\"boost_playback_ns\": %s, \"boost_random_ns\": %s, "
        "\"seek_index_bytes_per_segment\": %s, \"seek_index_share\": %s, "
        "\"load_average_before\": \"%s\", \"load_average_after\": \"%s\"}\n",
        channels, points, kFrames, number(ns("sampler_playback")).c_str(),
        number(ns("sampler_random")).c_str(), number(ns("sampler_playback_2t")).c_str(),
        number(ns("reference_playback")).c_str(), number(ns("gsl_playback")).c_str(),
        number(ns("gsl_random")).c_str(), number(ns("sampler_still")).c_str(),
        number(ns("roofline")).c_str(), number(err_rel).c_str(), number(key_err).c_str(),
        number(bytes_per_segment).c_str(), large ? channels_large : 0,
        number(ns("sampler_playback_100k")).c_str(), number(ns("sampler_playback_2t_100k")).c_str(),
        number(ns("gsl_playback_100k")).c_str(), number(compile_ns).c_str(),
        number(load_ns).c_str(), g.blob_bytes, kernel.c_str(), avx512 ? "true" : "false",
        number(ns("sampler_random_cursor")).c_str(), number(ns("sampler_random_100k")).c_str(),
        number(ns("gsl_random_100k")).c_str(), number(ns("sampler_random_64")).c_str(),
        number(ns("gsl_random_64")).c_str(), kManyPoints, many_pieces,
        number(ns("boost_playback")).c_str(), number(ns("boost_random")).c_str(),
        number(index_per_segment).c_str(), number(index_share).c_str(), load_before.c_str(),
        load_after.c_str());
    return 0;
  }
  // Markdown, so that docs/performance.md takes it as it is.
  std::printf(
      "- machine: %s, %u hardware threads, AVX-512 available: %s; load average %s before "
      "the run, %s after\n",
      cpu_model().c_str(), std::thread::hardware_concurrency(), avx512 ? "yes" : "no",
      load_before.c_str(), load_after.c_str());
  std::printf(
      "- workload: %zu channels × %d points (7 curve types, half wrapped), %d frames at "
      "60 fps and %d random times; medians of %d repetitions\n",
      channels, points, kFrames, kFrames, repetitions);
  std::printf(
      "- build %.0f ms, compile %.0f ms: %zu channel segments → %zu pieces, %zu bytes "
      "(%.1f per channel segment, %.1f per piece; the seek's index %.2f per segment, %.1f %%); "
      "hot loop: %s\n",
      g.build_ms, g.compile_ms, g.source_segments, g.sampler.segment_count(),
      g.sampler.memory_bytes(), bytes_per_segment,
      static_cast<double>(g.sampler.memory_bytes()) /
          static_cast<double>(g.sampler.segment_count()),
      index_per_segment, 100.0 * index_share, kernel.c_str());
  std::printf(
      "- baked: a %zu-byte blob loads in %.3g ms: %.3g ns per channel against %.3g ns to "
      "compile one (%.0f× faster)\n",
      g.blob_bytes, g.load_ms, load_ns, compile_ns, compile_ns / load_ns);
  if (large) {
    std::printf(
        "- large workload, playback only: %zu channels × %d points, build %.0f ms, "
        "compile %.0f ms: %zu channel segments → %zu pieces, %zu bytes\n",
        channels_large, points, large_stats.build_ms, large_stats.compile_ms,
        large_stats.source_segments, large_stats.pieces, large_stats.bytes);
  } else {
    std::printf("- large workload: not run (--channels-large 0 or a filter excluding it)\n");
  }
  std::printf("\n");
  const double gsl_p = ns("gsl_playback"), gsl_r = ns("gsl_random");
  const double sp = ns("sampler_playback"), sr = ns("sampler_random"),
               s2 = ns("sampler_playback_2t");
  const double sp_l = ns("sampler_playback_100k"), s2_l = ns("sampler_playback_2t_100k");
  const double gsl_l = ns("gsl_playback_100k");
  const double sr_l = ns("sampler_random_100k"), gsl_rl = ns("gsl_random_100k");
  const double sr_m = ns("sampler_random_64"), gsl_rm = ns("gsl_random_64");
  const double boost_p = ns("boost_playback"), boost_r = ns("boost_random");
  // 100000 → "100k"; a count that is no whole thousand as it is.
  auto count_label = [](std::size_t n) {
    return n % 1000 == 0 ? std::to_string(n / 1000) + "k" : std::to_string(n);
  };
  const std::string large_label = count_label(channels_large);
  std::printf("| case | ns/sample | × sampler | wall ns |\n|---|---:|---:|---:|\n");
  auto row = [&](const std::string& label, const char* name, double base) {
    const double v = ns(name);
    std::printf("| %s | %s | %s | %s |\n", label.c_str(), number(v).c_str(),
                number(v / base).c_str(), number(wall_ns(name)).c_str());
  };
  row("sampler playback, 1 thread", "sampler_playback", sp);
  row("sampler random, 1 thread (the seek)", "sampler_random", sr);
  row("sampler random through a cursor (its jumps)", "sampler_random_cursor", sr);
  row("sampler playback, 2 threads (wall clock)", "sampler_playback_2t", sp);
  row("reference (Channel::value)", "reference_playback", sp);
#ifdef ANIMCURVE_HAVE_GSL
  row("GSL natural spline, playback", "gsl_playback", sp);
  row("GSL natural spline, random", "gsl_random", sr);
#else
  std::printf("| GSL peer | not built (libgsl-dev not found) | | |\n");
#endif
#ifdef ANIMCURVE_HAVE_BOOST_MATH
  row("Boost.Math makima, playback", "boost_playback", sp);
  row("Boost.Math makima, random", "boost_random", sr);
#else
  std::printf("| Boost.Math peer | not built (libboost-math-dev not found) | | |\n");
#endif
  row("sampler at one time again and again (the vectorised loops alone)", "sampler_still", sp);
  row("roofline (memcpy of the hot bytes)", "roofline", sp);
  if (large) {
    row("sampler playback " + large_label + ", 1 thread", "sampler_playback_100k", sp_l);
    row("sampler playback " + large_label + ", 2 threads (wall clock)", "sampler_playback_2t_100k",
        sp_l);
#ifdef ANIMCURVE_HAVE_GSL
    row("GSL natural spline, playback " + large_label, "gsl_playback_100k", sp_l);
#endif
    row("sampler random " + large_label + " (the seek)", "sampler_random_100k", sr_l);
#ifdef ANIMCURVE_HAVE_GSL
    row("GSL natural spline, random " + large_label, "gsl_random_100k", sr_l);
#endif
  }
  if (many) {
    row("sampler random, " + std::to_string(kManyPoints) + " points (the seek)",
        "sampler_random_64", sr_m);
#ifdef ANIMCURVE_HAVE_GSL
    row("GSL natural spline, random, " + std::to_string(kManyPoints) + " points", "gsl_random_64",
        sr_m);
#endif
  }
  std::printf(
      "\nns/sample: CPU time of the sampling thread, except 2 threads (wall clock); "
      "× sampler: relative to the sampler in the same access pattern and workload.\n\n");
  auto yes = [](bool b) { return b ? "yes" : "**no**"; };
  std::printf("| target | measured | reached |\n|---|---:|---|\n");
  auto ratio_row = [&](const std::string& what, double peer, double mine, double target) {
    std::printf("| %s ≥ %s× | %s× (peer %s ns, sampler %s ns) | %s |\n", what.c_str(),
                number(target).c_str(), number(peer / mine).c_str(), number(peer).c_str(),
                number(mine).c_str(), yes(peer / mine >= target));
  };
  ratio_row("playback against GSL", gsl_p, sp, 6);
  ratio_row("random (the seek) against GSL", gsl_r, sr, 4);
  if (large) ratio_row("random " + large_label + " against GSL", gsl_rl, sr_l, 4);
  if (many)
    ratio_row("random, " + std::to_string(kManyPoints) + " points, against GSL", gsl_rm, sr_m, 3);
  ratio_row("playback against Boost.Math makima", boost_p, sp, 4);
  ratio_row("random against Boost.Math makima", boost_r, sr, 4);
  std::printf("| 2 threads ≥ 1.7× one thread, %s | %s× (%s ns) | %s |\n",
              count_label(channels).c_str(), number(sp / s2).c_str(), number(s2).c_str(),
              yes(sp / s2 >= 1.7));
  if (large) {
    std::printf("| 2 threads ≥ 1.7× one thread, %s | %s× (%s ns) | %s |\n", large_label.c_str(),
                number(sp_l / s2_l).c_str(), number(s2_l).c_str(), yes(sp_l / s2_l >= 1.7));
    std::printf("| %s playback ≥ 6× GSL at %s | %s× (GSL %s ns, sampler %s ns) | %s |\n",
                large_label.c_str(), large_label.c_str(), number(gsl_l / sp_l).c_str(),
                number(gsl_l).c_str(), number(sp_l).c_str(), yes(gsl_l / sp_l >= 6));
  } else {
    std::printf("| 2 threads ≥ 1.7× one thread, 100k | not run | |\n");
    std::printf("| 100k playback ≥ 6× GSL at 100k | not run | |\n");
  }
  std::printf("| max error ≤ 1e-5 × (1 + range) | %s (%s absolute; fit %s) | %s |\n",
              number(err_rel).c_str(), number(err_abs).c_str(),
              number(g.sampler.fit_error()).c_str(), yes(err_rel <= 1e-5));
  std::printf("| key_error = 0 (sample = float(Channel::value) at key times) | %s | %s |\n",
              number(key_err).c_str(), yes(key_err == 0.0));
  std::printf("| bytes per channel segment ≤ 52 | %s (the seek's index %s) | %s |\n",
              number(bytes_per_segment).c_str(), number(index_per_segment).c_str(),
              yes(bytes_per_segment <= 52));
  std::printf("| kernel = avx512 on a CPU with AVX-512 | %s (avx512 available: %s) | %s |\n",
              kernel.c_str(), avx512 ? "yes" : "no", avx512 ? yes(kernel == "avx512") : "n/a");
  return 0;
}
