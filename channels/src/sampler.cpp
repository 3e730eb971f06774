// The runtime Sampler (docs/performance.md): compiling channels into pieces that are cubics in
// local time, and sampling them with a caller-owned cursor.
//
// Compiling. Every segment becomes one or more pieces θ ≈ c0 + c1·x + c2·x² + c3·x³ with
// x = t − t0. Step and straight segments and hermite segments (t(u) linear) are exact cubics in
// t; a parametric Bézier segment is interpolated at four Chebyshev times (its t(u) inverted by
// bisection, offline) and checked against the exact graph (t(u), θ(u)) on a dense grid of u,
// with the float arithmetic of the runtime; a piece over the tolerance is halved in u. Halving
// in u, not in t, concentrates pieces where t′(u) is small — near-vertical tangents.
//
// Time maps. Open channels with hold or linear ends need none: their ends are two extra pieces
// (before the first key, after the last). Wrapped channels of one period share t mod period,
// computed once per call, because their pieces are laid out on [0, period) rather than on
// [start, start + period). Only open channels repeating on a side (cycle, cycle-offset,
// oscillate) replay Channel::map_time per channel.
#include <animcurve/channels/sampler.hpp>

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <limits>
#include <map>
#include <numbers>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/partitioner.h>

namespace animcurve {
namespace {

constexpr float kNaNf = std::numeric_limits<float>::quiet_NaN();

bool repeats(Extrapolation e) {
  return e == Extrapolation::cycle || e == Extrapolation::cycle_offset ||
         e == Extrapolation::oscillate;
}

double coordinate(double p0, double p1, double p2, double p3, double u) {
  const double s = 1.0 - u;
  const double a = s * p0 + u * p1, b = s * p1 + u * p2, c = s * p2 + u * p3;
  const double d = s * a + u * b, e = s * b + u * c;
  return s * d + u * e;
}

// The float evaluation exactly as the runtime does it.
float horner(const float c[4], float x) { return c[0] + x * (c[1] + x * (c[2] + x * c[3])); }

// t mod period in [0, period); fmod is exact, so this matches Channel::map_time to rounding.
double wrap_time(double t, double period) {
  double r = std::fmod(t, period);
  if (r < 0.0) r += period;
  if (!(r < period)) r = 0.0;
  return r;
}

// std::fmod(x, y) bit for bit (both are exact), without its slow loop: the quotient from the
// rounded reciprocal inv_y ≈ 1/y is at most one off for the |x / y| the sampler meets, and the fused
// multiply-add gives the exact remainder once the quotient is right.
double exact_fmod(double x, double y, double inv_y) {
  const double estimate = x * inv_y;
  // Truncation by conversion: one instruction, where std::trunc is a library call in the
  // portable (SSE2) build.
  if (!(std::abs(estimate) < 0x1p52)) return std::fmod(x, y);
  double q = static_cast<double>(static_cast<std::int64_t>(estimate));
  for (int i = 0; i < 3; ++i) {
    const double r = std::fma(-q, y, x);
    if (x >= 0.0 ? r < 0.0 : r > 0.0) q += x >= 0.0 ? -1.0 : 1.0;
    else if (std::abs(r) >= y) q += x >= 0.0 ? 1.0 : -1.0;
    else return r == 0.0 ? std::copysign(0.0, x) : r;
  }
  return std::fmod(x, y);
}

// Fits one channel's pieces (on its own time axis shifted by −shift) and appends them.
template <class Piece>
class PieceFitter {
 public:
  PieceFitter(std::vector<Piece>& out, double tolerance) : out_(out), tol_(tolerance) {}

  double worst() const { return worst_; }

  void constant(double t0, double value) { emit(t0, {value, 0.0, 0.0, 0.0}, 0.0); }
  void line(double t0, double value, double slope) { emit(t0, {value, slope, 0.0, 0.0}, 0.0); }

  // The part of segment `s` whose frame time t(u) − shift lies in [ta, tb], as few pieces as
  // the tolerance allows: each piece is the longest (found by bisection on its end) that fits.
  void segment(const Segment& s, double shift, double ta, double tb) {
    if (!(tb > ta)) return;
    if (s.kind == SegmentKind::constant) {
      constant(ta, s.bezier.v[0].y);
      return;
    }
    b_ = &s.bezier;
    shift_ = shift;
    double ua = ta + shift <= s.t0() ? 0.0 : invert(ta + shift, 0.0, 1.0);
    const double u_end = tb + shift >= s.t1() ? 1.0 : invert(tb + shift, 0.0, 1.0);
    double t_from = ta;
    while (t_from < tb) {
      Fit best = fit(ua, u_end, t_from, tb);
      double u_to = u_end, t_to = tb;
      if (best.error > tol_) {
        // Bisect on the piece's end: `ok` fits, `bad` does not.
        double ok = ua, bad = u_end;
        Fit ok_fit{};
        bool have_ok = false;
        for (int i = 0; i < 40 && bad - ok > 1e-3 * (bad - ua); ++i) {
          const double mid = 0.5 * (ok + bad);
          const double tm = std::clamp(t_of(mid) - shift_, t_from, tb);
          if (!(tm > t_from)) break;
          const Fit f = fit(ua, mid, t_from, tm);
          if (f.error <= tol_) {
            ok = mid;
            ok_fit = f;
            have_ok = true;
          } else {
            bad = mid;
          }
        }
        if (have_ok) {
          u_to = ok;
          best = ok_fit;
        } else {
          // Nothing short enough fits within time resolution: take the shortest tried.
          u_to = bad;
          best = fit(ua, bad, t_from, std::clamp(t_of(bad) - shift_, t_from, tb));
        }
        t_to = std::clamp(t_of(u_to) - shift_, t_from, tb);
        if (!(t_to > t_from)) {
          // Below time resolution: the rest of the segment in one piece.
          u_to = u_end;
          t_to = tb;
          best = fit(ua, u_end, t_from, tb);
        }
      }
      out_.push_back({t_from, {best.c[0], best.c[1], best.c[2], best.c[3]}});
      worst_ = std::max(worst_, best.error);
      ua = u_to;
      t_from = t_to;
    }
  }

 private:
  double t_of(double u) const {
    const auto& v = b_->v;
    return coordinate(v[0].x, v[1].x, v[2].x, v[3].x, u);
  }
  double theta_of(double u) const {
    const auto& v = b_->v;
    if (u == 0.0) return v[0].y;
    if (u == 1.0) return v[3].y;
    return coordinate(v[0].y, v[1].y, v[2].y, v[3].y, u);
  }
  double dt_of(double u) const {
    const auto& v = b_->v;
    const double w = 1.0 - u;
    return 3.0 * (w * w * (v[1].x - v[0].x) + 2.0 * u * w * (v[2].x - v[1].x) +
                  u * u * (v[3].x - v[2].x));
  }
  // The u in [lo, hi] with t(u) = t: Newton's method inside a shrinking bracket on the
  // monotonic t(u), bisecting whenever Newton would leave it.
  double invert(double t, double lo, double hi) const {
    double u = 0.5 * (lo + hi);
    for (int i = 0; i < 100; ++i) {
      const double f = t_of(u) - t;
      if (f == 0.0) return u;
      (f < 0.0 ? lo : hi) = u;
      const double d = dt_of(u);
      double next = d > 0.0 ? u - f / d : 0.5 * (lo + hi);
      if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
      if (next == u || !(next > lo && next < hi)) break;
      u = next;
    }
    return std::abs(t_of(lo) - t) <= std::abs(t_of(hi) - t) ? lo : hi;
  }

  // Cubic through four (x, θ) nodes, x normalised to [0, 1] over h; coefficients in x = t − ta.
  // Falls back to the chord when the nodes are not distinct (a piece near time resolution).
  std::array<double, 4> interpolate(double ua, double ub, double ta, double h) const {
    std::array<double, 4> x{}, y{};
    bool distinct = true;
    for (int k = 0; k < 4; ++k) {
      const double target = ta + h * 0.5 * (1.0 - std::cos((2 * k + 1) * std::numbers::pi / 8));
      const double u = invert(target + shift_, ua, ub);
      x[k] = (t_of(u) - shift_ - ta) / h;
      y[k] = theta_of(u);
      if (k > 0 && !(x[k] > x[k - 1])) distinct = false;
    }
    if (!distinct) {
      const double a = theta_of(ua), b = theta_of(ub);
      return {a, (b - a) / h, 0.0, 0.0};
    }
    // Newton's divided differences, then expanded to the power basis in normalised x.
    std::array<double, 4> d = y;
    for (int j = 1; j < 4; ++j) {
      for (int k = 3; k >= j; --k) d[k] = (d[k] - d[k - 1]) / (x[k] - x[k - j]);
    }
    std::array<double, 4> a{d[3], 0.0, 0.0, 0.0};  // a[m] is the coefficient of x^m
    for (int j = 2; j >= 0; --j) {
      for (int m = 3; m >= 1; --m) a[m] = a[m - 1] - x[j] * a[m];
      a[0] = d[j] - x[j] * a[0];
    }
    // Rescaled from normalised x to x = t − ta.
    return {a[0], a[1] / h, a[2] / (h * h), a[3] / (h * h * h)};
  }

  double error(const float c[4], double ua, double ub, double ta) const {
    constexpr int kGrid = 32;
    double e = 0.0;
    for (int j = 0; j <= kGrid; ++j) {
      const double u = ua + (ub - ua) * j / kGrid;
      const float x = static_cast<float>(t_of(u) - shift_ - ta);
      const double d = std::abs(static_cast<double>(horner(c, x)) - theta_of(u));
      if (!(d <= e)) e = std::isnan(d) ? std::numeric_limits<double>::infinity() : d;
    }
    return e;
  }

  struct Fit {
    float c[4];
    double error;
  };
  // The cubic over [ua, ub] (frame times [ta, tb]) and its error on the dense grid.
  Fit fit(double ua, double ub, double ta, double tb) const {
    const double h = tb - ta;
    Fit f{};
    const std::array<double, 4> a = interpolate(ua, ub, ta, h);
    for (int k = 0; k < 4; ++k) f.c[k] = static_cast<float>(a[k]);
    f.error = error(f.c, ua, ub, ta);
    if (!std::isfinite(f.error)) {
      // Coefficients beyond float range over a vanishing time span: the chord instead.
      const double v0 = theta_of(ua), v1 = theta_of(ub);
      f.c[0] = static_cast<float>(v0);
      f.c[1] = static_cast<float>((v1 - v0) / h);
      f.c[2] = f.c[3] = 0.0f;
      f.error = error(f.c, ua, ub, ta);
    }
    return f;
  }

  void emit(double t0, std::array<double, 4> a, double e) {
    out_.push_back({t0,
                    {static_cast<float>(a[0]), static_cast<float>(a[1]), static_cast<float>(a[2]),
                     static_cast<float>(a[3])}});
    worst_ = std::max(worst_, e);
  }

  std::vector<Piece>& out_;
  double tol_;
  double worst_ = 0.0;
  const CubicBezier* b_ = nullptr;
  double shift_ = 0.0;
};

// The range of the values a channel passes through at its segment ends (its keys, roughly):
// the scale of the accuracy bound.
double key_range(const Channel& ch) {
  const auto segs = ch.segments();
  if (segs.empty()) return 0.0;
  double lo = segs.front().bezier.v[0].y, hi = lo;
  for (const Segment& s : segs) {
    lo = std::min({lo, s.bezier.v[0].y, s.bezier.v[3].y});
    hi = std::max({hi, s.bezier.v[0].y, s.bezier.v[3].y});
  }
  return hi - lo;
}

// Pieces of an open channel on its own time axis: [before, segments…, after]. The ends are
// Channel's hold/linear extrapolation (for a repeating end: the value at the key, which only
// the exact end time reaches).
template <class Fitter>
void fit_open(const Channel& ch, Fitter& fit) {
  const auto segs = ch.segments();
  const double start = ch.start(), end = ch.end();
  const double pre_slope =
      ch.pre() == Extrapolation::linear ? ch.evaluate(start - 1.0).slope : 0.0;
  fit.line(start, segs.front().bezier.v[0].y, pre_slope);
  for (const Segment& s : segs) fit.segment(s, 0.0, s.t0(), s.t1());
  const double post_slope = ch.post() == Extrapolation::linear ? ch.evaluate(end + 1.0).slope : 0.0;
  fit.line(end, ch.value(end), post_slope);
}

// Pieces of a wrapped channel laid out on [0, L): the copy of the segments shifted by (k0 + 1)L
// covers [0, s), the copy shifted by k0·L covers [s, L), s = start − k0·L.
template <class Fitter>
void fit_wrapped(const Channel& ch, Fitter& fit) {
  const double L = ch.period();
  const double k0 = std::floor(ch.start() / L);
  for (const double k : {k0 + 1.0, k0}) {
    const double shift = k * L;
    for (const Segment& s : ch.segments()) {
      fit.segment(s, shift, std::max(s.t0() - shift, 0.0), std::min(s.t1() - shift, L));
    }
  }
}

}  // namespace

Sampler::Sampler(std::span<const Channel> channels) {
  static std::atomic<std::uint64_t> serial{0};
  id_ = ++serial;
  const std::size_t n = channels.size();
  // Group keys: 0 direct, 1 wrapped (then by period), 2 mapped; stable within a group.
  std::vector<std::uint32_t> order(n);
  auto kind_of = [&](const Channel& ch) {
    if (ch.segments().empty()) return Group::Kind::direct;
    if (ch.wraps()) {
      const bool jumps = std::any_of(ch.segments().begin(), ch.segments().end(),
                                     [](const Segment& s) { return s.kind == SegmentKind::constant; });
      return jumps ? Group::Kind::mapped : Group::Kind::wrapped;
    }
    return repeats(ch.pre()) || repeats(ch.post()) ? Group::Kind::mapped : Group::Kind::direct;
  };
  for (std::size_t i = 0; i < n; ++i) order[i] = static_cast<std::uint32_t>(i);
  std::stable_sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) {
    const Group::Kind ka = kind_of(channels[a]), kb = kind_of(channels[b]);
    if (ka != kb) return ka < kb;
    return ka == Group::Kind::wrapped && channels[a].period() < channels[b].period();
  });

  output_ = order;
  internal_.assign(n, 0);
  group_of_.assign(n, 0);
  first_.reserve(n + 1);
  for (std::uint32_t i = 0; i < n; ++i) {
    const Channel& ch = channels[order[i]];
    internal_[order[i]] = i;
    const Group::Kind kind = kind_of(ch);
    const double period = kind == Group::Kind::wrapped ? ch.period() : 0.0;
    if (groups_.empty() || groups_.back().kind != kind || groups_.back().period != period) {
      groups_.push_back({kind, period, i, i});
    }
    groups_.back().end = i + 1;
    group_of_[i] = static_cast<std::uint32_t>(groups_.size() - 1);

    first_.push_back(static_cast<std::uint32_t>(pieces_.size()));
    const double range = key_range(ch);
    PieceFitter<Piece> fit(pieces_, kFitTolerance * (1.0 + range));
    if (ch.segments().empty()) {
      fit.constant(ch.start(), ch.value(ch.start()));
    } else if (kind == Group::Kind::wrapped) {
      fit_wrapped(ch, fit);
    } else if (ch.wraps()) {
      for (const Segment& s : ch.segments()) fit.segment(s, 0.0, s.t0(), s.t1());
    } else {
      fit_open(ch, fit);
    }
    fit_error_ = std::max(fit_error_, fit.worst() / (1.0 + range));
    if (kind == Group::Kind::mapped) {
      cycles_.push_back({ch.start(), ch.end(), ch.value(ch.end()) - ch.value(ch.start()),
                         ch.wraps() ? ch.period() : 0.0, ch.wraps() ? 1.0 / ch.period() : 0.0,
                         ch.pre(), ch.post()});
    }
  }
  first_.push_back(static_cast<std::uint32_t>(pieces_.size()));
  pieces_.push_back({std::numeric_limits<double>::infinity(), {0.0f, 0.0f, 0.0f, 0.0f}});
  pieces_.shrink_to_fit();
}

std::size_t Sampler::channel_count() const { return output_.size(); }

std::size_t Sampler::segment_count() const {
  return pieces_.empty() ? 0 : pieces_.size() - 1;  // less the padding piece
}

std::size_t Sampler::memory_bytes() const {
  return sizeof(*this) + pieces_.size() * sizeof(Piece) +
         (first_.size() + output_.size() + internal_.size() + group_of_.size()) *
             sizeof(std::uint32_t) +
         groups_.size() * sizeof(Group) + cycles_.size() * sizeof(Cycle);
}

std::size_t Sampler::hot_bytes_per_frame() const {
  return channel_count() *
         (sizeof(SamplerCursor::Active) + sizeof(std::uint32_t) + sizeof(float));
}

SamplerCursor Sampler::make_cursor() const {
  SamplerCursor c;
  prepare(c);
  return c;
}

void Sampler::prepare(SamplerCursor& cursor) const {
  const std::size_t n = channel_count();
  if (cursor.owner_ == id_ && cursor.active_.size() == n) return;
  cursor.owner_ = id_;
  cursor.segment_.resize(n);
  // An empty range: the first sample of each channel refills it.
  cursor.active_.assign(n, SamplerCursor::Active{0.0, 0.0, 0.0, {0.0f, 0.0f, 0.0f, 0.0f}});
  for (std::size_t i = 0; i < n; ++i) cursor.segment_[i] = first_[i];
}

namespace {

// The piece of [first, last] holding t: the largest index whose t0 ≤ t (the first piece holds
// everything before the second one's start), trying the next two first for forward playback.
template <class Piece>
std::uint32_t locate(const Piece* pieces, std::uint32_t first, std::uint32_t last,
                     std::uint32_t p, double t) {
  if (p - first > last - first) p = first;
  if (t >= pieces[p].t0 || p == first) {
    for (int step = 0; step < 3; ++step) {
      if (p == last || t < pieces[p + 1].t0) return p;
      ++p;
    }
  }
  std::uint32_t lo = first + 1, hi = last + 1;
  while (lo < hi) {
    const std::uint32_t mid = lo + (hi - lo) / 2;
    if (pieces[mid].t0 <= t) lo = mid + 1;
    else hi = mid;
  }
  return lo - 1;
}

template <class Active>
inline float evaluate(const Active& a, double t) {
  // Clamped so that an extrapolation piece far away never computes 0 · ∞.
  const double x = std::clamp(t - a.origin, -1e38, 1e38);
  return horner(a.c, static_cast<float>(x));
}

constexpr double kInf = std::numeric_limits<double>::infinity();

}  // namespace

void Sampler::refill(double t, std::uint32_t i, SamplerCursor& cursor) const {
  const std::uint32_t first = first_[i], last = first_[i + 1] - 1;
  const std::uint32_t p = locate(pieces_.data(), first, last, cursor.segment_[i], t);
  cursor.segment_[i] = p;
  const Piece& piece = pieces_[p];
  SamplerCursor::Active& a = cursor.active_[i];
  a.lo = p == first ? -kInf : piece.t0;
  a.hi = p == last ? kInf : pieces_[p + 1].t0;
  a.origin = piece.t0;
  std::copy(piece.c, piece.c + 4, a.c);
}

float Sampler::sample_one(double t, std::uint32_t i, SamplerCursor& cursor) const {
  const Group& g = groups_[group_of_[i]];
  SamplerCursor::Active& a = cursor.active_[i];
  auto at = [&](double local) {
    if (!(local >= a.lo && local < a.hi)) refill(local, i, cursor);
    return evaluate(a, local);
  };
  if (g.kind == Group::Kind::direct) return at(t);
  if (g.kind == Group::Kind::wrapped) return at(wrap_time(t, g.period));
  // Channel::map_time, operation for operation.
  const Cycle& c = cycles_[i - g.begin];
  if (c.period > 0.0) {
    double r = exact_fmod(t - c.start, c.period, c.inv_period);
    if (r < 0.0) r += c.period;
    if (!(r < c.period)) r = 0.0;
    return at(std::min(c.start + r, c.end));
  }
  const bool before = t < c.start, after = t > c.end;
  const Extrapolation mode = before ? c.pre : c.post;
  if ((!before && !after) || !repeats(mode)) return at(t);
  const double T = c.end - c.start;
  const double d = t - c.start;
  double k = std::floor(d / T);
  double r = d - k * T;
  if (r < 0.0) r = 0.0;
  if (!(r < T)) {
    r = 0.0;
    k += 1.0;
  }
  double local = c.start + r;
  if (mode == Extrapolation::cycle_offset) {
    return static_cast<float>(static_cast<double>(at(local)) + k * c.offset);
  }
  if (mode == Extrapolation::oscillate && std::fmod(std::abs(k), 2.0) == 1.0) {
    local = c.end - r;
    // Mirrored time runs backwards: at a joint it takes the left limit (the piece ending
    // there), which differs from the right one only for step curves.
    if (!(local > a.lo && local <= a.hi)) {
      refill(local, i, cursor);
      const std::uint32_t p = cursor.segment_[i];
      if (p > first_[i] + 1 && local == pieces_[p].t0) {
        cursor.segment_[i] = p - 1;
        refill(pieces_[p - 1].t0, i, cursor);
      }
    }
    return evaluate(a, local);
  }
  return at(local);
}

void Sampler::sample_range(double t, std::uint32_t begin, std::uint32_t end,
                           SamplerCursor& cursor, std::span<float> out) const {
  const std::uint32_t* output = output_.data();
  SamplerCursor::Active* active = cursor.active_.data();
  float* o = out.data();
  for (const Group& g : groups_) {
    const std::uint32_t b = std::max(begin, g.begin), e = std::min(end, g.end);
    if (b >= e) continue;
    if (g.kind == Group::Kind::mapped) {
      for (std::uint32_t i = b; i < e; ++i) o[output[i]] = sample_one(t, i, cursor);
      continue;
    }
    const double u = g.kind == Group::Kind::wrapped ? wrap_time(t, g.period) : t;
    for (std::uint32_t i = b; i < e; ++i) {
      const SamplerCursor::Active& a = active[i];
      if (!(u >= a.lo && u < a.hi)) [[unlikely]] refill(u, i, cursor);
      o[output[i]] = evaluate(a, u);
    }
  }
}

void Sampler::sample(double t, SamplerCursor& cursor, std::span<float> out) const {
  if (out.size() != channel_count()) {
    std::fill(out.begin(), out.end(), kNaNf);
    return;
  }
  prepare(cursor);
  sample_range(t, 0, static_cast<std::uint32_t>(channel_count()), cursor, out);
}

void Sampler::sample(double t, SamplerCursor& cursor, std::span<const std::uint32_t> subset,
                     std::span<float> out) const {
  prepare(cursor);
  const std::size_t n = std::min(subset.size(), out.size());
  for (std::size_t k = 0; k < n; ++k) {
    if (subset[k] >= channel_count()) {
      out[k] = kNaNf;
      continue;
    }
    const std::uint32_t i = internal_[subset[k]];
    out[k] = sample_one(t, i, cursor);
  }
  for (std::size_t k = n; k < out.size(); ++k) out[k] = kNaNf;
}

void Sampler::sample_frames(std::span<const double> times, SamplerCursor& cursor,
                            std::span<float> out) const {
  const std::size_t n = channel_count();
  if (out.size() != times.size() * n) {
    std::fill(out.begin(), out.end(), kNaNf);
    return;
  }
  prepare(cursor);
  for (std::size_t f = 0; f < times.size(); ++f) {
    sample_range(times[f], 0, static_cast<std::uint32_t>(n), cursor, out.subspan(f * n, n));
  }
}

void Sampler::sample_parallel(double t, SamplerCursor& cursor, std::span<float> out) const {
  if (out.size() != channel_count()) {
    std::fill(out.begin(), out.end(), kNaNf);
    return;
  }
  prepare(cursor);
  const auto n = static_cast<std::uint32_t>(channel_count());
  // Below a few thousand channels a frame is shorter than waking a second thread.
  constexpr std::uint32_t kGrain = 2048;
  tbb::parallel_for(
      tbb::blocked_range<std::uint32_t>(0, n, kGrain),
      [&](const tbb::blocked_range<std::uint32_t>& r) {
        sample_range(t, r.begin(), r.end(), cursor, out);
      },
      tbb::static_partitioner());
}

}  // namespace animcurve
