// The sampler benchmark (docs/performance.md): the runtime Sampler against the
// double-precision reference path and GSL's natural cubic spline on the same points, in ns per
// channel-sample, medians of repetitions; plus the sampler's error and memory, and a memcpy of
// its per-frame hot bytes as a roofline. Run through scripts/bench.
//
//   animcurve_bench [--channels N] [--points P] [--json] [Google Benchmark flags]
//
// Prints a readable table, or with --json one JSON object and nothing else on stdout.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <map>
#include <random>
#include <string>
#include <string_view>
#include <thread>
#include <vector>

#include <benchmark/benchmark.h>
#include <tbb/global_control.h>

#include <animcurve/channels/channel.hpp>
#include <animcurve/channels/sampler.hpp>

#ifdef ANIMCURVE_HAVE_GSL
#include <gsl/gsl_errno.h>
#include <gsl/gsl_spline.h>
#endif

namespace {

using namespace animcurve;

constexpr double kLength = 10.0;  // the scene: 600 frames at 60 fps
constexpr int kFrames = 600;
constexpr double kFps = 60.0;
constexpr int kRepetitions = 5;

constexpr const auto& kCurves = kCurveTypes;
constexpr const auto& kModes = kExtrapolations;

// The default workload (docs/performance.md): the seven curve types in equal shares, jittered key spacing
// (gaps 0.5–1.5 × the mean), half of them wrapped with period L, the open half with every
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

struct Setup {
  std::vector<Channel> channels;
  Sampler sampler;
  std::vector<double> playback, random;
  std::size_t source_segments = 0;
#ifdef ANIMCURVE_HAVE_GSL
  std::vector<gsl_spline*> splines;
  std::vector<gsl_interp_accel*> accels;
  std::vector<double> lo, hi;
#endif
};

Setup* g_setup = nullptr;

void playback_benchmark(benchmark::State& state, const std::vector<double>& times, bool parallel) {
  const Sampler& s = g_setup->sampler;
  SamplerCursor cursor = s.make_cursor();
  std::vector<float> out(s.channel_count());
  for (auto _ : state) {
    for (double t : times) {
      if (parallel) s.sample_parallel(t, cursor, out);
      else s.sample(t, cursor, out);
      benchmark::DoNotOptimize(out.data());
      benchmark::ClobberMemory();
    }
  }
}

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

// Collects the median of each benchmark's repetitions; prints nothing.
class MedianReporter : public benchmark::BenchmarkReporter {
 public:
  std::map<std::string, double> median_ns;      // per iteration, CPU time of the main thread
  std::map<std::string, double> median_real_ns;  // per iteration, wall clock
  std::vector<std::string> errors;
  bool ReportContext(const Context&) override { return true; }
  void ReportRuns(const std::vector<Run>& runs) override {
    for (const Run& r : runs) {
      if (r.error_occurred) errors.push_back(r.run_name.str() + ": " + r.error_message);
      if (r.run_type == Run::RT_Aggregate && r.aggregate_name == "median") {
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

}  // namespace

int main(int argc, char** argv) {
  std::size_t channels = 10000;
  int points = 16;
  bool json = false;
  std::vector<char*> rest{argv[0]};
  for (int i = 1; i < argc; ++i) {
    const std::string_view a = argv[i];
    if (a == "--channels" && i + 1 < argc) channels = std::strtoul(argv[++i], nullptr, 10);
    else if (a == "--points" && i + 1 < argc) points = std::atoi(argv[++i]);
    else if (a == "--json") json = true;
    else rest.push_back(argv[i]);
  }
  if (channels < 1 || points < 3) {
    std::fprintf(stderr, "animcurve_bench: need --channels ≥ 1 and --points ≥ 3\n");
    return 2;
  }
  const std::string load_before = load_average();
  int bargc = static_cast<int>(rest.size());
  benchmark::Initialize(&bargc, rest.data());
  // The machine's two cores: "2 threads" means exactly two.
  tbb::global_control threads(tbb::global_control::max_allowed_parallelism, 2);

  Setup g;
  const auto t_build = std::chrono::steady_clock::now();
  for (const ChannelSpec& spec : workload(channels, points)) {
    ChannelBuild b = Channel::build(spec);
    if (!b.ok()) {
      std::fprintf(stderr, "animcurve_bench: channel %s: %s\n", spec.name.c_str(),
                   b.errors.empty() ? "?" : b.errors[0].message.c_str());
      return 1;
    }
    g.source_segments += b.channel->segments().size();
    g.channels.push_back(std::move(*b.channel));
  }
  const auto t_compile = std::chrono::steady_clock::now();
  g.sampler = Sampler(g.channels);
  const auto t_done = std::chrono::steady_clock::now();
  for (int f = 0; f < kFrames; ++f) g.playback.push_back(f / kFps);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> when(0.0, kLength);
  for (int f = 0; f < kFrames; ++f) g.random.push_back(when(rng));
#ifdef ANIMCURVE_HAVE_GSL
  gsl_set_error_handler_off();
  for (const Channel& ch : g.channels) {
    // The channel's own points (less a dropped closing key) as a 1-D function.
    std::vector<double> x, y;
    for (const glm::dvec2& p : ch.points()) {
      x.push_back(p.x);
      y.push_back(p.y);
    }
    gsl_spline* s = gsl_spline_alloc(gsl_interp_cspline, x.size());
    gsl_spline_init(s, x.data(), y.data(), x.size());
    g.splines.push_back(s);
    g.accels.push_back(gsl_interp_accel_alloc());
    g.lo.push_back(x.front());
    g.hi.push_back(x.back());
  }
#endif
  g_setup = &g;

  const double samples = static_cast<double>(kFrames) * static_cast<double>(channels);
  auto add = [&](const char* name, auto&& fn) {
    benchmark::RegisterBenchmark(name, fn)
        ->Repetitions(kRepetitions)
        ->ReportAggregatesOnly(true)
        ->UseRealTime()
        ->Unit(benchmark::kNanosecond);
  };
  add("sampler_playback", [](benchmark::State& s) { playback_benchmark(s, g_setup->playback, false); });
  add("sampler_random", [](benchmark::State& s) { playback_benchmark(s, g_setup->random, false); });
  add("sampler_playback_2t", [](benchmark::State& s) { playback_benchmark(s, g_setup->playback, true); });
  add("reference_playback", [](benchmark::State& s) { reference_benchmark(s); });
#ifdef ANIMCURVE_HAVE_GSL
  add("gsl_playback", [](benchmark::State& s) { gsl_benchmark(s, g_setup->playback); });
  add("gsl_random", [](benchmark::State& s) { gsl_benchmark(s, g_setup->random); });
#endif
  add("roofline", [](benchmark::State& s) { roofline_benchmark(s); });

  MedianReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  benchmark::Shutdown();
  for (const std::string& e : reporter.errors) std::fprintf(stderr, "animcurve_bench: %s\n", e.c_str());

  // One thread: CPU time, which other processes on the (shared) machine do not inflate. Two
  // threads: wall clock, the only measure of what the second thread buys.
  auto ns = [&](const std::string& name) -> double {
    const auto& m = name.ends_with("_2t") ? reporter.median_real_ns : reporter.median_ns;
    const auto it = m.find(name);
    return it == m.end() ? NAN : it->second / samples;
  };
  auto wall_ns = [&](const std::string& name) -> double {
    const auto it = reporter.median_real_ns.find(name);
    return it == reporter.median_real_ns.end() ? NAN : it->second / samples;
  };
  const auto [err_rel, err_abs] = max_error(g);
  // Bytes per segment: the compiled memory per channel segment
  // (Channel::segments() summed over the channels), whatever the pieces they became.
  const double bytes_per_segment = static_cast<double>(g.sampler.memory_bytes()) /
                                   static_cast<double>(g.source_segments);
  auto number = [](double x) {
    if (!std::isfinite(x)) return std::string("null");
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.4g", x);
    return std::string(buf);
  };

  if (json) {
    // stdout is the JSON object alone; the load beside it goes to stderr.
    std::fprintf(stderr, "animcurve_bench: load average %s before the run, %s after\n",
                 load_before.c_str(), load_average().c_str());
    std::printf(
        "{\"channels\": %zu, \"points\": %d, \"frames\": %d, \"sampler_playback_ns\": %s, "
        "\"sampler_random_ns\": %s, \"sampler_playback_2t_ns\": %s, "
        "\"reference_playback_ns\": %s, \"gsl_playback_ns\": %s, \"gsl_random_ns\": %s, "
        "\"roofline_ns\": %s, \"max_error\": %s, \"bytes_per_segment\": %s}\n",
        channels, points, kFrames, number(ns("sampler_playback")).c_str(),
        number(ns("sampler_random")).c_str(), number(ns("sampler_playback_2t")).c_str(),
        number(ns("reference_playback")).c_str(), number(ns("gsl_playback")).c_str(),
        number(ns("gsl_random")).c_str(), number(ns("roofline")).c_str(), number(err_rel).c_str(),
        number(bytes_per_segment).c_str());
    return 0;
  }
  using ms = std::chrono::duration<double, std::milli>;
  // Markdown, so that docs/performance.md takes it as it is.
  std::printf("- machine: %s, %u hardware threads; load average %s before the run, %s after\n",
              cpu_model().c_str(), std::thread::hardware_concurrency(), load_before.c_str(),
              load_average().c_str());
  std::printf("- workload: %zu channels × %d points (7 curve types, half wrapped), %d frames at "
              "60 fps and %d random times; medians of %d repetitions\n",
              channels, points, kFrames, kFrames, kRepetitions);
  std::printf("- build %.0f ms, compile %.0f ms: %zu channel segments → %zu pieces, %zu bytes "
              "(%.1f per channel segment, %.1f per piece); hot loop: %s\n\n",
              ms(t_compile - t_build).count(), ms(t_done - t_compile).count(), g.source_segments,
              g.sampler.segment_count(), g.sampler.memory_bytes(), bytes_per_segment,
              static_cast<double>(g.sampler.memory_bytes()) /
                  static_cast<double>(g.sampler.segment_count()),
              g.sampler.kernel());
  const double gsl_p = ns("gsl_playback"), gsl_r = ns("gsl_random");
  const double sp = ns("sampler_playback"), sr = ns("sampler_random"), s2 = ns("sampler_playback_2t");
  std::printf("| case | ns/sample | × sampler | wall ns |\n|---|---:|---:|---:|\n");
  auto row = [&](const char* label, const char* name, double base) {
    const double v = ns(name);
    std::printf("| %s | %s | %s | %s |\n", label, number(v).c_str(), number(v / base).c_str(),
                number(wall_ns(name)).c_str());
  };
  row("sampler playback, 1 thread", "sampler_playback", sp);
  row("sampler random, 1 thread", "sampler_random", sr);
  row("sampler playback, 2 threads (wall clock)", "sampler_playback_2t", sp);
  row("reference (Channel::value)", "reference_playback", sp);
#ifdef ANIMCURVE_HAVE_GSL
  row("GSL natural spline, playback", "gsl_playback", sp);
  row("GSL natural spline, random", "gsl_random", sr);
#else
  std::printf("| GSL peer | not built (libgsl-dev not found) | | |\n");
#endif
  row("roofline (memcpy of the hot bytes)", "roofline", sp);
  std::printf("\nns/sample: CPU time of the sampling thread, except 2 threads (wall clock); "
              "× sampler: relative to the sampler in the same access pattern.\n\n");
  auto yes = [](bool b) { return b ? "yes" : "**no**"; };
  std::printf("| target | measured | reached |\n|---|---:|---|\n");
  std::printf("| playback ≤ 2.5 ns | %s ns | %s |\n", number(sp).c_str(), yes(sp <= 2.5));
  std::printf("| playback ≥ 10× faster than GSL | %s× | %s |\n", number(gsl_p / sp).c_str(),
              yes(gsl_p / sp >= 10));
  std::printf("| random ≥ 4× faster than GSL | %s× | %s |\n", number(gsl_r / sr).c_str(),
              yes(gsl_r / sr >= 4));
  std::printf("| 2 threads ≥ 1.7× one | %s× | %s |\n", number(sp / s2).c_str(),
              yes(sp / s2 >= 1.7));
  std::printf("| max error ≤ 1e-5 × (1 + range) | %s (%s absolute; fit %s) | %s |\n",
              number(err_rel).c_str(), number(err_abs).c_str(),
              number(g.sampler.fit_error()).c_str(), yes(err_rel <= 1e-5));
  std::printf("| bytes per channel segment ≤ 48 | %s | %s |\n", number(bytes_per_segment).c_str(),
              yes(bytes_per_segment <= 48));
  return 0;
}
