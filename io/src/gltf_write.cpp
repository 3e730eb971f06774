// Writing a scene as a glTF 2.0 animation (docs/interop.md, "Writing glTF").
//
// Each node property (translation, rotation, scale) has a source: a track, or scalar channels
// (translate_x|y|z, scale_x|y|z, the Euler angles rotate_x|y|z). A source whose keys glTF holds
// as they are is written exactly; every other one is baked into CUBICSPLINE keys: the joints of
// its channels inside [0, L] plus 0 and L, each a Hermite key with the exact one-sided
// derivatives, an interval split at its middle while the deviation measured on a grid inside
// it exceeds the tolerance. Key times are floats, and the deviation is measured at float times.
#include "gltf_write.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstring>
#include <limits>
#include <map>
#include <numbers>
#include <set>

#include <nlohmann/json.hpp>

#include <animcurve/engine/number.hpp>
#include <animcurve/io/gltf.hpp>

namespace animcurve {

namespace detail {

float round_to_float(double t) { return static_cast<float>(t); }

float ceil_to_float(double t) {
  float f = static_cast<float>(t);
  if (static_cast<double>(f) < t) f = std::nextafter(f, std::numeric_limits<float>::infinity());
  return f;
}

float float_below(float f) { return std::nextafter(f, -std::numeric_limits<float>::infinity()); }
float float_above(float f) { return std::nextafter(f, std::numeric_limits<float>::infinity()); }

std::string base64(std::string_view bytes) {
  static constexpr char kAlphabet[] =
      "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  std::size_t i = 0;
  for (; i + 2 < bytes.size(); i += 3) {
    const std::uint32_t n = (std::uint32_t(std::uint8_t(bytes[i])) << 16) |
                            (std::uint32_t(std::uint8_t(bytes[i + 1])) << 8) |
                            std::uint32_t(std::uint8_t(bytes[i + 2]));
    out += kAlphabet[(n >> 18) & 63];
    out += kAlphabet[(n >> 12) & 63];
    out += kAlphabet[(n >> 6) & 63];
    out += kAlphabet[n & 63];
  }
  const std::size_t rest = bytes.size() - i;
  if (rest > 0) {
    std::uint32_t n = std::uint32_t(std::uint8_t(bytes[i])) << 16;
    if (rest == 2) n |= std::uint32_t(std::uint8_t(bytes[i + 1])) << 8;
    out += kAlphabet[(n >> 18) & 63];
    out += kAlphabet[(n >> 12) & 63];
    out += rest == 2 ? kAlphabet[(n >> 6) & 63] : '=';
    out += '=';
  }
  return out;
}

void append_u32(std::string& out, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) out += static_cast<char>((v >> (8 * i)) & 0xFFu);
}

void append_f32(std::string& out, float v) { append_u32(out, std::bit_cast<std::uint32_t>(v)); }

std::string glb_container(std::string_view json, std::string_view bin) {
  std::string json_chunk(json);
  while (json_chunk.size() % 4 != 0) json_chunk += ' ';
  std::string bin_chunk(bin);
  while (bin_chunk.size() % 4 != 0) bin_chunk += '\0';
  const std::size_t total =
      12 + 8 + json_chunk.size() + (bin_chunk.empty() ? 0 : 8 + bin_chunk.size());
  std::string out;
  out.reserve(total);
  append_u32(out, 0x46546C67u);  // "glTF"
  append_u32(out, 2);
  append_u32(out, static_cast<std::uint32_t>(total));
  append_u32(out, static_cast<std::uint32_t>(json_chunk.size()));
  append_u32(out, 0x4E4F534Au);  // "JSON"
  out += json_chunk;
  if (!bin_chunk.empty()) {
    append_u32(out, static_cast<std::uint32_t>(bin_chunk.size()));
    append_u32(out, 0x004E4942u);  // "BIN\0"
    out += bin_chunk;
  }
  return out;
}

}  // namespace detail

namespace {

using glm::dquat;
using glm::dvec3;
using glm::dvec4;

dvec3 unit_axis(int axis) {
  dvec3 a(0.0);
  a[axis] = 1.0;
  return a;
}

}  // namespace

namespace {

enum class Property { translation, rotation, scale };
constexpr std::string_view kPropertyNames[] = {"translation", "rotation", "scale"};

enum class Side { left, right };

// A value of up to four components and its time derivative.
struct Value {
  dvec4 v{0.0};
  dvec4 d{0.0};
};

// Where a node property's values come from.
struct Source {
  enum class Kind { components, quat_track, euler } kind = Kind::components;
  std::size_t n = 3;  // components of the glTF value: 3, or 4 for a rotation
  // The channel of each component (euler: of each angle x, y, z), or none for a constant.
  std::array<std::optional<std::size_t>, 4> channel{};
  std::array<double, 4> fallback{0.0, 0.0, 0.0, 0.0};  // the value of a missing component
  std::array<double, 4> factor{1.0, 1.0, 1.0, 1.0};    // euler: radians per unit
  RotationOrder order = RotationOrder::xyz;
  std::vector<std::string> names;  // the scene's names it comes from
  bool from_track = false;
  bool quat() const { return n == 4; }
};

double finite_or_zero(double x) { return std::isfinite(x) ? x : 0.0; }

Evaluation evaluate_side(const Channel& c, double t, Side side) {
  return side == Side::left ? c.evaluate_left(t) : c.evaluate(t);
}

Value evaluate_source(const Source& s, std::span<const Channel> channels, double t, Side side) {
  Value out;
  std::array<double, 4> v{}, d{};
  for (std::size_t i = 0; i < 4; ++i) {
    v[i] = s.fallback[i];
    if (s.channel[i]) {
      const Evaluation e = evaluate_side(channels[*s.channel[i]], t, side);
      v[i] = e.value;
      d[i] = finite_or_zero(e.slope);
    }
  }
  switch (s.kind) {
    case Source::Kind::components:
      for (std::size_t i = 0; i < s.n; ++i) {
        out.v[static_cast<int>(i)] = v[i];
        out.d[static_cast<int>(i)] = d[i];
      }
      break;
    case Source::Kind::quat_track: {
      const dvec4 c(v[0], v[1], v[2], v[3]);
      const dvec4 dc(d[0], d[1], d[2], d[3]);
      const double len = glm::length(c);
      if (!(len > 1e-300)) {
        out.v = dvec4(0.0, 0.0, 0.0, 1.0);
        break;
      }
      out.v = c / len;
      out.d = (dc - out.v * glm::dot(out.v, dc)) / len;
      break;
    }
    case Source::Kind::euler: {
      // q = q3 · q2 · q1 (q1 applied first); dq/dt by the product rule, with
      // d/dθ angleAxis(θ, a) = ½ (0, a) · angleAxis(θ, a).
      const std::array<int, 3> axes = rotation_axes(s.order);
      std::array<dquat, 3> q, dq;
      for (std::size_t k = 0; k < 3; ++k) {
        const int axis = axes[k];
        const double angle =
            v[static_cast<std::size_t>(axis)] * s.factor[static_cast<std::size_t>(axis)];
        const double rate =
            d[static_cast<std::size_t>(axis)] * s.factor[static_cast<std::size_t>(axis)];
        const dvec3 a = unit_axis(axis);
        q[k] = glm::angleAxis(angle, a);
        dq[k] = (0.5 * rate) * (dquat(0.0, a.x, a.y, a.z) * q[k]);
      }
      const dquat r = q[2] * q[1] * q[0];
      const dquat dr = dq[2] * q[1] * q[0] + q[2] * dq[1] * q[0] + q[2] * q[1] * dq[0];
      out.v = dvec4(r.x, r.y, r.z, r.w);
      out.d = dvec4(dr.x, dr.y, dr.z, dr.w);
      break;
    }
  }
  return out;
}

// The largest component difference of two values; for rotations the smaller of q − p and
// q + p (q and −q are the same rotation).
double difference(const dvec4& a, const dvec4& b, bool quat) {
  double plus = 0.0, minus = 0.0;
  for (int i = 0; i < 4; ++i) {
    minus = std::max(minus, std::abs(a[i] - b[i]));
    plus = std::max(plus, std::abs(a[i] + b[i]));
  }
  return quat ? std::min(plus, minus) : minus;
}

// A key as written: float time, value and the in- and out-tangents (slopes per second).
struct GKey {
  float t = 0.0f;
  std::array<float, 4> v{}, in{}, out{};
};

enum class Interpolation { step, linear, cubic };
constexpr std::string_view kInterpolationNames[] = {"STEP", "LINEAR", "CUBICSPLINE"};

std::array<float, 4> to_floats(const dvec4& x) {
  return {static_cast<float>(x[0]), static_cast<float>(x[1]), static_cast<float>(x[2]),
          static_cast<float>(x[3])};
}

dvec4 to_dvec(const std::array<float, 4>& x) { return dvec4(x[0], x[1], x[2], x[3]); }

// What a glTF runtime computes from the keys at time x (the specification's Appendix C).
dvec4 gltf_value(const std::vector<GKey>& keys, Interpolation interp, bool quat, double x) {
  if (x <= keys.front().t) return to_dvec(keys.front().v);
  if (x >= keys.back().t) return to_dvec(keys.back().v);
  const auto it = std::upper_bound(keys.begin(), keys.end(), x,
                                   [](double t, const GKey& k) { return t < k.t; });
  const GKey& b = *it;
  const GKey& a = *(it - 1);
  const double ta = a.t, tb = b.t, td = tb - ta;
  const double s = (x - ta) / td;
  const dvec4 va = to_dvec(a.v), vb = to_dvec(b.v);
  switch (interp) {
    case Interpolation::step: return va;
    case Interpolation::linear: {
      if (!quat) return va + (vb - va) * s;
      const double dot = glm::dot(va, vb);
      const double sign = dot < 0 ? -1.0 : 1.0;
      const double angle = std::acos(std::min(1.0, std::abs(dot)));
      if (angle < 1e-9) return glm::normalize(va + (sign * vb - va) * s);
      const double sa = std::sin(angle);
      return (std::sin(angle * (1 - s)) / sa) * va + (sign * std::sin(angle * s) / sa) * vb;
    }
    case Interpolation::cubic: {
      const double s2 = s * s, s3 = s2 * s;
      const dvec4 p = (2 * s3 - 3 * s2 + 1) * va + (td * (s3 - 2 * s2 + s)) * to_dvec(a.out) +
                      (-2 * s3 + 3 * s2) * vb + (td * (s3 - s2)) * to_dvec(b.in);
      if (!quat) return p;
      const double len = glm::length(p);
      return len > 0 ? p / len : p;
    }
  }
  return va;
}

// The floats strictly between a and b at `count` even steps (fewer when they are close).
std::vector<float> grid_between(float a, float b, int count) {
  std::vector<float> out;
  for (int i = 1; i <= count; ++i) {
    const float x = static_cast<float>(a + (static_cast<double>(b) - a) * i / (count + 1));
    if (x > a && x < b && (out.empty() || x > out.back())) out.push_back(x);
  }
  return out;
}

constexpr std::size_t kMaxKeys = 1000000;  // per property
// How far from unit length a STEP rotation key may be and still be written as
// stored: the rounding of normalised-integer components (a signed byte's half step, 1/254,
// per component) leaves keys up to about 0.0077 off, which the Khronos glTF-Validator accepts.
constexpr double kUnitSlack = 0.0075;

class PropertyWriter {
 public:
  PropertyWriter(const Source& source, std::span<const Channel> channels, double duration,
                 bool loop, double tolerance)
      : s_(source),
        ch_(channels),
        L_(duration),
        Lf_(detail::ceil_to_float(duration)),
        loop_(loop),
        rel_(tolerance) {}

  // The exact value at float time x: the value at x inside [0, L); from L on, the value at L,
  // or for a looping scene the left limit at L (the end of the cycle, which closes the loop).
  Value ref(double x) const {
    if (x < L_) return evaluate_source(s_, ch_, x, Side::right);
    return evaluate_source(s_, ch_, L_, loop_ ? Side::left : Side::right);
  }

  // The joints of the source's channels inside (0, L): every segment boundary, placed by the
  // channel's repetitions (wrap, cycle, oscillate).
  bool collect_joints(std::vector<double>& joints, std::string& error) const {
    for (const std::optional<std::size_t>& index : s_.channel) {
      if (!index) continue;
      const Channel& c = ch_[*index];
      const std::span<const Segment> segs = c.segments();
      if (segs.empty()) continue;
      std::vector<double> local;
      for (const Segment& seg : segs) local.push_back(seg.t0());
      local.push_back(segs.back().t1());
      const auto add = [&](double t) {
        if (t > 0 && t < L_) joints.push_back(t);
      };
      for (double b : local) add(b);
      const double s0 = c.start(), e0 = c.end(), P = c.wraps() ? c.period() : e0 - s0;
      if (!(P > 0)) continue;
      const auto repeats = [](Extrapolation x) {
        return x == Extrapolation::cycle || x == Extrapolation::cycle_offset ||
               x == Extrapolation::oscillate;
      };
      const bool after = c.wraps() || repeats(c.post());
      const bool before = c.wraps() || repeats(c.pre());
      const bool mirror_after = !c.wraps() && c.post() == Extrapolation::oscillate;
      const bool mirror_before = !c.wraps() && c.pre() == Extrapolation::oscillate;
      const double reps = (std::max(L_ - s0, 0.0) + std::max(e0, 0.0)) / P + 2;
      if (reps * static_cast<double>(local.size()) > static_cast<double>(kMaxKeys)) {
        error = c.name() + " repeats too often within the duration for glTF keys";
        return false;
      }
      if (after) {
        for (double k = 1; s0 + k * P < L_; ++k) {
          const bool odd = std::fmod(k, 2.0) == 1.0;
          for (double b : local) add(mirror_after && odd ? s0 + k * P + (e0 - b) : b + k * P);
        }
      }
      if (before) {
        for (double k = 1; e0 - k * P > 0; ++k) {
          const bool odd = std::fmod(k, 2.0) == 1.0;
          for (double b : local) add(mirror_before && odd ? s0 - k * P + (e0 - b) : b - k * P);
        }
      }
    }
    std::sort(joints.begin(), joints.end());
    joints.erase(std::unique(joints.begin(), joints.end()), joints.end());
    return true;
  }

  // The largest component range over [0, L], sampled densely and at the joints.
  double range(const std::vector<double>& joints) const {
    dvec4 lo(std::numeric_limits<double>::infinity()), hi(-std::numeric_limits<double>::infinity());
    dvec4 previous(0.0);
    bool first = true;
    const auto take = [&](dvec4 v) {
      if (s_.quat() && !first && glm::dot(previous, v) < 0) v = -v;
      previous = v;
      first = false;
      lo = glm::min(lo, v);
      hi = glm::max(hi, v);
    };
    std::vector<double> times = joints;
    constexpr int kSamples = 2048;
    for (int i = 0; i <= kSamples; ++i) times.push_back(L_ * i / kSamples);
    std::sort(times.begin(), times.end());
    for (double t : times) {
      if (t > 0) take(evaluate_source(s_, ch_, std::min(t, L_), Side::left).v);
      take(ref(t).v);
    }
    double r = 0;
    for (std::size_t i = 0; i < s_.n; ++i)
      r = std::max(r, hi[static_cast<int>(i)] - lo[static_cast<int>(i)]);
    return std::isfinite(r) ? r : 0.0;
  }

  // The keys glTF holds exactly, if the source's channels have them: identical key times in
  // [0, L] for every component, hold outside the keys, no wrap, and one interpolation.
  std::optional<Interpolation> exact_form() const {
    if (s_.kind == Source::Kind::euler) return std::nullopt;
    std::optional<std::vector<double>> times;
    std::optional<Interpolation> form;
    bool any = false;
    for (const std::optional<std::size_t>& index : s_.channel) {
      if (!index) continue;
      any = true;
      const Channel& c = ch_[*index];
      if (c.wraps()) return std::nullopt;
      const std::span<const Segment> segs = c.segments();
      std::vector<double> t;
      for (const Segment& seg : segs) t.push_back(seg.t0());
      t.push_back(segs.empty() ? c.start() : segs.back().t1());
      if (t.front() < 0 || t.back() > L_) return std::nullopt;
      if (t.front() > 0 && c.pre() != Extrapolation::hold) return std::nullopt;
      if (t.back() < L_ && c.post() != Extrapolation::hold) return std::nullopt;
      if (times && *times != t) return std::nullopt;
      times = t;
      std::optional<Interpolation> f;
      bool all_constant = true, all_linear = true, all_slerp = true, all_cubic = true;
      for (std::size_t i = 0; i < segs.size(); ++i) {
        const Segment& seg = segs[i];
        const double td = seg.t1() - seg.t0();
        const bool thirds =
            std::abs(seg.bezier.v[1].x - seg.t0() - td / 3) <= 1e-12 * std::max(1.0, td) &&
            std::abs(seg.t1() - seg.bezier.v[2].x - td / 3) <= 1e-12 * std::max(1.0, td);
        all_constant = all_constant && seg.kind == SegmentKind::constant;
        all_linear = all_linear && seg.kind == SegmentKind::linear;
        all_slerp = all_slerp && seg.kind == SegmentKind::slerp;
        all_cubic =
            all_cubic && (seg.kind == SegmentKind::linear || seg.kind == SegmentKind::hermite ||
                          (seg.kind == SegmentKind::bezier && thirds));
        const bool continuous =
            i + 1 == segs.size() || seg.bezier.v[3].y == segs[i + 1].bezier.v[0].y;
        if (!continuous && seg.kind != SegmentKind::constant && seg.kind != SegmentKind::slerp) {
          return std::nullopt;
        }
      }
      if (segs.empty() || all_constant) {
        f = Interpolation::step;
      } else if (s_.quat() ? all_slerp : all_linear) {
        f = Interpolation::linear;
      } else if (all_cubic && !all_slerp) {
        f = Interpolation::cubic;
      } else {
        return std::nullopt;
      }
      if (form && *form != *f) return std::nullopt;
      form = f;
    }
    if (!any) return Interpolation::step;
    // A looping scene ends on the left limit at L: a key there of another value is baked.
    if (loop_ && difference(evaluate_source(s_, ch_, L_, Side::left).v,
                            evaluate_source(s_, ch_, L_, Side::right).v, s_.quat()) > 0) {
      return std::nullopt;
    }
    return form;
  }

  std::vector<GKey> exact_keys(Interpolation form) const {
    std::vector<double> times;
    std::optional<std::size_t> first;
    for (const std::optional<std::size_t>& index : s_.channel) {
      if (index) {
        first = index;
        break;
      }
    }
    if (first) {
      const Channel& c = ch_[*first];
      for (const Segment& seg : c.segments()) times.push_back(seg.t0());
      times.push_back(c.segments().empty() ? c.start() : c.segments().back().t1());
    } else {
      times.push_back(0.0);
    }
    std::vector<GKey> keys;
    for (std::size_t k = 0; k < times.size(); ++k) {
      GKey key;
      key.t = form == Interpolation::step ? detail::ceil_to_float(times[k])
                                          : detail::round_to_float(times[k]);
      dvec4 v(0.0), in(0.0), out(0.0);
      for (std::size_t i = 0; i < 4; ++i) {
        const int ii = static_cast<int>(i);
        if (!s_.channel[i]) {
          v[ii] = s_.fallback[i];
          continue;
        }
        const Channel& c = ch_[*s_.channel[i]];
        v[ii] = c.evaluate(times[k]).value;
        const std::span<const Segment> segs = c.segments();
        if (form == Interpolation::cubic) {
          if (k < segs.size()) {
            const CubicBezier& b = segs[k].bezier;
            out[ii] = (b.v[1].y - b.v[0].y) / (b.v[1].x - b.v[0].x);
          }
          if (k > 0) {
            const CubicBezier& b = segs[k - 1].bezier;
            in[ii] = (b.v[3].y - b.v[2].y) / (b.v[3].x - b.v[2].x);
          }
          // The tangents outside the keyed range glTF stores but never uses (it clamps): the
          // channel's linear-extrapolation slopes, its end tangents (Channel::pre_slope).
          if (k == 0) in[ii] = c.pre_slope();
          if (k + 1 == times.size()) out[ii] = c.post_slope();
        }
      }
      // Cubic quaternion keys stay as stored (interpolated, then normalised: glTF's rule).
      // LINEAR and STEP ones must be unit quaternions. LINEAR keys are written normalised
      // (slerp runs between the normalised keys; the keys that end a track's last segment are
      // not normalised when tracks are prepared); a held key within kUnitSlack of unit length
      // (a float or normalised-integer key a glTF file stored) is written as it is, so a file
      // imported and exported keeps its keys; others are normalised.
      if (s_.quat() &&
          (form == Interpolation::linear ||
           (form == Interpolation::step && !(std::abs(glm::length(v) - 1.0) <= kUnitSlack)))) {
        v = glm::normalize(v);
      }
      key.v = to_floats(v);
      key.in = to_floats(in);
      key.out = to_floats(out);
      if (!keys.empty() && key.t <= keys.back().t) continue;  // times closer than a float step
      keys.push_back(key);
    }
    return keys;
  }

  GKey make_key(float x, const dvec4& in, const dvec4& out) const {
    GKey k;
    k.t = x;
    k.v = to_floats(ref(x).v);
    k.in = to_floats(in);
    k.out = to_floats(out);
    return k;
  }

  void align(GKey& b, const GKey& a) const {
    if (!s_.quat()) return;
    if (glm::dot(to_dvec(a.v), to_dvec(b.v)) >= 0) return;
    for (std::size_t i = 0; i < 4; ++i) {
      b.v[i] = -b.v[i];
      b.in[i] = -b.in[i];
      b.out[i] = -b.out[i];
    }
  }

  // The baked keys before the splits: 0, every joint (two keys one float step apart at a
  // jump) and L.
  std::vector<GKey> anchor_keys(const std::vector<double>& joints, double jump_eps,
                                std::vector<double>& jumps) const {
    std::vector<GKey> keys;
    const auto push = [&](GKey k) {
      if (k.t < 0 || k.t > Lf_) return;
      while (!keys.empty() && keys.back().t >= k.t) keys.pop_back();
      keys.push_back(k);
    };
    const Value start = ref(0.0);
    push(make_key(0.0f, start.d, start.d));
    for (double t : joints) {
      const Value l = evaluate_source(s_, ch_, t, Side::left);
      const Value r = evaluate_source(s_, ch_, t, Side::right);
      const Value n = evaluate_source(
          s_, ch_, std::nextafter(t, std::numeric_limits<double>::infinity()), Side::right);
      const bool jump_at = difference(l.v, r.v, s_.quat()) > jump_eps;
      const bool jump_after = difference(r.v, n.v, s_.quat()) > jump_eps;
      if (jump_at || jump_after) {
        float hi = detail::ceil_to_float(t);
        if (!jump_at && static_cast<double>(hi) == t) hi = detail::float_above(hi);
        const float lo = detail::float_below(hi);
        const Value vl = ref(lo), vh = ref(hi);
        push(make_key(lo, vl.d, jump_at ? l.d : vl.d));
        push(make_key(hi, jump_at ? r.d : n.d, vh.d));
        jumps.push_back(t);
      } else {
        push(make_key(detail::round_to_float(t), l.d, r.d));
      }
    }
    // The end: a jump at L itself (a key of another value there) when the scene does not loop.
    const Value left_end = evaluate_source(s_, ch_, L_, Side::left);
    const Value end = ref(L_);
    if (difference(left_end.v, end.v, s_.quat()) > jump_eps) {
      const float lo = detail::float_below(Lf_);
      push(make_key(lo, ref(lo).d, left_end.d));
      push(make_key(Lf_, end.d, end.d));
      jumps.push_back(L_);
    } else {
      push(make_key(Lf_, left_end.d, left_end.d));
    }
    return keys;
  }

  // The deviation of the glTF curve between keys a and b from the exact one, on a grid.
  double interval_deviation(const GKey& a, const GKey& b, int count) const {
    double worst = 0;
    const std::vector<GKey> pair{a, b};
    for (float x : grid_between(a.t, b.t, count)) {
      worst = std::max(worst, difference(gltf_value(pair, Interpolation::cubic, s_.quat(), x),
                                         ref(x).v, s_.quat()));
    }
    return worst;
  }

  // Appends the keys that bring [a, b] within `target` (not b itself).
  bool split(const GKey& a, GKey b, double target, std::vector<GKey>& out,
             std::string& error) const {
    align(b, a);
    if (interval_deviation(a, b, 12) <= target) return true;
    if (detail::float_above(a.t) >= b.t) return true;  // no float between: as close as glTF gets
    if (out.size() >= kMaxKeys) {
      error = "more than " + std::to_string(kMaxKeys) + " keys would be needed";
      return false;
    }
    float m = detail::round_to_float(0.5 * (static_cast<double>(a.t) + b.t));
    if (m <= a.t) m = detail::float_above(a.t);
    if (m >= b.t) m = detail::float_below(b.t);
    const Value vm = ref(m);
    GKey mk = make_key(m, vm.d, vm.d);
    align(mk, a);
    if (!split(a, mk, target, out, error)) return false;
    out.push_back(mk);
    return split(mk, b, target, out, error);
  }

  // The largest deviation of the written keys from the exact curve at float times: at the
  // keys, on a grid inside each interval, and before the first and after the last key.
  double measure(const std::vector<GKey>& keys, Interpolation interp) const {
    double worst = 0;
    const auto at = [&](float x) {
      worst =
          std::max(worst, difference(gltf_value(keys, interp, s_.quat(), x), ref(x).v, s_.quat()));
    };
    for (const GKey& k : keys) at(k.t);
    for (std::size_t i = 0; i + 1 < keys.size(); ++i) {
      for (float x : grid_between(keys[i].t, keys[i + 1].t, 16)) at(x);
    }
    if (keys.front().t > 0) {
      at(0.0f);
      for (float x : grid_between(0.0f, keys.front().t, 16)) at(x);
    }
    if (keys.back().t < Lf_) {
      at(Lf_);
      for (float x : grid_between(keys.back().t, Lf_, 16)) at(x);
    }
    return worst;
  }

  struct Written {
    std::vector<GKey> keys;
    Interpolation interp = Interpolation::cubic;
    GltfPropertyReport report;
  };

  // On failure `error` says why and `kind` is limit (too many keys) or range (beyond float).
  std::optional<Written> write(std::string& error, ErrorKind& kind) const {
    kind = ErrorKind::limit;
    Written w;
    std::vector<double> joints;
    if (!collect_joints(joints, error)) return std::nullopt;
    w.report.range = range(joints);
    const double tol = rel_ * (1 + w.report.range);
    w.report.source_keys = joints.size() + 1 + (Lf_ > 0 ? 1 : 0);
    if (const std::optional<Interpolation> form = exact_form()) {
      w.interp = *form;
      w.keys = exact_keys(*form);
      w.report.exact = true;
      w.report.source_keys = w.keys.size();
    } else {
      w.interp = Interpolation::cubic;
      const std::vector<GKey> anchors = anchor_keys(joints, 1e-3 * tol, w.report.jumps);
      w.keys.push_back(anchors.front());
      for (std::size_t i = 0; i + 1 < anchors.size(); ++i) {
        GKey b = anchors[i + 1];
        align(b, w.keys.back());
        if (!split(w.keys.back(), b, 0.5 * tol, w.keys, error)) return std::nullopt;
        w.keys.push_back(b);
      }
    }
    for (const GKey& k : w.keys) {
      for (std::size_t i = 0; i < 4; ++i) {
        if (!std::isfinite(k.v[i]) || !std::isfinite(k.in[i]) || !std::isfinite(k.out[i])) {
          kind = ErrorKind::range;
          error = "values or slopes beyond float's range (near t = " + format_number(k.t) +
                  "), which glTF accessors cannot hold";
          return std::nullopt;
        }
      }
    }
    w.report.interpolation = std::string(kInterpolationNames[static_cast<int>(w.interp)]);
    w.report.keys = w.keys.size();
    w.report.deviation = measure(w.keys, w.interp);
    w.report.relative_deviation = w.report.deviation / (1 + w.report.range);
    w.report.sources = s_.names;
    return w;
  }

 private:
  const Source& s_;
  std::span<const Channel> ch_;
  double L_;
  float Lf_;  // the last key time: the smallest float ≥ L
  bool loop_;
  double rel_;
};

// The attribute of a name (after the last '.') and its node (before it).
std::pair<std::string, std::string> split_name(const std::string& name) {
  const std::size_t dot = name.rfind('.');
  if (dot == std::string::npos || dot == 0) return {"", name};
  return {name.substr(0, dot), name.substr(dot + 1)};
}

bool is_weights(const std::string& name) {
  const auto [node, attr] = split_name(name);
  if (attr == "weights") return true;
  if (!attr.empty() &&
      std::all_of(attr.begin(), attr.end(), [](char c) { return c >= '0' && c <= '9'; })) {
    return split_name(node).second == "weights";
  }
  return false;
}

struct NodeSources {
  std::string name;
  std::array<std::optional<Source>, 3> property;
};

}  // namespace

GltfExport export_gltf(const Scene& scene, std::span<const Channel> channels,
                       const GltfExportOptions& options) {
  GltfExport result;
  const auto fail = [&](ErrorKind kind, std::string pointer, std::string message) {
    result.errors.push_back({kind, "", 0, 0, std::move(pointer), std::move(message)});
  };
  if (channels.size() != scene.channels.size()) {
    fail(ErrorKind::mismatch, "", "the channels are not the scene's built channels");
    return result;
  }
  if (!(std::isfinite(scene.duration) && scene.duration > 0 &&
        std::isfinite(detail::ceil_to_float(scene.duration)))) {
    fail(ErrorKind::range, "/duration",
         "the scene's duration " + format_number(scene.duration) +
             " is not a positive time glTF's float key times can hold");
    return result;
  }
  if (!(std::isfinite(options.tolerance) && options.tolerance > 0)) {
    fail(ErrorKind::range, "", "the tolerance must be a positive number");
    return result;
  }

  std::vector<NodeSources> nodes;
  std::map<std::string, std::size_t> node_index;
  const auto node_of = [&](const std::string& name) -> NodeSources& {
    auto [it, inserted] = node_index.emplace(name, nodes.size());
    if (inserted) nodes.push_back(NodeSources{name, {}});
    return nodes[it->second];
  };
  const auto claim = [&](NodeSources& node, Property p, const std::string& what) -> Source* {
    std::optional<Source>& slot = node.property[static_cast<int>(p)];
    if (slot) {
      fail(ErrorKind::duplicate, "",
           what + " and " + slot->names.front() + " both animate the " +
               std::string(kPropertyNames[static_cast<int>(p)]) + " of node " + node.name);
      return nullptr;
    }
    slot.emplace();
    return &*slot;
  };

  std::vector<bool> in_track(scene.channels.size(), false);
  for (const Track& track : scene.tracks) {
    const std::size_t count = component_count(track.type);
    if (track.first + count > channels.size()) {
      fail(ErrorKind::mismatch, "", "track " + track.name + " has components past the channels");
      return result;
    }
    for (std::size_t i = 0; i < count; ++i) in_track[track.first + i] = true;
  }

  // Walk the channels in order so nodes appear in the order of the file.
  for (std::size_t index = 0; index < scene.channels.size(); ++index) {
    const Track* track = nullptr;
    for (const Track& t : scene.tracks) {
      if (t.first == index) track = &t;
    }
    if (in_track[index] && track == nullptr) continue;  // a later component of a track
    const std::string& name = track ? track->name : scene.channels[index].name;
    const auto [node_name, attr] = split_name(name);
    if (is_weights(name)) {
      result.weights.push_back(name);
      continue;
    }
    if (track) {
      Property p{};
      bool mapped = true;
      if (track->type == ValueType::vec3 && (attr == "translation" || attr == "translate")) {
        p = Property::translation;
      } else if (track->type == ValueType::vec3 && attr == "scale") {
        p = Property::scale;
      } else if (track->type == ValueType::quat && (attr == "rotation" || attr == "rotate")) {
        p = Property::rotation;
      } else {
        mapped = false;
      }
      if (!mapped || node_name.empty()) {
        result.unmapped.push_back(name);
        continue;
      }
      Source* s = claim(node_of(node_name), p, name);
      if (!s) continue;
      s->kind = p == Property::rotation ? Source::Kind::quat_track : Source::Kind::components;
      s->n = component_count(track->type);
      for (std::size_t i = 0; i < s->n; ++i) s->channel[i] = track->first + i;
      s->names.push_back(name);
      s->from_track = true;
      continue;
    }
    // A scalar channel: NODE.translate_x, NODE.scale_y, NODE.rotate_z.
    static constexpr std::string_view kPrefixes[] = {"translate_", "rotate_", "scale_"};
    std::optional<Property> p;
    int axis = -1;
    for (std::size_t k = 0; k < 3; ++k) {
      const std::string_view prefix = kPrefixes[k];
      if (attr.size() == prefix.size() + 1 && attr.compare(0, prefix.size(), prefix) == 0 &&
          attr.back() >= 'x' && attr.back() <= 'z') {
        p = static_cast<Property>(k);
        axis = attr.back() - 'x';
      }
    }
    if (!p || node_name.empty()) {
      result.unmapped.push_back(name);
      continue;
    }
    NodeSources& node = node_of(node_name);
    std::optional<Source>& slot = node.property[static_cast<int>(*p)];
    if (slot && (slot->from_track || slot->channel[static_cast<std::size_t>(axis)])) {
      fail(ErrorKind::duplicate, "",
           name + " and " + slot->names.front() + " both animate the " +
               std::string(kPropertyNames[static_cast<int>(*p)]) + " of node " + node.name);
      continue;
    }
    if (!slot) {
      slot.emplace();
      slot->kind = *p == Property::rotation ? Source::Kind::euler : Source::Kind::components;
      slot->n = *p == Property::rotation ? 4 : 3;
      slot->order = options.rotation_order;
      if (*p == Property::scale) slot->fallback = {1.0, 1.0, 1.0, 0.0};
    }
    slot->channel[static_cast<std::size_t>(axis)] = index;
    slot->names.push_back(name);
    if (*p == Property::rotation) {
      const std::string unit = channel_unit(scene, name);
      if (unit.empty() || unit == "degrees" || unit == "degree" || unit == "deg") {
        slot->factor[static_cast<std::size_t>(axis)] = std::numbers::pi / 180.0;
      } else if (unit == "radians" || unit == "radian" || unit == "rad") {
        slot->factor[static_cast<std::size_t>(axis)] = 1.0;
      } else {
        fail(ErrorKind::unsupported, "",
             name + ": an Euler angle in '" + unit +
                 "'; glTF rotations are written from degrees or radians "
                 "(extras.units)");
      }
    }
  }
  if (!result.errors.empty()) return result;

  // Drop nodes with nothing animated (every name of theirs was unmapped).
  std::erase_if(nodes, [](const NodeSources& n) {
    return std::none_of(n.property.begin(), n.property.end(),
                        [](const std::optional<Source>& s) { return s.has_value(); });
  });
  if (nodes.empty()) {
    fail(ErrorKind::missing, "",
         "no channel maps to a node's translation, rotation or scale (NODE.translation, "
         "NODE.rotation, NODE.scale tracks or NODE.translate_x, NODE.rotate_x, NODE.scale_x "
         "channels)");
    return result;
  }

  // The buffer: every accessor's floats, each in its own buffer view.
  std::string bin;
  nlohmann::json accessors = nlohmann::json::array();
  nlohmann::json views = nlohmann::json::array();
  const auto add_accessor = [&](const std::vector<float>& data, const char* type, std::size_t count,
                                bool min_max) {
    const std::size_t offset = bin.size();
    for (float f : data) detail::append_f32(bin, f);
    views.push_back({{"buffer", 0}, {"byteOffset", offset}, {"byteLength", data.size() * 4}});
    nlohmann::json a = {{"bufferView", views.size() - 1},
                        {"componentType", 5126},
                        {"count", count},
                        {"type", type}};
    if (min_max) {
      const auto [lo, hi] = std::minmax_element(data.begin(), data.end());
      a["min"] = {static_cast<double>(*lo)};
      a["max"] = {static_cast<double>(*hi)};
    }
    accessors.push_back(a);
    return accessors.size() - 1;
  };
  std::map<std::vector<float>, std::size_t> inputs;

  nlohmann::json gnodes = nlohmann::json::array();
  nlohmann::json scene_nodes = nlohmann::json::array();
  nlohmann::json samplers = nlohmann::json::array();
  nlohmann::json gchannels = nlohmann::json::array();
  for (std::size_t n = 0; n < nodes.size(); ++n) {
    gnodes.push_back({{"name", nodes[n].name}});
    scene_nodes.push_back(n);
    for (std::size_t p = 0; p < 3; ++p) {
      const std::optional<Source>& source = nodes[n].property[p];
      if (!source) continue;
      PropertyWriter writer(*source, channels, scene.duration, scene.loop, options.tolerance);
      std::string error;
      ErrorKind kind{};
      std::optional<PropertyWriter::Written> w = writer.write(error, kind);
      if (!w) {
        fail(kind, "", nodes[n].name + "." + std::string(kPropertyNames[p]) + ": " + error);
        return result;
      }
      w->report.node = nodes[n].name;
      w->report.path = std::string(kPropertyNames[p]);
      std::vector<float> times;
      std::vector<float> values;
      for (const GKey& k : w->keys) {
        times.push_back(k.t);
        const auto put = [&](const std::array<float, 4>& x) {
          for (std::size_t i = 0; i < source->n; ++i) values.push_back(x[i]);
        };
        if (w->interp == Interpolation::cubic) {
          put(k.in);
          put(k.v);
          put(k.out);
        } else {
          put(k.v);
        }
      }
      auto [it, fresh] = inputs.emplace(times, 0);
      if (fresh) it->second = add_accessor(times, "SCALAR", times.size(), true);
      const std::size_t output =
          add_accessor(values, source->n == 4 ? "VEC4" : "VEC3", values.size() / source->n, false);
      samplers.push_back({{"input", it->second},
                          {"output", output},
                          {"interpolation", kInterpolationNames[static_cast<int>(w->interp)]}});
      gchannels.push_back({{"sampler", samplers.size() - 1},
                           {"target", {{"node", n}, {"path", kPropertyNames[p]}}}});
      result.properties.push_back(std::move(w->report));
    }
  }
  result.nodes = nodes.size();

  nlohmann::json doc;
  doc["asset"] = {{"version", "2.0"}};
  if (!options.generator.empty()) doc["asset"]["generator"] = options.generator;
  doc["scene"] = 0;
  doc["scenes"] = nlohmann::json::array({{{"nodes", scene_nodes}}});
  doc["nodes"] = gnodes;
  nlohmann::json animation = {{"channels", gchannels}, {"samplers", samplers}};
  if (!scene.name.empty()) animation["name"] = scene.name;
  doc["animations"] = nlohmann::json::array({animation});
  doc["accessors"] = accessors;
  doc["bufferViews"] = views;
  nlohmann::json buffer = {{"byteLength", bin.size()}};
  if (!options.binary) {
    buffer["uri"] = "data:application/octet-stream;base64," + detail::base64(bin);
  }
  doc["buffers"] = nlohmann::json::array({buffer});

  const std::string json =
      doc.dump(options.binary ? -1 : 1, ' ', false, nlohmann::json::error_handler_t::replace);
  result.bytes = options.binary ? detail::glb_container(json, bin) : json + "\n";
  return result;
}

}  // namespace animcurve
