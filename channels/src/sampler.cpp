// The runtime Sampler (docs/performance.md): compiling channels into pieces that are
// polynomials in normalised local time, and sampling them with a caller-owned cursor.
//
// Compiling. Every segment becomes one or more pieces θ ≈ c0 + c1·x + … with
// x = float(t − t0) · scale, scale ≈ 1/(piece length), so 0 ≤ x ≤ 1 and the coefficients stay
// of the order of the values however short or long the piece. Constant, straight and hermite
// segments (t(u) linear) are exact polynomials in t of degree 0, 1 and 3; a held-next segment
// is its key's value for one time step, then the next value. A parametric Bézier segment (its
// t(u) inverted offline) and an easing segment (t linear; pieces cut at the easing's kinks)
// are interpolated by a polynomial of degree kDegree (7) at the kDegree + 1 Chebyshev extrema,
// which include the piece's ends, so a piece that starts at a key starts at float(θ); each is
// checked against the exact graph (t(u), θ(u)) on a dense grid of u, with the float arithmetic
// of the runtime; where one polynomial is over the tolerance the piece is cut at the longest
// length that fits (bisection on its end, in u: that concentrates pieces where t′(u) is small,
// near-vertical tangents). Every piece, exact ones included, is verified.
//
// Time maps. Open channels with hold or linear ends need none: their ends are two extra pieces
// (before the first key, after the last). Wrapped channels of one period share t mod period,
// computed once per call, because their pieces are laid out on [0, period) rather than on
// [start, start + period). Only open channels repeating on a side (cycle, cycle-offset,
// oscillate) and wrapped step channels replay Channel::map_time per channel.
//
// Sampling, per block of channels: a vectorised check of every cursor piece against the time
// (and against the next frame's predicted time), a scalar fix-up of the few that left their
// piece (refill) or will leave it next frame (prefetch, so the refill then hits the cache),
// then the vectorised Horner loop. The two vectorised loops are compiled twice, for AVX2 + FMA
// and for portable x86-64, and the CPU picks one when the sampler is built.
#include <animcurve/channels/sampler.hpp>

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <numbers>
#include <vector>

#include <animcurve/engine/number.hpp>

#include "slerp.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/partitioner.h>

namespace animcurve {
namespace {

constexpr float kNaNf = std::numeric_limits<float>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr int kCoefs = Sampler::kDegree + 1;
// Channels per block of the hot loop: the cursor's arrays for one block stay in L1 between the
// check and the Horner pass.
constexpr std::uint32_t kBlock = 64;
// Normalised local times are clamped to this, so that the piece before or after the keys never
// computes 0 · ∞ far away (x is ≥ 0: the piece before the keys runs backwards).
constexpr float kClampf = 1e38f;
// Samples are clamped to float's finite range: a value whose exact θ lies beyond it (a linear
// extrapolation or cycle-offset far away) is the largest float of its sign, never infinity.
constexpr float kMaxf = std::numeric_limits<float>::max();
float saturate(double v) {
  return static_cast<float>(std::clamp(v, -static_cast<double>(kMaxf),
                                       static_cast<double>(kMaxf)));
}

bool repeats(Extrapolation e) {
  return e == Extrapolation::cycle || e == Extrapolation::cycle_offset ||
         e == Extrapolation::oscillate;
}

// The portable runtime arithmetic (the AVX2 loop fuses the multiply-adds; the fit tolerance
// leaves room for that difference of an ulp or two).
float local_x(double t, double origin, float scale) {
  const float x = static_cast<float>(t - origin) * scale;
  return x < kClampf ? x : kClampf;
}
float horner(const float* c, int n, float x) {
  float v = 0.0f;
  for (int k = n - 1; k >= 0; --k) v = v * x + c[k];
  return v;
}

// std::floor without the library call the portable (SSE2) build makes: exact, since a double
// of magnitude ≥ 2^52 is an integer already and the conversion truncates exactly below it.
double floor_exact(double q) {
  if (!(std::abs(q) < 0x1p52)) return q;
  const double k = static_cast<double>(static_cast<std::int64_t>(q));
  return k > q ? k - 1.0 : k;
}
// std::fmod(std::abs(k), 2.0) == 1.0 for an integer-valued k: every double ≥ 2^53 is even.
bool is_odd(double k) {
  const double a = std::abs(k);
  return a < 0x1p53 && (static_cast<std::int64_t>(a) & 1) == 1;
}

// t mod period in [0, period); fmod is exact, so this matches Channel::map_time to rounding.
double wrap_time(double t, double period) {
  double r = std::fmod(t, period);
  if (r < 0.0) r += period;
  if (!(r < period)) r = 0.0;
  return r;
}

// std::fmod(x, y) bit for bit (both are exact), without its slow loop: the quotient from the
// rounded reciprocal inv_y ≈ 1/y is at most one off for the |x / y| the sampler meets, and the
// fused multiply-add gives the exact remainder once the quotient is right.
double exact_fmod(double x, double y, double inv_y) {
  const double estimate = x * inv_y;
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

// One channel's pieces as the fitter makes them; finish() appends them to the Sampler's arrays
// with as many coefficients per piece as the channel's largest piece needs.
struct PieceArrays {
  std::vector<double> starts;
  std::vector<std::array<float, Sampler::kDegree + 1>> coefs;
  int count = 1;

  void push(double t0, const float* c, int n) {
    while (n > 1 && c[n - 1] == 0.0f) --n;  // trailing zeros (a hold piece keeps one)
    starts.push_back(t0);
    auto& a = coefs.emplace_back();
    a.fill(0.0f);
    std::copy(c, c + n, a.begin());
    count = std::max(count, n);
  }
  // `end`: where the last piece's normalisation ends (+∞: it has none, scale 1).
  void finish(double end, std::vector<double>& start, std::vector<float>& coef,
              std::vector<std::uint8_t>& coef_count) {
    start.insert(start.end(), starts.begin(), starts.end());
    start.push_back(end);
    for (const auto& a : coefs) coef.insert(coef.end(), a.begin(), a.begin() + count);
    coef_count.push_back(static_cast<std::uint8_t>(count));
    starts.clear();
    coefs.clear();
    count = 1;
  }
};

// The x scale of a piece from its start and end, at compile and load time alike: ≈ 1/length;
// −1 for the piece before the keys (it runs backwards from its end), 1 for the one after them.
float piece_scale(double t0, double t1) {
  if (t0 == -kInf) return -1.0f;
  if (t1 == kInf) return 1.0f;
  const float s = static_cast<float>(1.0 / (t1 - t0));
  return std::isfinite(s) ? s : std::numeric_limits<float>::max();
}

// Polynomial coefficients (power basis, degree < N) through N nodes (x, y): Newton's divided
// differences expanded. False when the nodes are not distinct.
template <int N>
bool interpolate(const std::array<double, N>& x, const std::array<double, N>& y,
                 std::array<double, N>& a) {
  for (int k = 1; k < N; ++k) {
    if (!(x[k] > x[k - 1])) return false;
  }
  std::array<double, N> d = y;
  for (int j = 1; j < N; ++j) {
    for (int k = N - 1; k >= j; --k) d[k] = (d[k] - d[k - 1]) / (x[k] - x[k - j]);
  }
  a.fill(0.0);
  a[0] = d[N - 1];
  for (int j = N - 2; j >= 0; --j) {
    for (int m = N - 1; m >= 1; --m) a[m] = a[m - 1] - x[j] * a[m];
    a[0] = d[j] - x[j] * a[0];
  }
  return true;
}

// A piece coefficient as a float, kept to a sixteenth of float's range so that a Horner sum of
// them over x in [0, 1] can neither overflow nor meet inf − inf: values beyond float's range
// saturate instead of becoming NaN. (NaN cannot come from finite channels; it maps to 0.)
float coefficient(double a) {
  constexpr double kLimit = std::numeric_limits<float>::max() / 16.0;
  if (std::isnan(a)) return 0.0f;
  return static_cast<float>(std::clamp(a, -kLimit, kLimit));
}

// Compile time stays bounded for any input: a segment gets at most kMaxPiecesPerSegment
// pieces, and at most kMaxMissedPieces of them may be pieces where nothing short enough met
// the tolerance (θ changing by more than the bound within a rounding step of time). Past either,
// the rest of the segment is one best-effort piece, and fit_error() reports what it missed by.
constexpr int kMaxPiecesPerSegment = 1024;
constexpr int kMaxMissedPieces = 32;

// θ of an easing segment at x = t − t0 as Channel evaluates it: the key values exactly at the
// ends, Penner's equation between them.
double easing_value(const Segment& s, double x) {
  const auto& v = s.bezier.v;
  const double duration = v[3].x - v[0].x;
  x = std::clamp(x, 0.0, duration);
  if (x <= 0.0) return v[0].y;
  if (x >= duration) return v[3].y;
  return evaluate_easing(s.easing, x, v[0].y, v[3].y - v[0].y, duration).value;
}

// An easing leaving or reaching its key with a jump larger than this fraction of the fit
// tolerance gets a piece of one time step for the jump (and a wrapped channel with one is
// mapped, as one with a step is).
constexpr double kJumpOfTolerance = 0.1;

// Fits one channel's pieces (on its own time axis shifted by −shift) and appends them.
class PieceFitter {
 public:
  PieceFitter(PieceArrays& out, double tolerance) : out_(out), tol_(tolerance) {}

  double worst() const { return worst_; }

  // The piece before an open channel's keys: θ = value + slope·(t − key), running backwards
  // from the key (scale −1, x = key − t ≥ 0).
  void before(double value, double slope) {
    const float c[2] = {coefficient(value), coefficient(-slope)};
    out_.push(-kInf, c, 2);
  }
  // A piece from t0 on, θ = value + slope·(t − t0) (after the keys; a constant channel).
  void after(double t0, double value, double slope) {
    const float c[2] = {coefficient(value), coefficient(slope)};
    out_.push(t0, c, 2);
  }

  // The part of segment `s` whose frame time t(u) − shift lies in [ta, tb], as few pieces as
  // the tolerance allows: each piece is the longest (found by bisection on its end) that fits.
  void segment(const Segment& s, double shift, double ta, double tb) {
    if (!(tb > ta)) return;
    b_ = &s.bezier;
    segment_ = &s;
    shift_ = shift;
    kind_ = s.kind;
    if (s.kind == SegmentKind::constant) {
      const float c[1] = {coefficient(s.bezier.v[0].y)};
      out_.push(ta, c, 1);
      return;
    }
    if (s.kind == SegmentKind::constant_next) {
      held_next(ta, tb);
      return;
    }
    double ua = ta + shift <= s.t0() ? 0.0 : invert(ta + shift, 0.0, 1.0);
    double u_end = tb + shift >= s.t1() ? 1.0 : invert(tb + shift, 0.0, 1.0);
    if (s.kind != SegmentKind::easing) {
      pieces(ua, u_end, ta, tb);
      return;
    }
    // An easing may leave its first key or reach its second with a jump (Blender's elastic
    // keeps a 2^−10 residue of its swing; Channel gives the keys their values): such a jump
    // becomes a piece one time step long, the chord across it, as for held-next.
    const double jump = kJumpOfTolerance * tol_;
    if (ua == 0.0) {
      const double next = std::nextafter(ta, kInf);
      const double u_next = invert(next + shift, 0.0, 1.0);
      if (next < tb && std::abs(theta_of(u_next) - s.bezier.v[0].y) > jump) {
        chord(ta, next, s.bezier.v[0].y, theta_of(u_next));
        ua = u_next;
        ta = next;
      }
    }
    double last_from = tb, last_value = 0.0;
    if (u_end == 1.0) {
      const double previous = std::nextafter(tb, -kInf);
      const double u_previous = invert(previous + shift, ua, 1.0);
      if (previous > ta && std::abs(theta_of(u_previous) - s.bezier.v[3].y) > jump) {
        last_from = previous;
        last_value = theta_of(u_previous);
        u_end = u_previous;
      }
    }
    const double t_end = last_from;
    // Pieces end at the easing's kinks, so that no polynomial has to bend around one.
    for (const double k : easing_kinks(s.easing)) {
      const double tk = t_of(k) - shift;
      if (!(k > ua && k < u_end && tk > ta && tk < t_end)) continue;
      pieces(ua, k, ta, tk);
      ua = k;
      ta = tk;
    }
    pieces(ua, u_end, ta, t_end);
    if (last_from < tb) chord(last_from, tb, last_value, s.bezier.v[3].y);
  }

 private:
  // The u of an easing segment where its θ(u) is not smooth, ascending: the joint of an
  // in-out easing, the bounces of bounce.
  struct Kinks {
    std::array<double, 7> u{};
    int count = 0;
    void add(double x) { u[static_cast<std::size_t>(count++)] = x; }
    const double* begin() const { return u.data(); }
    const double* end() const { return u.data() + count; }
  };
  static Kinks easing_kinks(const Easing& e) {
    // Blender's bounce-out touches its end value at these fractions of the duration.
    constexpr double kBounce[] = {1.0 / 2.75, 2.0 / 2.75, 2.5 / 2.75};
    const bool bounce = e.function == EasingFunction::bounce;
    Kinks k;
    switch (e.side) {
      case EasingSide::out:
        if (bounce) {
          for (const double b : kBounce) k.add(b);
        }
        break;
      case EasingSide::in:
        // bounce-in(u) = 1 − bounce-out(1 − u)
        if (bounce) {
          for (int i = 2; i >= 0; --i) k.add(1.0 - kBounce[i]);
        }
        break;
      case EasingSide::in_out:
        // in(2u)/2, then 1 − in(2 − 2u)/2: bounce-in's kinks on both halves.
        if (bounce) {
          for (int i = 2; i >= 0; --i) k.add((1.0 - kBounce[i]) / 2.0);
        }
        k.add(0.5);
        if (bounce) {
          for (const double b : kBounce) k.add((1.0 + b) / 2.0);
        }
        break;
    }
    return k;
  }

  // Held-next over frame times [ta, tb]: V0.θ at the key exactly and V3.θ from the next
  // representable time on (Channel: θ = V0.θ for t ≤ t0). The key's own piece spans that one
  // step as the chord to V3.θ, so its left limit at its end (a mirrored repetition reads the
  // piece ending at a time) is V3.θ as well.
  void held_next(double ta, double tb) {
    const double v0 = b_->v[0].y, v3 = b_->v[3].y;
    const float after[1] = {coefficient(v3)};
    if (ta > b_->v[0].x - shift_) {
      out_.push(ta, after, 1);
      return;
    }
    const double next = std::nextafter(ta, kInf);
    if (!(next < tb)) {
      const float at[1] = {coefficient(v0)};
      out_.push(ta, at, 1);
      return;
    }
    chord(ta, next, v0, v3);
    out_.push(next, after, 1);
  }

  // The straight piece from va at ta to vb at tb (exactly va at ta).
  void chord(double ta, double tb, double va, double vb) {
    const double x_end = static_cast<double>(local_x(tb, ta, piece_scale(ta, tb)));
    const float c[2] = {coefficient(va), x_end > 0.0 ? coefficient((vb - va) / x_end) : 0.0f};
    out_.push(ta, c, 2);
  }

  // Pieces over [ua, u_end] (frame times [t_from, tb]) of the current segment.
  void pieces(double ua, double u_end, double t_from, double tb) {
    // Bounded work whatever the input (see kMaxPiecesPerSegment).
    int pieces = 0, missed = 0;
    while (t_from < tb) {
      Fit best = fit(ua, u_end, t_from, tb);
      double u_to = u_end, t_to = tb;
      if (best.error > tol_ && ++pieces < kMaxPiecesPerSegment && missed < kMaxMissedPieces) {
        // Bisect on the piece's end: `ok` fits, `bad` does not.
        double ok = ua, bad = u_end;
        Fit ok_fit{};
        bool have_ok = false;
        for (int i = 0; i < 40 && bad - ok > 2e-2 * (bad - ua); ++i) {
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
          ++missed;
          u_to = bad;
          best = fit(ua, bad, t_from, std::clamp(t_of(bad) - shift_, t_from, tb));
        }
        t_to = std::clamp(t_of(u_to) - shift_, t_from, tb);
        if (!(t_to > t_from)) {
          // Below time resolution (a vertical tangent at the piece's start): the piece spans
          // the next few representable times, so the rest of the segment keeps its accuracy.
          t_to = t_from;
          for (int k = 0; k < 4 && t_to < tb; ++k) t_to = std::nextafter(t_to, tb);
          u_to = std::max(invert(t_to + shift_, ua, u_end), ua);
          best = fit(ua, u_to, t_from, t_to);
        }
      }
      out_.push(t_from, best.c, kCoefs);
      worst_ = std::max(worst_, best.error);
      ua = u_to;
      t_from = t_to;
    }
  }

  // t(u): linear but for parametric segments.
  double t_of(double u) const {
    const auto& v = b_->v;
    if (kind_ != SegmentKind::bezier) return v[0].x + u * (v[3].x - v[0].x);
    return bezier_coordinate(v[0].x, v[1].x, v[2].x, v[3].x, u);
  }
  // θ(u), with the ends exactly V0.θ and V3.θ; an easing segment's at the time t(u) as
  // Channel evaluates it.
  double theta_of(double u) const {
    const auto& v = b_->v;
    if (u == 0.0) return v[0].y;
    if (u == 1.0) return v[3].y;
    if (kind_ == SegmentKind::easing) return easing_value(*segment_, t_of(u) - v[0].x);
    if (kind_ == SegmentKind::slerp) return slerp_value(u);
    return bezier_coordinate(v[0].y, v[1].y, v[2].y, v[3].y, u);
  }
  // θ of a slerp segment at u as Channel evaluates it (u = (t − t0)/(t1 − t0)).
  double slerp_value(double u) const {
    const auto& v = b_->v;
    const double t = t_of(u);
    double s = std::clamp((t - v[0].x) / (v[3].x - v[0].x), 0.0, 1.0);
    if (t <= v[0].x) s = 0.0;
    if (t >= v[3].x) s = 1.0;
    return detail::slerp_component(v[0].y, v[3].y, segment_->arc, s).value;
  }
  // The u in [lo, hi] with t(u) = t (as Channel does it: for the segments with t linear in u,
  // u = (t − t0)/(t1 − t0)).
  double invert(double t, double lo, double hi) const {
    if (kind_ != SegmentKind::bezier) {
      const auto& v = b_->v;
      return std::clamp((t - v[0].x) / (v[3].x - v[0].x), lo, hi);
    }
    return solve_time(*b_, t, lo, hi);
  }

  struct Fit {
    float c[kCoefs];
    float scale;
    double error;
  };

  // The largest difference between the float piece and θ on a dense grid of u.
  double error(const Fit& f, double ua, double ub, double ta) const {
    const int grid = exact() ? 16 : 64;
    double e = 0.0;
    for (int j = 0; j <= grid; ++j) {
      const double u = ua + (ub - ua) * j / grid;
      const float x = local_x(t_of(u) - shift_, ta, f.scale);
      const double d = std::abs(static_cast<double>(horner(f.c, kCoefs, x)) - theta_of(u));
      if (!(d <= e)) e = std::isnan(d) ? kInf : d;
    }
    return e;
  }

  // Straight and hermite segments are polynomials in t: their pieces are exact.
  bool exact() const { return kind_ == SegmentKind::linear || kind_ == SegmentKind::hermite; }

  // The piece over [ua, ub] (frame times [ta, tb]) and its error on the dense grid: exact
  // power coefficients for straight and hermite segments, otherwise the interpolant at the
  // Chebyshev extrema (t(u) inverted for parametric segments): they include both ends, so a
  // piece starting at a key starts at its value rounded once to float.
  Fit fit(double ua, double ub, double ta, double tb) const {
    const double h = tb - ta;
    Fit f{};
    f.scale = piece_scale(ta, tb);
    // The x the runtime computes at tb: the piece spans [0, x_end].
    const double x_end = static_cast<double>(local_x(tb, ta, f.scale));
    std::array<double, kCoefs> a{};
    bool ok = x_end > 0.0;
    if (ok && exact()) {
      // θ(u) in the power basis of u, then u = ua + (ub − ua)·x/x_end (a Taylor shift).
      const auto& v = b_->v;
      const double p0 = v[0].y, p1 = v[1].y, p2 = v[2].y, p3 = v[3].y;
      const std::array<double, 4> m =
          kind_ == SegmentKind::linear
              ? std::array<double, 4>{p0, p3 - p0, 0.0, 0.0}
              : std::array<double, 4>{p0, 3.0 * (p1 - p0), 3.0 * (p0 - 2.0 * p1 + p2),
                                      p3 - p0 + 3.0 * (p1 - p2)};
      const double k = (ub - ua) / x_end;
      // Derivatives of θ at ua divided by j!, times k^j.
      const double d0 = m[0] + ua * (m[1] + ua * (m[2] + ua * m[3]));
      const double d1 = m[1] + ua * (2.0 * m[2] + 3.0 * ua * m[3]);
      const double d2 = m[2] + 3.0 * ua * m[3];
      const double d3 = m[3];
      a = {ua == 0.0 ? p0 : d0, d1 * k, d2 * k * k, d3 * k * k * k, 0.0, 0.0};
    } else if (ok) {
      std::array<double, kCoefs> x{}, y{};
      // The extrema include both ends, so a piece that starts at a key starts at its value.
      for (int j = 0; j < kCoefs; ++j) {
        double u;
        if (j == 0 || j == kCoefs - 1) {
          u = j == 0 ? ua : ub;
          x[j] = j == 0 ? 0.0 : x_end;
        } else {
          const double xn = 0.5 * (1.0 - std::cos(j * std::numbers::pi / (kCoefs - 1)));
          u = invert(ta + h * xn + shift_, ua, ub);
          x[j] = (t_of(u) - shift_ - ta) / h * x_end;
        }
        y[j] = theta_of(u);
      }
      ok = interpolate<kCoefs>(x, y, a);
      a[0] = y[0];  // the value at the piece's start exactly, whatever the solve rounded
    }
    if (ok) {
      for (int k = 0; k < kCoefs; ++k) f.c[k] = coefficient(a[k]);
      f.error = error(f, ua, ub, ta);
    }
    if (!ok || !std::isfinite(f.error)) {
      // Nodes not distinct, or coefficients beyond float range over a vanishing span: the
      // chord instead.
      const double v0 = theta_of(ua), v1 = theta_of(ub);
      std::fill(f.c, f.c + kCoefs, 0.0f);
      f.c[0] = coefficient(v0);
      f.c[1] = x_end > 0.0 ? coefficient((v1 - v0) / x_end) : 0.0f;
      f.error = error(f, ua, ub, ta);
    }
    return f;
  }

  PieceArrays& out_;
  double tol_;
  double worst_ = 0.0;
  const CubicBezier* b_ = nullptr;
  const Segment* segment_ = nullptr;
  SegmentKind kind_ = SegmentKind::bezier;
  double shift_ = 0.0;
};

// The range of the values a channel passes through at its segment ends (its keys, roughly):
// the scale of the accuracy bound; and the largest magnitude, the scale of float rounding.
struct ValueScale {
  double range = 0.0, magnitude = 0.0;
};
ValueScale value_scale(const Channel& ch) {
  const auto segs = ch.segments();
  if (segs.empty()) return {0.0, std::abs(ch.value(ch.start()))};
  double lo = segs.front().bezier.v[0].y, hi = lo, mag = 0.0;
  for (const Segment& s : segs) {
    for (const glm::dvec2& v : s.bezier.v) mag = std::max(mag, std::abs(v.y));
    lo = std::min({lo, s.bezier.v[0].y, s.bezier.v[3].y});
    hi = std::max({hi, s.bezier.v[0].y, s.bezier.v[3].y});
  }
  return {hi - lo, mag};
}

// Whether θ jumps somewhere in a wrapped channel's period: a step or held-next segment, a
// dual-valued key (a segment ending at another value than the next one starts, the seam
// between the last segment and the first included), or an easing leaving or reaching a key
// with a jump larger than `easing_jump`.
bool jumps(const Channel& ch, double easing_jump) {
  const auto segs = ch.segments();
  for (std::size_t i = 0; i < segs.size(); ++i) {
    const Segment& s = segs[i];
    if (s.kind == SegmentKind::constant || s.kind == SegmentKind::constant_next) return true;
    if (s.bezier.v[3].y != segs[(i + 1) % segs.size()].bezier.v[0].y) return true;
    if (s.kind == SegmentKind::easing) {
      const double d = s.t1() - s.t0();
      if (std::abs(easing_value(s, std::nextafter(0.0, d)) - s.bezier.v[0].y) > easing_jump ||
          std::abs(easing_value(s, std::nextafter(d, 0.0)) - s.bezier.v[3].y) > easing_jump) {
        return true;
      }
    }
  }
  return false;
}

// The slope of an open channel's linear extrapolation before its first key or after its last
// (0 for any other end), as Channel extrapolates: evaluated a step away from the key that is
// never below the time resolution there.
double extrapolation_slope(const Channel& ch, bool before) {
  if (ch.wraps() || (before ? ch.pre() : ch.post()) != Extrapolation::linear) return 0.0;
  const double key = before ? ch.start() : ch.end();
  const double step = std::max(1.0, std::abs(key) * 0x1p-20);
  const double slope = ch.evaluate(before ? key - step : key + step).slope;
  return std::isfinite(slope) ? slope : 0.0;
}

// Pieces of an open channel on its own time axis: [before, segments…, after]. The ends are
// Channel's hold/linear extrapolation (for a repeating end: the value at the key, which only
// the exact end time reaches).
void fit_open(const Channel& ch, PieceFitter& fit) {
  const auto segs = ch.segments();
  const double end = ch.end();
  const double pre_slope = extrapolation_slope(ch, true);
  fit.before(segs.front().bezier.v[0].y, pre_slope);
  for (const Segment& s : segs) fit.segment(s, 0.0, s.t0(), s.t1());
  const double post_slope = extrapolation_slope(ch, false);
  // Starting exactly where the last segment ends, so its normalisation matches.
  fit.after(segs.back().t1(), ch.value(end), post_slope);
}

// Pieces of a wrapped channel laid out on [0, L): the copy of the segments shifted by (k0 + 1)L
// covers [0, s), the copy shifted by k0·L covers [s, L), s = start − k0·L — the first copy cut
// at exactly the time the second starts, so every piece ends where the next begins.
void fit_wrapped(const Channel& ch, PieceFitter& fit) {
  const double L = ch.period();
  const double k0 = std::floor(ch.start() / L);
  const auto segs = ch.segments();
  const double seam = std::max(segs.front().t0() - k0 * L, 0.0);
  for (const Segment& s : segs) {
    const double shift = (k0 + 1.0) * L;
    fit.segment(s, shift, std::max(s.t0() - shift, 0.0), std::min(s.t1() - shift, seam));
  }
  for (const Segment& s : segs) {
    const double shift = k0 * L;
    fit.segment(s, shift, std::max(s.t0() - shift, seam), std::min(s.t1() - shift, L));
  }
}

// ---- The hot loops, compiled per instruction set ----------------------------------------------

// What the hot loops read: the cursor's arrays and the block.
struct Block {
  const double* lo;
  const double* hi;
  const float* scale;
  const float* c;      // coefficient k of channel i at c[k * stride + i]
  std::size_t stride;
  std::uint32_t begin, end;
};

// Per channel of the block, at its own time u[i − begin] (PerChannel) or one shared u[0]:
// flags bit 0 when the cursor's piece does not hold u (refill it first), bit 1 when it will not
// hold u + step, the predicted time of the next frame (prefetch the piece after it). Returns
// the union of the flags, so a block where nothing happens costs no scalar pass.
template <bool kPerChannel>
[[gnu::always_inline]] inline unsigned check_body(const Block& b, const double* u, double step,
                                                  std::uint8_t* __restrict flags) {
  const double* __restrict lo = b.lo + b.begin;
  const double* __restrict hi = b.hi + b.begin;
  const std::uint32_t n = b.end - b.begin;
  for (std::uint32_t j = 0; j < n; ++j) {
    const double t = kPerChannel ? u[j] : u[0];
    const double h = hi[j];
    const bool miss = (t < lo[j]) | (t >= h);
    const bool leave = t + step >= h;
    flags[j] = static_cast<std::uint8_t>(miss | (leave << 1));
  }
  // The union, a word at a time (the reduction inside the loop above would stop it from
  // vectorising); flags is padded to whole words with zeros.
  std::uint64_t any = 0;
  for (std::uint32_t j = 0; j < n; j += 8) {
    std::uint64_t w;
    std::memcpy(&w, flags + j, 8);
    any |= w;
  }
  any |= any >> 32;
  any |= any >> 16;
  any |= any >> 8;
  return static_cast<unsigned>(any & 3u);
}

// For a block of mapped channels: times[j] = t, and outside[j] set where t is not inside the
// channel's keyed range [in_lo[j], in_hi[j]] (those replay the map). Returns whether any is.
[[gnu::always_inline]] inline bool outside_body(const double* __restrict in_lo,
                                                const double* __restrict in_hi, std::uint32_t n,
                                                double t, double* __restrict times,
                                                std::uint8_t* __restrict outside) {
  for (std::uint32_t j = 0; j < n; ++j) {
    times[j] = t;
    outside[j] = static_cast<std::uint8_t>((t < in_lo[j]) | (t > in_hi[j]));
  }
  std::memset(outside + n, 0, 8);
  std::uint64_t any = 0;
  for (std::uint32_t j = 0; j < n; j += 8) {
    std::uint64_t w;
    std::memcpy(&w, outside + j, 8);
    any |= w;
  }
  return any != 0;
}

// Horner in every channel of the block at its own time u[i] (PerChannel) or one shared u[0],
// into out[i − begin]. Branch-free, so the compiler vectorises it across channels.
template <bool kFma, bool kPerChannel>
[[gnu::always_inline]] inline void evaluate_body(const Block& b, const double* u, float* out) {
  const std::size_t s = b.stride;
  const float* c = b.c;
  for (std::uint32_t i = b.begin; i < b.end; ++i) {
    const double t = kPerChannel ? u[i - b.begin] : u[0];
    // Both ends loaded unconditionally, so the choice is a blend, not a branch.
    const double lo = b.lo[i], hi = b.hi[i];
    const float scale = b.scale[i];
    const double origin = scale > 0.0f ? lo : hi;
    // Clamped after narrowing (x ≥ 0 up to rounding): clamping the double as well as
    // blending defeats GCC's if-conversion, and the loop would not vectorise.
    float x = static_cast<float>(t - origin) * scale;
    x = x < kClampf ? x : kClampf;
    float v = c[(kCoefs - 1) * s + i];
    for (int k = kCoefs - 2; k >= 0; --k) {
      if constexpr (kFma) v = __builtin_fmaf(v, x, c[k * s + i]);
      else v = v * x + c[k * s + i];
    }
    // x ≥ 0 and finite coefficients: an overflow is ±inf, never NaN; it saturates.
    v = v < kMaxf ? v : kMaxf;
    v = v > -kMaxf ? v : -kMaxf;
    out[i - b.begin] = v;
  }
}

unsigned check_portable(const Block& b, const double* u, double step, std::uint8_t* f) {
  return check_body<false>(b, u, step, f);
}
unsigned check_each_portable(const Block& b, const double* u, double step, std::uint8_t* f) {
  return check_body<true>(b, u, step, f);
}
bool outside_portable(const double* lo, const double* hi, std::uint32_t n, double t,
                      double* times, std::uint8_t* outside) {
  return outside_body(lo, hi, n, t, times, outside);
}
void evaluate_portable(const Block& b, const double* u, float* out) {
  evaluate_body<false, false>(b, u, out);
}
void evaluate_each_portable(const Block& b, const double* u, float* out) {
  evaluate_body<false, true>(b, u, out);
}

#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#define ANIMCURVE_SAMPLER_AVX2 1
#define ANIMCURVE_AVX2 [[gnu::target("avx2,fma")]]
ANIMCURVE_AVX2 unsigned check_avx2(const Block& b, const double* u, double step, std::uint8_t* f) {
  return check_body<false>(b, u, step, f);
}
ANIMCURVE_AVX2 unsigned check_each_avx2(const Block& b, const double* u, double step,
                                        std::uint8_t* f) {
  return check_body<true>(b, u, step, f);
}
ANIMCURVE_AVX2 bool outside_avx2(const double* lo, const double* hi, std::uint32_t n, double t,
                                 double* times, std::uint8_t* outside) {
  return outside_body(lo, hi, n, t, times, outside);
}
ANIMCURVE_AVX2 void evaluate_avx2(const Block& b, const double* u, float* out) {
  evaluate_body<true, false>(b, u, out);
}
ANIMCURVE_AVX2 void evaluate_each_avx2(const Block& b, const double* u, float* out) {
  evaluate_body<true, true>(b, u, out);
}
#endif

struct Kernels {
  unsigned (*check)(const Block&, const double*, double, std::uint8_t*);
  unsigned (*check_each)(const Block&, const double*, double, std::uint8_t*);
  void (*evaluate)(const Block&, const double*, float*);
  void (*evaluate_each)(const Block&, const double*, float*);
  bool (*outside)(const double*, const double*, std::uint32_t, double, double*, std::uint8_t*);
};

const Kernels& kernels(bool avx2) {
  static const Kernels portable{check_portable, check_each_portable, evaluate_portable,
                                evaluate_each_portable, outside_portable};
#ifdef ANIMCURVE_SAMPLER_AVX2
  static const Kernels vector{check_avx2, check_each_avx2, evaluate_avx2, evaluate_each_avx2,
                              outside_avx2};
  if (avx2) return vector;
#endif
  (void)avx2;
  return portable;
}

// out[index[j]] = values[j]: the block back into the caller's channel order.
void scatter(const float* __restrict values, const std::uint32_t* __restrict index,
             std::uint32_t n, float* __restrict out) {
  for (std::uint32_t j = 0; j < n; ++j) out[index[j]] = values[j];
}

// Calls fn(j) for every j < n whose flags[j] has `bit` set, eight flags at a time; flags is
// padded to whole words with zeros.
template <class Fn>
void for_each_flagged(const std::uint8_t* flags, std::uint32_t n, unsigned bit, Fn fn) {
  const std::uint64_t ones = 0x0101010101010101ull * bit;
  for (std::uint32_t base = 0; base < n; base += 8) {
    std::uint64_t w;
    std::memcpy(&w, flags + base, 8);
    w &= ones;
    while (w != 0) {
      fn(base + static_cast<std::uint32_t>(__builtin_ctzll(w)) / 8);
      w &= w - 1;
    }
  }
}

bool use_avx2() {
#ifdef ANIMCURVE_SAMPLER_AVX2
  const char* force = std::getenv("ANIMCURVE_SAMPLER_PORTABLE");
  if (force != nullptr && *force != '\0' && *force != '0') return false;
  __builtin_cpu_init();
  return __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
#else
  return false;
#endif
}

}  // namespace

SamplerRangeError::SamplerRangeError(std::vector<SamplerRefusal> refused)
    : std::domain_error([&] {
        std::string m = "the float runtime Sampler cannot represent " +
                        std::to_string(refused.size()) +
                        (refused.size() == 1 ? " channel" : " channels") + " (the exact path "
                        "evaluates them): ";
        for (std::size_t k = 0; k < refused.size(); ++k) {
          if (k) m += "; ";
          m += "channel " + std::to_string(refused[k].index) + " '" + refused[k].name + "': " +
               refused[k].reason;
        }
        return m;
      }()),
      refused_(std::move(refused)) {}

std::string Sampler::range_problem(const Channel& ch) {
  const auto segs = ch.segments();
  double magnitude = segs.empty() ? std::abs(ch.value(ch.start())) : 0.0;
  double at = ch.start();
  for (const Segment& s : segs) {
    for (const glm::dvec2& v : s.bezier.v) {
      if (!(std::abs(v.y) <= magnitude)) {
        magnitude = std::abs(v.y);
        at = v.x;
      }
    }
  }
  if (!(magnitude <= kMaxValue)) {
    return "its control values reach " + format_number(magnitude) + " (near t = " +
           format_number(at) + "), beyond the float runtime's |θ| ≤ " +
           format_number(kMaxValue);
  }
  for (const Segment& s : segs) {
    const double d = s.t1() - s.t0();
    if (!(d >= kMinSpacing && d <= kMaxSpacing)) {
      return "keys " + format_number(d) + " s apart at t = " + format_number(s.t0()) +
             ": the float runtime resolves segments from " + format_number(kMinSpacing) +
             " s to " + format_number(kMaxSpacing) + " s long";
    }
  }
  if (ch.wraps() && !(ch.period() <= kMaxSpacing)) {
    return "its period " + format_number(ch.period()) + " s is longer than the float "
           "runtime's " + format_number(kMaxSpacing) + " s";
  }
  for (const bool before : {true, false}) {
    const double slope = extrapolation_slope(ch, before);
    if (!(std::abs(slope) <= kMaxSlope)) {
      return std::string("its linear extrapolation ") +
             (before ? "before the first key" : "after the last key") + " has slope " +
             format_number(slope) + " per second, beyond the float runtime's |dθ/dt| ≤ " +
             format_number(kMaxSlope);
    }
  }
  return {};
}

std::vector<SamplerRefusal> Sampler::refusals(std::span<const Channel> channels) {
  std::vector<SamplerRefusal> out;
  for (std::size_t i = 0; i < channels.size(); ++i) {
    std::string reason = range_problem(channels[i]);
    if (!reason.empty()) out.push_back({i, channels[i].name(), std::move(reason)});
  }
  return out;
}

Sampler::Sampler(std::span<const Channel> channels, std::span<const Track> tracks) {
  if (std::vector<SamplerRefusal> refused = refusals(channels); !refused.empty()) {
    throw SamplerRangeError(std::move(refused));
  }
  for (const Track& track : tracks) {
    const std::size_t count = component_count(track.type);
    if (track.first >= channels.size() || count > channels.size() - track.first) {
      throw std::invalid_argument("the Sampler's track '" + track.name + "' needs channels " +
                                  std::to_string(track.first) + " to " +
                                  std::to_string(track.first + count - 1) + " of " +
                                  std::to_string(channels.size()));
    }
    if (track.type != ValueType::quat) continue;
    if (quat_first_.empty()) quat_first_.assign(channels.size(), -1);
    for (std::size_t c = 0; c < count; ++c) {
      if (quat_first_[track.first + c] >= 0) {
        throw std::invalid_argument("the Sampler's channel " + std::to_string(track.first + c) +
                                    " is in two quaternion tracks");
      }
      quat_first_[track.first + c] = static_cast<std::int64_t>(track.first);
    }
    quats_.push_back(static_cast<std::uint32_t>(track.first));
  }
  static std::atomic<std::uint64_t> serial{0};
  id_ = ++serial;
  avx2_ = use_avx2();
  const std::size_t n = channels.size();
  // Per channel (caller's order): its fit tolerance, and its group.
  std::vector<double> tolerances(n);
  std::vector<Group::Kind> kinds(n);
  for (std::size_t i = 0; i < n; ++i) {
    const Channel& ch = channels[i];
    const ValueScale vs = value_scale(ch);
    // The tolerance, but never below what a float can hold of the channel's values (a flat
    // channel at 851728.17 is 0.03 off in any float): beyond that splitting gains nothing.
    tolerances[i] = std::max(kFitTolerance * (1.0 + vs.range), 0x1p-22 * vs.magnitude);
    if (ch.segments().empty()) {
      kinds[i] = Group::Kind::direct;
    } else if (ch.wraps()) {
      kinds[i] = jumps(ch, kJumpOfTolerance * tolerances[i]) ? Group::Kind::mapped
                                                             : Group::Kind::wrapped;
    } else {
      kinds[i] = repeats(ch.pre()) || repeats(ch.post()) ? Group::Kind::mapped
                                                         : Group::Kind::direct;
    }
  }
  // Group keys: 0 direct, 1 wrapped (then by period), 2 mapped; stable within a group.
  std::vector<std::uint32_t> order(n);
  for (std::size_t i = 0; i < n; ++i) order[i] = static_cast<std::uint32_t>(i);
  std::stable_sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) {
    const Group::Kind ka = kinds[a], kb = kinds[b];
    if (ka != kb) return ka < kb;
    return ka == Group::Kind::wrapped && channels[a].period() < channels[b].period();
  });

  output_ = order;
  internal_.assign(n, 0);
  first_.reserve(n + 1);
  PieceArrays arrays;
  for (std::uint32_t i = 0; i < n; ++i) {
    const Channel& ch = channels[order[i]];
    internal_[order[i]] = i;
    const Group::Kind kind = kinds[order[i]];
    const double period = kind == Group::Kind::wrapped ? ch.period() : 0.0;
    if (groups_.empty() || groups_.back().kind != kind || groups_.back().period != period) {
      groups_.push_back({kind, period, i, i});
    }
    groups_.back().end = i + 1;

    first_.push_back(static_cast<std::uint32_t>(start_.size()));
    coef_first_.push_back(static_cast<std::uint32_t>(coef_.size()));
    const ValueScale vs = value_scale(ch);
    PieceFitter fit(arrays, tolerances[order[i]]);
    double end = kInf;
    if (ch.segments().empty()) {
      // One key: held, or a line on either side (a key-form key's tangents).
      const double key = ch.start(), value = ch.value(key);
      const double pre = extrapolation_slope(ch, true);
      const double post = extrapolation_slope(ch, false);
      fit.before(value, pre);
      if (pre != 0.0 || post != 0.0) fit.after(key, value, post);
    } else if (kind == Group::Kind::wrapped) {
      fit_wrapped(ch, fit);
      end = ch.period();
    } else if (ch.wraps()) {
      for (const Segment& s : ch.segments()) fit.segment(s, 0.0, s.t0(), s.t1());
      end = ch.segments().back().t1();
    } else {
      fit_open(ch, fit);
    }
    arrays.finish(end, start_, coef_, coef_count_);
    fit_error_ = std::max(fit_error_, std::max(0.0, fit.worst() - 0x1p-22 * vs.magnitude) /
                                          (1.0 + vs.range));
    if (kind == Group::Kind::mapped) {
      // Wrapped: t < end.
      inside_lo_.push_back(ch.start());
      inside_hi_.push_back(ch.wraps() ? std::nextafter(ch.end(), -kInf) : ch.end());
      cycles_.push_back({ch.end(),
                         ch.value(ch.end()) - ch.value(ch.start()),
                         ch.wraps() ? ch.period() : 0.0, ch.wraps() ? 1.0 / ch.period() : 0.0,
                         ch.pre(), ch.post()});
    }
  }
  first_.push_back(static_cast<std::uint32_t>(start_.size()));
  coef_first_.push_back(static_cast<std::uint32_t>(coef_.size()));
  for (auto* v : {&first_, &coef_first_, &output_, &internal_}) v->shrink_to_fit();
  start_.shrink_to_fit();
  coef_.shrink_to_fit();
  coef_count_.shrink_to_fit();
}

std::size_t Sampler::channel_count() const { return output_.size(); }

std::size_t Sampler::segment_count() const {
  return start_.size() - channel_count();  // less each channel's end
}

std::size_t Sampler::memory_bytes() const {
  return sizeof(*this) + start_.size() * sizeof(double) + coef_.size() * sizeof(float) +
         coef_count_.size() * sizeof(std::uint8_t) +
         (first_.size() + coef_first_.size() + output_.size() + internal_.size()) *
             sizeof(std::uint32_t) +
         groups_.size() * sizeof(Group) + cycles_.size() * sizeof(Cycle) +
         (inside_lo_.size() + inside_hi_.size()) * sizeof(double);
}

std::size_t Sampler::hot_bytes_per_frame() const {
  // lo, hi, scale, kDegree + 1 coefficients; the output index; the float written.
  return channel_count() * (2 * sizeof(double) + sizeof(float) + kCoefs * sizeof(float) +
                            sizeof(std::uint32_t) + sizeof(float));
}

SamplerCursor Sampler::make_cursor() const {
  SamplerCursor c;
  prepare(c);
  return c;
}

void Sampler::prepare(SamplerCursor& cursor) const {
  const std::size_t n = channel_count();
  if (cursor.owner_ == id_ && cursor.count_ == n) return;
  cursor.owner_ = id_;
  cursor.count_ = n;
  cursor.last_t_ = 0.0;
  cursor.step_ = 0.0;
  // An empty range: the first sample of each channel refills it.
  cursor.lo_.assign(n, 0.0);
  cursor.hi_.assign(n, 0.0);
  cursor.scale_.assign(n, 1.0f);
  cursor.c_.assign(n * kCoefs, 0.0f);
  cursor.piece_.resize(n);
  for (std::size_t i = 0; i < n; ++i) cursor.piece_[i] = first_[i];
  cursor.norm_.assign(quat_first_.empty() ? 0 : n, 0.0f);
}

namespace {

// A quaternion's four floats scaled to unit length (in double); all zero stays zero.
void normalise_quaternion(float* q) {
  const double x = q[0], y = q[1], z = q[2], w = q[3];
  const double n2 = x * x + y * y + z * z + w * w;  // floats: the squares cannot overflow
  if (!(n2 > 0.0) || !std::isfinite(n2)) return;
  const double inv = 1.0 / std::sqrt(n2);
  for (int c = 0; c < 4; ++c) q[c] = static_cast<float>(static_cast<double>(q[c]) * inv);
}

}  // namespace

void Sampler::normalise_all(float* out) const {
  for (const std::uint32_t f : quats_) normalise_quaternion(out + f);
}

void Sampler::normalise_subset(std::span<const std::uint32_t> subset, std::span<float> out,
                               SamplerCursor& cursor) const {
  const std::size_t n = std::min(subset.size(), out.size());
  const std::size_t count = channel_count();
  // First every requested quaternion component's normalised value (per channel, from the
  // raw samples; a channel requested twice has the same raw sample twice), then the writes.
  bool any = false;
  for (std::size_t j = 0; j < n; ++j) {
    const std::uint32_t ch = subset[j];
    if (ch >= count || quat_first_[ch] < 0) continue;
    const auto first = static_cast<std::uint32_t>(quat_first_[ch]);
    const std::size_t c = ch - first;
    float q[4];
    bool complete = true;
    for (std::size_t m = 0; m < 4 && complete; ++m) {
      // Usually the components are requested together, x y z w: the neighbours first.
      std::size_t at = j + m - c;  // wraps around (then fails the bound) when j + m < c
      if (!(at < n && subset[at] == first + m)) {
        at = static_cast<std::size_t>(
            std::find(subset.begin(), subset.begin() + static_cast<std::ptrdiff_t>(n),
                      first + m) -
            subset.begin());
      }
      complete = at < n;
      if (complete) q[m] = out[at];
    }
    if (!complete) {
      cursor.norm_[ch] = kNaNf;
      continue;
    }
    normalise_quaternion(q);
    cursor.norm_[ch] = q[c];
    any = true;
  }
  if (!any) return;
  for (std::size_t j = 0; j < n; ++j) {
    const std::uint32_t ch = subset[j];
    if (ch >= count || quat_first_[ch] < 0 || std::isnan(cursor.norm_[ch])) continue;
    out[j] = cursor.norm_[ch];
  }
}

void Sampler::load(std::uint32_t p, std::uint32_t i, SamplerCursor& cursor) const {
  const std::uint32_t last = first_[i + 1] - 2;  // the entry after it is the channel's end
  cursor.piece_[i] = p;
  cursor.lo_[i] = start_[p];
  cursor.hi_[i] = p == last ? kInf : start_[p + 1];
  cursor.scale_[i] = piece_scale(start_[p], start_[p + 1]);
  const std::uint32_t m = coef_count_[i];
  const float* c = &coef_[coef_first_[i] + (p - first_[i]) * m];
  const std::size_t n = cursor.count_;
  for (std::uint32_t k = 0; k < static_cast<std::uint32_t>(kCoefs); ++k) {
    cursor.c_[k * n + i] = k < m ? c[k] : 0.0f;
  }
}

void Sampler::prefetch(std::uint32_t p, std::uint32_t i) const {
  __builtin_prefetch(&start_[p + 1]);
  const std::uint32_t m = coef_count_[i];
  const float* c = &coef_[coef_first_[i] + (p - first_[i]) * m];
  __builtin_prefetch(c);
  __builtin_prefetch(c + m - 1);
}

void Sampler::refill(double t, std::uint32_t i, SamplerCursor& cursor) const {
  load(find(t, i, cursor), i, cursor);
}

std::uint32_t Sampler::find(double t, std::uint32_t i, const SamplerCursor& cursor) const {
  // The largest piece of the channel whose start ≤ t (the first one holds everything before
  // the second one's start), trying the cursor's piece and the next two first.
  const std::uint32_t first = first_[i], last = first_[i + 1] - 2;
  std::uint32_t p = cursor.piece_[i];
  if (p - first > last - first) p = first;
  const double* start = start_.data();
  bool found = false;
  if (t >= start[p] || p == first) {
    for (int step = 0; step < 3 && !found; ++step) {
      if (p == last || t < start[p + 1]) found = true;
      else ++p;
    }
  }
  if (!found) {
    // Branch-free binary search (upper bound) over the channel's start times after the
    // first: a few contiguous cache lines.
    const double* base = start + first + 1;
    std::uint32_t len = last - first;  // ≥ 1: the fast path found single-piece channels
    while (len > 1) {
      const std::uint32_t half = len / 2;
      base = base[half] <= t ? base + half : base;
      len -= half;
    }
    p = static_cast<std::uint32_t>(base - start) + (base[0] <= t ? 1u : 0u) - 1u;
  }
  return p;
}

void Sampler::refill_block(double t, std::uint32_t begin, const std::uint8_t* flags,
                           std::uint32_t n, SamplerCursor& cursor) const {
  // Many channels at once (a jump, random access): in three passes, so that the cache misses
  // of different channels overlap instead of queueing behind each other — ask for every
  // channel's start times, then search them and ask for the pieces found, then copy those.
  int count = 0;
  for (std::uint32_t j = 0; j < n; j += 8) {
    std::uint64_t w;
    std::memcpy(&w, flags + j, 8);
    // The set bytes summed by one multiply (popcount is a library call in portable x86-64).
    count += static_cast<int>(((w & 0x0101010101010101ull) * 0x0101010101010101ull) >> 56);
  }
  if (count < 4) {  // forward playback: a channel or two per block
    for_each_flagged(flags, n, 1, [&](std::uint32_t j) { refill(t, begin + j, cursor); });
    return;
  }
  std::uint32_t found[kBlock];
  for_each_flagged(flags, n, 1, [&](std::uint32_t j) {
    const std::uint32_t i = begin + j;
    __builtin_prefetch(&start_[first_[i]]);
    __builtin_prefetch(&start_[first_[i + 1] - 1]);
  });
  for_each_flagged(flags, n, 1, [&](std::uint32_t j) {
    const std::uint32_t i = begin + j;
    found[j] = find(t, i, cursor);
    const float* c = &coef_[coef_first_[i] + (found[j] - first_[i]) * coef_count_[i]];
    __builtin_prefetch(c);
    __builtin_prefetch(c + coef_count_[i] - 1);
  });
  for_each_flagged(flags, n, 1, [&](std::uint32_t j) { load(found[j], begin + j, cursor); });
}

const Sampler::Group& Sampler::group_of(std::uint32_t i) const {
  // The first group ending after i (there are a handful).
  return *std::upper_bound(groups_.begin(), groups_.end(), i,
                           [](std::uint32_t x, const Group& g) { return x < g.end; });
}

// Channel::map_time, operation for operation, for a channel of the mapped group: the local
// time (its piece loaded into the cursor, with left limits for a mirrored repetition) and the
// value offset of a cycle-offset repetition.
double Sampler::map_one(double t, std::uint32_t i, SamplerCursor& cursor, double& offset) const {
  const Group& g = group_of(i);
  const Cycle& c = cycles_[i - g.begin];
  const double start = inside_lo_[i - g.begin];
  offset = 0.0;
  auto hold = [&](double local) {
    if (local < cursor.lo_[i] || local >= cursor.hi_[i]) refill(local, i, cursor);
    return local;
  };
  if (c.period > 0.0) {
    if (t >= start && t < c.end) return hold(t);  // keys stay exact
    double r = exact_fmod(t - start, c.period, c.inv_period);
    if (!std::isfinite(r)) r = 0.0;
    if (r < 0.0) r += c.period;
    if (!(r < c.period)) r = 0.0;
    return hold(std::min(start + r, c.end));
  }
  const bool before = t < start, after = t > c.end;
  const Extrapolation mode = before ? c.pre : c.post;
  if ((!before && !after) || !repeats(mode)) return hold(t);
  const double T = c.end - start;
  const double d = t - start;
  const double q = d / T;
  double k, r;
  if (!std::isfinite(q)) {
    k = std::copysign(std::numeric_limits<double>::max(), d);
    r = 0.0;
  } else {
    k = floor_exact(q);
    r = d - k * T;
    if (r < 0.0) r = 0.0;
    if (!(r < T)) {
      r = 0.0;
      k += 1.0;
    }
  }
  const double local = std::min(start + r, c.end);
  if (mode == Extrapolation::cycle_offset) {
    offset = c.offset == 0.0 ? 0.0 : k * c.offset;
    return hold(local);
  }
  if (mode == Extrapolation::oscillate && is_odd(k)) {
    const double mirrored = std::max(c.end - r, start);
    // Mirrored time runs backwards: at a joint it takes the left limit (the piece ending
    // there), which differs from the right one only for step curves.
    if (!(mirrored > cursor.lo_[i] && mirrored <= cursor.hi_[i])) {
      refill(mirrored, i, cursor);
      const std::uint32_t p = cursor.piece_[i];
      if (p > first_[i] + 1 && mirrored == start_[p]) load(p - 1, i, cursor);
    }
    return mirrored;
  }
  return hold(local);
}

void Sampler::sample_range(double t, double next, std::uint32_t begin, std::uint32_t end,
                           SamplerCursor& cursor, std::span<float> out) const {
  const Kernels& k = kernels(avx2_);
  const std::uint32_t* output = output_.data();
  float* o = out.data();
  Block b{cursor.lo_.data(), cursor.hi_.data(), cursor.scale_.data(), cursor.c_.data(),
          cursor.count_, 0, 0};
  alignas(64) float values[kBlock];
  alignas(64) double times[kBlock];
  alignas(64) std::uint8_t flags[kBlock + 8] = {};
  alignas(64) std::uint8_t outside[kBlock + 8] = {};
  double offsets[kBlock];
  const double step = next - t;
  for (const Group& g : groups_) {
    const std::uint32_t gb = std::max(begin, g.begin), ge = std::min(end, g.end);
    for (std::uint32_t bb = gb; bb < ge; bb += kBlock) {
      b.begin = bb;
      b.end = std::min(bb + kBlock, ge);
      const std::uint32_t n = b.end - b.begin;
      // Zero past the block's end, for the word-wise scans.
      std::memset(flags + n, 0, 8);
      if (g.kind == Group::Kind::mapped) {
        // Inside its keyed range a mapped channel's local time is t itself: the hot loop as
        // for a direct channel. Only the others replay the map (and load their piece).
        const bool any_outside =
            k.outside(inside_lo_.data() + (b.begin - g.begin),
                      inside_hi_.data() + (b.begin - g.begin), n, t, times, outside);
        bool any_offset = false;
        if (any_outside != 0) {
          for_each_flagged(outside, n, 1, [&](std::uint32_t j) {
            const std::uint32_t i = b.begin + j;
            times[j] = map_one(t, i, cursor, offsets[j]);
            any_offset |= offsets[j] != 0.0;
            predict(times[j], step, i, cursor);
          });
        }
        if (k.check_each(b, times, step, flags) != 0) {
          if (any_outside != 0) {
            for (std::uint32_t j = 0; j < n; ++j) flags[j] &= outside[j] ? 0 : 3;
          }
          refill_block(t, b.begin, flags, n, cursor);
          for_each_flagged(flags, n, 2, [&](std::uint32_t j) {
            predict(t, step, b.begin + j, cursor);
          });
        }
        k.evaluate_each(b, times, values);
        if (any_offset) {
          for_each_flagged(outside, n, 1, [&](std::uint32_t j) {
            if (offsets[j] != 0.0) {
              values[j] = saturate(static_cast<double>(values[j]) + offsets[j]);
            }
          });
        }
      } else {
        const double u = g.kind == Group::Kind::wrapped ? wrap_time(t, g.period) : t;
        if (k.check(b, &u, step, flags) != 0) {
          refill_block(u, b.begin, flags, n, cursor);
          for_each_flagged(flags, n, 2, [&](std::uint32_t j) {
            predict(u, step, b.begin + j, cursor);
          });
        }
        k.evaluate(b, &u, values);
      }
      scatter(values, output + b.begin, n, o);
    }
  }
}

void Sampler::predict(double local, double step, std::uint32_t i, SamplerCursor& cursor) const {
  // The next frame's local time runs forward, or backwards in a mirrored repetition; either
  // way the piece it enters is prefetched (a repetition boundary is a jump this cannot
  // predict, and costs one refill).
  if (!(step > 0.0)) return;
  const std::uint32_t p = cursor.piece_[i];
  if (local + step >= cursor.hi_[i]) {
    if (p + 2 < first_[i + 1]) prefetch(p + 1, i);
  } else if (local - step < cursor.lo_[i] && p > first_[i]) {
    prefetch(p - 1, i);
  }
}

// Remembers the time; returns the predicted time of the next frame (t itself unless playback
// runs forward at a steady step, so jumps and random access prefetch nothing).
double Sampler::advance(double t, SamplerCursor& cursor) const {
  const double step = t - cursor.last_t_;
  const bool steady = step > 0.0 && std::abs(step - cursor.step_) <= 1e-3 * step;
  cursor.step_ = step;
  cursor.last_t_ = t;
  return steady ? t + step : t;
}

void Sampler::sample(double t, SamplerCursor& cursor, std::span<float> out) const {
  if (out.size() != channel_count()) {
    std::fill(out.begin(), out.end(), kNaNf);
    return;
  }
  prepare(cursor);
  const double next = advance(t, cursor);
  sample_range(t, next, 0, static_cast<std::uint32_t>(channel_count()), cursor, out);
  normalise_all(out.data());
}

void Sampler::sample(double t, SamplerCursor& cursor, std::span<const std::uint32_t> subset,
                     std::span<float> out) const {
  prepare(cursor);
  const std::size_t n = std::min(subset.size(), out.size());
  const Kernels& k = kernels(avx2_);
  Block b{cursor.lo_.data(), cursor.hi_.data(), cursor.scale_.data(), cursor.c_.data(),
          cursor.count_, 0, 0};
  for (std::size_t j = 0; j < n; ++j) {
    if (subset[j] >= channel_count()) {
      out[j] = kNaNf;
      continue;
    }
    // The same operations as the full sample: the group's time map, then the hot loop's
    // arithmetic on a block of one.
    const std::uint32_t i = internal_[subset[j]];
    const Group& g = group_of(i);
    double u = t, offset = 0.0;
    if (g.kind == Group::Kind::mapped) {
      u = map_one(t, i, cursor, offset);
    } else {
      if (g.kind == Group::Kind::wrapped) u = wrap_time(t, g.period);
      if (u < b.lo[i] || u >= b.hi[i]) refill(u, i, cursor);
    }
    b.begin = i;
    b.end = i + 1;
    float v;
    k.evaluate(b, &u, &v);
    if (offset != 0.0) v = saturate(static_cast<double>(v) + offset);
    out[j] = v;
  }
  if (!quat_first_.empty()) normalise_subset(subset, out, cursor);
  for (std::size_t j = n; j < out.size(); ++j) out[j] = kNaNf;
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
    const double next = advance(times[f], cursor);
    sample_range(times[f], next, 0, static_cast<std::uint32_t>(n), cursor, out.subspan(f * n, n));
    normalise_all(out.data() + f * n);
  }
}

void Sampler::sample_parallel(double t, SamplerCursor& cursor, std::span<float> out) const {
  if (out.size() != channel_count()) {
    std::fill(out.begin(), out.end(), kNaNf);
    return;
  }
  prepare(cursor);
  const double next = advance(t, cursor);
  const auto n = static_cast<std::uint32_t>(channel_count());
  // Below a few thousand channels a frame is shorter than waking a second thread. A multiple
  // of the block, so every thread's blocks are whole.
  constexpr std::uint32_t kGrain = 32 * kBlock;
  tbb::parallel_for(
      tbb::blocked_range<std::uint32_t>(0, n, kGrain),
      [&](const tbb::blocked_range<std::uint32_t>& r) {
        sample_range(t, next, r.begin(), r.end(), cursor, out);
      },
      tbb::static_partitioner());
  normalise_all(out.data());
}

}  // namespace animcurve
