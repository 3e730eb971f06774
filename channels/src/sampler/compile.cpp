// Compiling channels into the Sampler's pieces (data.hpp), the refusals of what the float runtime
// cannot represent, and each channel's time map (its time slot, or mapped).
//
// Every segment becomes one or more pieces θ ≈ c0 + c1·x + … with x = float(t − t0) · scale, scale
// ≈ 1/(piece length), so 0 ≤ x ≤ 1 and the coefficients stay of the order of the values however
// short or long the piece. Constant, straight and hermite segments (t(u) linear) are exact
// polynomials in t of degree 0, 1 and 3; a held-next segment is its key's value for one time step,
// then the next value. A parametric Bézier segment (its t(u) inverted offline), an easing segment
// (t linear; pieces cut at the easing's kinks) and a slerp segment are interpolated by a polynomial
// of degree kDegree (7) at the kDegree + 1 Chebyshev extrema, which include the piece's ends, so a
// piece that starts at a key starts at float(θ) (and every piece keeps its value at its end, θ
// there rounded once, for the times that round to its end: kernels.hpp, pin_end); each is checked
// against the exact graph (t(u), θ(u)) on a dense grid of u, with the float arithmetic of the
// runtime (kernels.hpp's local_x, horner and pin_end); where one polynomial is over the tolerance
// the piece is cut at the longest length that fits (bisection on its end, in u: that concentrates
// pieces where t′(u) is small, near-vertical tangents). Every piece, exact ones included, is
// verified.
//
// Channels stay in the caller's order. Open channels with hold or linear ends take t itself: their
// ends are two extra pieces (before the first key, after the last). Wrapped channels are laid out
// on [0, period) and share t mod period with the others of their period (a time slot). Open
// channels repeating on a side (cycle, cycle-offset, oscillate) and wrapped channels with jumps are
// mapped: outside their keyed range runtime.cpp computes their time map per channel with
// time_map.hpp, as Channel does (data.hpp).
#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <limits>
#include <memory>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include <animcurve/channels/sampler.hpp>
#include <animcurve/engine/number.hpp>

#include "../slerp.hpp"
#include "data.hpp"
#include "kernels.hpp"
#include "time_map.hpp"

namespace animcurve {
namespace {

using detail::horner;
using detail::kCoefs;
using detail::local_x;
using detail::piece_scale;
// How a channel finds its local time (data.hpp).
enum class Kind : std::uint8_t { direct, wrapped, mapped };
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr float kNoEnd = std::numeric_limits<float>::quiet_NaN();

// One channel's pieces as the fitter makes them; finish() appends them to the Sampler's arrays with
// as many coefficients per piece as the channel's largest piece needs.
struct PieceArrays {
  std::vector<double> starts;
  std::vector<std::array<float, detail::kCoefs>> coefs;
  std::vector<float> ends;
  int count = 1;

  // `end`: the piece's value at its end, θ there rounded once (NaN for the pieces before and after
  // an open channel's keys, which have no end).
  void push(double t0, const float* c, int n, float end) {
    while (n > 1 && c[n - 1] == 0.0f) --n;  // trailing zeros (a hold piece keeps one)
    starts.push_back(t0);
    ends.push_back(end);
    auto& a = coefs.emplace_back();
    a.fill(0.0f);
    std::copy(c, c + n, a.begin());
    count = std::max(count, n);
  }
  // `end`: where the last piece's normalisation ends (+∞: it has none, scale 1); `cyclic`: a
  // wrapped channel, whose last piece ends where its first starts. The end values are stored only
  // when some piece's differs from the one piece_end (data.hpp) derives from the next piece.
  void finish(double end, bool cyclic, std::vector<double>& start, std::vector<float>& coef,
              std::vector<std::uint8_t>& coef_shape) {
    const std::size_t n = coefs.size();
    auto derived = [&](std::size_t p) {
      if (count == 1) return coefs[p][0];  // a step channel: its own value, up to a jump
      if (starts[p] == -std::numeric_limits<double>::infinity() || (p + 1 == n && !cyclic)) {
        return std::numeric_limits<float>::quiet_NaN();
      }
      return coefs[p + 1 == n ? 0 : p + 1][0];
    };
    // A step channel's pieces are constants: the pin gives what Horner gives, whatever the ends.
    bool store = false;
    for (std::size_t p = 0; p < n && !store && count > 1; ++p) {
      const float e = derived(p);
      store = std::bit_cast<std::uint32_t>(e) != std::bit_cast<std::uint32_t>(ends[p]) &&
              !(std::isnan(e) && std::isnan(ends[p]));
    }
    start.insert(start.end(), starts.begin(), starts.end());
    start.push_back(end);
    for (std::size_t p = 0; p < n; ++p) {
      coef.insert(coef.end(), coefs[p].begin(), coefs[p].begin() + count);
      if (store) coef.push_back(ends[p]);
    }
    coef_shape.push_back(static_cast<std::uint8_t>(count |
                                                   (store ? detail::SamplerData::kEndsStored : 0) |
                                                   (cyclic ? detail::SamplerData::kCyclic : 0)));
    starts.clear();
    coefs.clear();
    ends.clear();
    count = 1;
  }
};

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

// A piece coefficient as a float, kept to a sixteenth of float's range so that a Horner sum of them
// over x in [0, 1] can neither overflow nor meet inf − inf: values beyond float's range saturate
// instead of becoming NaN. (NaN cannot come from finite channels; it maps to 0.)
float coefficient(double a) {
  constexpr double kLimit = std::numeric_limits<float>::max() / 16.0;
  if (std::isnan(a)) return 0.0f;
  return static_cast<float>(std::clamp(a, -kLimit, kLimit));
}

// Compile time stays bounded for any input: a segment gets at most kMaxPiecesPerSegment pieces, and
// at most kMaxMissedPieces of them may be pieces where nothing short enough met the tolerance (θ
// changing by more than the bound within a rounding step of time). Past either, the rest of the
// segment is one best-effort piece, and fit_error() reports what it missed by.
constexpr int kMaxPiecesPerSegment = 1024;
constexpr int kMaxMissedPieces = 32;

// θ of an easing segment at x = t − t0 as Channel evaluates it: the key values exactly at the ends,
// Penner's equation between them.
double easing_value(const Segment& s, double x) {
  const auto& v = s.bezier.v;
  const double duration = v[3].x - v[0].x;
  x = std::clamp(x, 0.0, duration);
  if (x <= 0.0) return v[0].y;
  if (x >= duration) return v[3].y;
  return evaluate_easing(s.easing, x, v[0].y, v[3].y - v[0].y, duration).value;
}

// An easing leaving or reaching its key with a jump larger than this fraction of the fit tolerance
// gets a piece of one time step for the jump (and a wrapped channel with one is mapped, as one with
// a step is).
constexpr double kJumpOfTolerance = 0.1;

// Fits one channel's pieces (on its own time axis shifted by −shift) and appends them.
class PieceFitter {
 public:
  PieceFitter(PieceArrays& out, double tolerance) : out_(out), tol_(tolerance) {}

  double worst() const { return worst_; }

  // The piece before an open channel's keys: θ = value + slope·(t − key), running backwards from
  // the key (scale −1, x = key − t ≥ 0).
  void before(double value, double slope) {
    const float c[2] = {coefficient(value), coefficient(-slope)};
    out_.push(-kInf, c, 2, kNoEnd);
  }
  // A piece from t0 on, θ = value + slope·(t − t0) (after the keys; a constant channel).
  void after(double t0, double value, double slope) {
    const float c[2] = {coefficient(value), coefficient(slope)};
    out_.push(t0, c, 2, kNoEnd);
  }

  // The part of segment `s` whose frame time t(u) − shift lies in [ta, tb], as few pieces as the
  // tolerance allows: each piece is the longest (found by bisection on its end) that fits.
  void segment(const Segment& s, double shift, double ta, double tb) {
    if (!(tb > ta)) return;
    b_ = &s.bezier;
    segment_ = &s;
    shift_ = shift;
    kind_ = s.kind;
    if (s.kind == SegmentKind::constant) {
      const float c[1] = {coefficient(s.bezier.v[0].y)};
      out_.push(ta, c, 1, c[0]);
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
    // An easing may leave its first key or reach its second with a jump (Blender's elastic keeps a
    // 2^−10 residue of its swing; Channel gives the keys their values): such a jump becomes a piece
    // one time step long, the chord across it, as for held-next.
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
  // The u of an easing segment where its θ(u) is not smooth, ascending: the joint of an in-out
  // easing, the bounces of bounce.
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
  // representable time on (Channel: θ = V0.θ for t ≤ t0). The key's own piece spans that one step
  // as the chord to V3.θ, so its left limit at its end (a mirrored repetition reads the piece
  // ending at a time) is V3.θ as well.
  void held_next(double ta, double tb) {
    const double v0 = b_->v[0].y, v3 = b_->v[3].y;
    const float after[1] = {coefficient(v3)};
    if (ta > b_->v[0].x - shift_) {
      out_.push(ta, after, 1, after[0]);
      return;
    }
    const double next = std::nextafter(ta, kInf);
    if (!(next < tb)) {
      const float at[1] = {coefficient(v0)};
      out_.push(ta, at, 1, at[0]);
      return;
    }
    chord(ta, next, v0, v3);
    out_.push(next, after, 1, after[0]);
  }

  // The straight piece from va at ta to vb at tb (exactly va at ta).
  void chord(double ta, double tb, double va, double vb) {
    const double x_end = static_cast<double>(local_x(tb, ta, piece_scale(ta, tb)));
    const float c[2] = {coefficient(va), x_end > 0.0 ? coefficient((vb - va) / x_end) : 0.0f};
    out_.push(ta, c, 2, coefficient(vb));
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
          // Below time resolution (a vertical tangent at the piece's start): the piece spans the
          // next few representable times, so the rest of the segment keeps its accuracy.
          t_to = t_from;
          for (int k = 0; k < 4 && t_to < tb; ++k) t_to = std::nextafter(t_to, tb);
          u_to = std::max(invert(t_to + shift_, ua, u_end), ua);
          best = fit(ua, u_to, t_from, t_to);
        }
      }
      out_.push(t_from, best.c, kCoefs, best.end);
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
  // θ(u), with the ends exactly V0.θ and V3.θ; an easing segment's at the time t(u) as Channel
  // evaluates it.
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
  // The u in [lo, hi] with t(u) = t (as Channel does it: for the segments with t linear in u, u =
  // (t − t0)/(t1 − t0)).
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
    float end;  // the value at the piece's end (kernels.hpp, pin_end)
    double error;
  };

  // The largest difference between the float piece and θ on a dense grid of u: infinite where
  // its Horner sum overflows float, or, `as_sampled`, with the sum saturated to ±FLT_MAX as the
  // runtime gives it.
  double error(const Fit& f, double ua, double ub, double ta, bool as_sampled = false) const {
    const int grid = exact() ? 16 : 64;
    double e = 0.0;
    for (int j = 0; j <= grid; ++j) {
      const double u = ua + (ub - ua) * j / grid;
      const float x = local_x(t_of(u) - shift_, ta, f.scale);
      float v = detail::pin_end(horner(f.c, kCoefs, x), x, f.end);
      if (as_sampled) v = detail::saturate(v);
      const double d = std::abs(static_cast<double>(v) - theta_of(u));
      if (!(d <= e)) e = std::isnan(d) ? kInf : d;
    }
    return e;
  }

  // Straight and hermite segments are polynomials in t: their pieces are exact.
  bool exact() const { return kind_ == SegmentKind::linear || kind_ == SegmentKind::hermite; }

  // The piece over [ua, ub] (frame times [ta, tb]) and its error on the dense grid: exact power
  // coefficients for straight and hermite segments, otherwise the interpolant at the Chebyshev
  // extrema (t(u) inverted for parametric segments): they include both ends, so a piece starting at
  // a key starts at its value rounded once to float.
  Fit fit(double ua, double ub, double ta, double tb) const {
    const double h = tb - ta;
    Fit f{};
    f.scale = piece_scale(ta, tb);
    f.end = coefficient(theta_of(ub));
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
      a[0] = y[0];  // the value at the piece's start exactly, whatever the solve
                    // rounded
    }
    if (ok) {
      for (int k = 0; k < kCoefs; ++k) f.c[k] = coefficient(a[k]);
      f.error = error(f, ua, ub, ta);
    }
    if (!ok || !std::isfinite(f.error)) {
      // Nodes not distinct, or coefficients beyond float range over a vanishing span: the chord
      // instead.
      const double v0 = theta_of(ua), v1 = theta_of(ub);
      std::fill(f.c, f.c + kCoefs, 0.0f);
      f.c[0] = coefficient(v0);
      f.c[1] = x_end > 0.0 ? coefficient((v1 - v0) / x_end) : 0.0f;
      f.error = error(f, ua, ub, ta);
      // Even the chord overflows (coefficients saturated at float's limit): its error as
      // sampled, far beyond the tolerance but finite, for fit_error() to report.
      if (!std::isfinite(f.error)) f.error = error(f, ua, ub, ta, true);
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

// The range of the values a channel passes through at its segment ends (its keys, roughly): the
// scale of the accuracy bound; and the largest magnitude, the scale of float rounding.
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
// dual-valued key (a segment ending at another value than the next one starts, the seam between the
// last segment and the first included), or an easing leaving or reaching a key with a jump larger
// than `easing_jump`.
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

// The slope of an open channel's linear extrapolation before its first key or after its last (0 for
// any other end), as Channel extrapolates: evaluated a step away from the key that is never below
// the time resolution there.
double extrapolation_slope(const Channel& ch, bool before) {
  if (ch.wraps() || (before ? ch.pre() : ch.post()) != Extrapolation::linear) return 0.0;
  const double key = before ? ch.start() : ch.end();
  const double step = std::max(1.0, std::abs(key) * 0x1p-20);
  const double slope = ch.evaluate(before ? key - step : key + step).slope;
  return std::isfinite(slope) ? slope : 0.0;
}

// Pieces of an open channel on its own time axis: [before, segments…, after]. The ends are
// Channel's hold/linear extrapolation (for a repeating end: the value at the key, which only the
// exact end time reaches).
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
// covers [0, s), the copy shifted by k0·L covers [s, L), s = start − k0·L — the first copy cut at
// exactly the time the second starts, so every piece ends where the next begins.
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

}  // namespace

SamplerRangeError::SamplerRangeError(std::vector<SamplerRefusal> refused)
    : std::domain_error([&] {
        std::string m = "the float runtime Sampler cannot represent " +
                        std::to_string(refused.size()) +
                        (refused.size() == 1 ? " channel" : " channels") +
                        " (the exact path "
                        "evaluates them): ";
        for (std::size_t k = 0; k < refused.size(); ++k) {
          if (k) m += "; ";
          m += "channel " + std::to_string(refused[k].index) + " '" + refused[k].name +
               "': " + refused[k].reason;
        }
        return m;
      }()),
      refused_(std::move(refused)) {}

std::string SamplerBuilder::range_problem(const Channel& ch) {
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
    return "its control values reach " + format_number(magnitude) +
           " (near t = " + format_number(at) + "), beyond the float runtime's |θ| ≤ " +
           format_number(kMaxValue);
  }
  for (const Segment& s : segs) {
    const double d = s.t1() - s.t0();
    if (!(d >= kMinSpacing && d <= kMaxSpacing)) {
      return "keys " + format_number(d) + " s apart at t = " + format_number(s.t0()) +
             ": the float runtime resolves segments from " + format_number(kMinSpacing) + " s to " +
             format_number(kMaxSpacing) + " s long";
    }
  }
  if (ch.wraps() && !(ch.period() <= kMaxSpacing)) {
    return "its period " + format_number(ch.period()) +
           " s is longer than the float "
           "runtime's " +
           format_number(kMaxSpacing) + " s";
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

std::vector<SamplerRefusal> SamplerBuilder::refusals(std::span<const Channel> channels) {
  std::vector<SamplerRefusal> out;
  for (std::size_t i = 0; i < channels.size(); ++i) {
    std::string reason = range_problem(channels[i]);
    if (!reason.empty()) out.push_back({i, channels[i].name(), std::move(reason)});
  }
  return out;
}

Sampler SamplerBuilder::build(std::span<const Channel> channels, std::span<const Track> tracks,
                              const SamplerSettings& settings) {
  const double tolerance = settings.tolerance;
  if (!(tolerance >= SamplerSettings::kMinTolerance &&
        tolerance <= SamplerSettings::kMaxTolerance)) {
    throw std::invalid_argument("the Sampler's tolerance " + format_number(tolerance) +
                                " is outside [" + format_number(SamplerSettings::kMinTolerance) +
                                ", " + format_number(SamplerSettings::kMaxTolerance) +
                                "] (a relative accuracy bound)");
  }
  // Before anything is compiled: a kernel the CPU lacks is refused at once.
  const detail::Kernels& kernels = detail::select_kernels(settings.kernel);
  if (std::vector<SamplerRefusal> refused = refusals(channels); !refused.empty()) {
    throw SamplerRangeError(std::move(refused));
  }
  auto data = std::make_shared<detail::SamplerData>();
  detail::SamplerData& d = *data;
  for (const Track& track : tracks) {
    const std::size_t count = component_count(track.type);
    if (track.first >= channels.size() || count > channels.size() - track.first) {
      throw std::invalid_argument("the Sampler's track '" + track.name + "' needs channels " +
                                  std::to_string(track.first) + " to " +
                                  std::to_string(track.first + count - 1) + " of " +
                                  std::to_string(channels.size()));
    }
    if (track.type != ValueType::quat) continue;
    if (d.quat_first.empty()) d.quat_first.assign(channels.size(), -1);
    for (std::size_t c = 0; c < count; ++c) {
      if (d.quat_first[track.first + c] >= 0) {
        throw std::invalid_argument("the Sampler's channel " + std::to_string(track.first + c) +
                                    " is in two quaternion tracks");
      }
      d.quat_first[track.first + c] = static_cast<std::int64_t>(track.first);
    }
    d.quats.push_back(static_cast<std::uint32_t>(track.first));
  }
  d.id = detail::next_sampler_id();
  d.kernels = &kernels;
  d.tolerance = tolerance;
  const std::size_t n = channels.size();
  // Per channel (caller's order): its fit tolerance, and its kind (data.hpp).
  std::vector<double> tolerances(n);
  std::vector<Kind> kinds(n);
  for (std::size_t i = 0; i < n; ++i) {
    const Channel& ch = channels[i];
    const ValueScale vs = value_scale(ch);
    // The tolerance, but never below what a float can hold of the channel's values (a flat channel
    // at 851728.17 is 0.03 off in any float): beyond that splitting gains nothing.
    tolerances[i] = std::max(kFitShare * tolerance * (1.0 + vs.range), 0x1p-22 * vs.magnitude);
    if (ch.segments().empty()) {
      kinds[i] = Kind::direct;
    } else if (ch.wraps()) {
      kinds[i] = jumps(ch, kJumpOfTolerance * tolerances[i]) ? Kind::mapped : Kind::wrapped;
    } else {
      kinds[i] =
          detail::repeats(ch.pre()) || detail::repeats(ch.post()) ? Kind::mapped : Kind::direct;
    }
  }
  // The time slots: one per period of the wrapped channels, in the order met (beyond kMaxSlots
  // periods a wrapped channel maps its own time).
  d.slot.assign(n, 0);
  for (std::size_t i = 0; i < n; ++i) {
    if (kinds[i] != Kind::wrapped) continue;
    const double period = channels[i].period();
    std::size_t k = 0;
    while (k < d.slots.size() && d.slots[k].period != period) ++k;
    if (k == d.slots.size()) {
      if (k == detail::SamplerData::kMaxSlots) {
        kinds[i] = Kind::mapped;
        continue;
      }
      d.slots.push_back({period, 1.0 / period, std::ldexp(period, 26)});
    }
    d.slot[i] = static_cast<std::uint8_t>(k + 1);
  }
  d.blocks.resize((n + detail::kBlock - 1) / detail::kBlock);
  d.aux.assign(n, 0);

  d.first.reserve(n + 1);
  PieceArrays arrays;
  for (std::uint32_t i = 0; i < n; ++i) {
    const Channel& ch = channels[i];
    const Kind kind = kinds[i];
    detail::SamplerBlockInfo& block = d.blocks[i / detail::kBlock];
    const std::uint64_t bit = std::uint64_t{1} << (i % detail::kBlock);

    d.first.push_back(static_cast<std::uint32_t>(d.start.size()));
    d.coef_first.push_back(static_cast<std::uint32_t>(d.coef.size()));
    const ValueScale vs = value_scale(ch);
    PieceFitter fit(arrays, tolerances[i]);
    double end = kInf;
    if (ch.segments().empty()) {
      // One key: held, or a line on either side (a key-form key's tangents).
      const double key = ch.start(), value = ch.value(key);
      const double pre = extrapolation_slope(ch, true);
      const double post = extrapolation_slope(ch, false);
      fit.before(value, pre);
      if (pre != 0.0 || post != 0.0) fit.after(key, value, post);
    } else if (kind == Kind::wrapped) {
      fit_wrapped(ch, fit);
      end = ch.period();
      block.wrapped |= bit;
      d.aux[i] = static_cast<std::uint32_t>(d.wrapped_spans.size());
      d.wrapped_spans.push_back(
          {ch.start(), ch.end(), ch.period(), 1.0 / ch.period(), ch.pre(), ch.post()});
    } else if (ch.wraps()) {
      for (const Segment& s : ch.segments()) fit.segment(s, 0.0, s.t0(), s.t1());
      end = ch.segments().back().t1();
    } else {
      fit_open(ch, fit);
    }
    arrays.finish(end, ch.wraps(), d.start, d.coef, d.coef_shape);
    d.fit_error = std::max(d.fit_error,
                           std::max(0.0, fit.worst() - 0x1p-22 * vs.magnitude) / (1.0 + vs.range));
    if (kind == Kind::mapped) {
      block.mapped |= bit;
      const detail::TimeSpan span{ch.start(),
                                  ch.end(),
                                  ch.wraps() ? ch.period() : 0.0,
                                  ch.wraps() ? 1.0 / ch.period() : 0.0,
                                  ch.pre(),
                                  ch.post()};
      // Wrapped: [start, end); open: [start, end] on the sides that repeat.
      const bool wraps = ch.wraps();
      const double lo = wraps || detail::repeats(ch.pre()) ? ch.start() : -kInf;
      const double hi = wraps                        ? ch.end()
                        : detail::repeats(ch.post()) ? std::nextafter(ch.end(), kInf)
                                                     : kInf;
      d.aux[i] = static_cast<std::uint32_t>(d.cycles.size());
      d.cycles.push_back({span, ch.value(ch.end()) - ch.value(ch.start())});
      d.ranges.push_back({lo, hi});
    }
  }
  d.first.push_back(static_cast<std::uint32_t>(d.start.size()));
  d.coef_first.push_back(static_cast<std::uint32_t>(d.coef.size()));
  for (auto* v : {&d.first, &d.coef_first, &d.aux}) v->shrink_to_fit();
  d.start.shrink_to_fit();
  d.coef.shrink_to_fit();
  d.coef_shape.shrink_to_fit();
  detail::index_seek(d, detail::seek_intervals(d));
  return detail::SamplerAccess::make(std::move(data));
}

}  // namespace animcurve
