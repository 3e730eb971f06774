// Vector and quaternion tracks on the exact path (docs/channels.md, "Tracks"): slerp against
// the glTF 2.0 specification's formula written out here, the keys, the shorter-arc flip, the
// other interpolations of quaternions, vector tracks, the slerp segment's derivatives and its
// small-angle limit, and prepare_tracks' located errors.
#include <array>
#include <cmath>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include <glm/gtc/quaternion.hpp>

#include <animcurve/channels/channel.hpp>
#include <animcurve/channels/track.hpp>

#include "channel_builders.hpp"

namespace animcurve {
namespace {

using Quat = std::array<double, 4>;  // x, y, z, w

double dot(const Quat& a, const Quat& b) {
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + a[3] * b[3];
}
Quat normalised(Quat q) {
  const double n = std::sqrt(dot(q, q));
  for (double& c : q) c /= n;
  return q;
}
Quat negated(Quat q) {
  for (double& c : q) c = -c;
  return q;
}

// The glTF 2.0 specification's slerp (Appendix C, "Interpolation"): a = arccos(|q_k · q_k+1|),
// s = sign(q_k · q_k+1), q(t) = sin(a(1 − t))/sin(a) · q_k + s · sin(a t)/sin(a) · q_k+1;
// where |q_k · q_k+1| rounds to 1 (a = 0: equal keys, or keys less than ~1e-8 apart) the
// formula's limit as a → 0, (1 − t) q_k + s t q_k+1.
Quat gltf_slerp(const Quat& q0, const Quat& q1, double t) {
  const double d = dot(q0, q1);
  const double a = std::acos(std::min(std::abs(d), 1.0));
  const double s = d < 0.0 ? -1.0 : 1.0;
  Quat q{};
  if (a == 0.0) {
    for (int c = 0; c < 4; ++c) q[c] = (1.0 - t) * q0[c] + s * t * q1[c];
    return q;
  }
  for (int c = 0; c < 4; ++c) {
    q[c] =
        std::sin(a * (1.0 - t)) / std::sin(a) * q0[c] + s * std::sin(a * t) / std::sin(a) * q1[c];
  }
  return q;
}

Quat random_unit(std::mt19937& rng) {
  std::normal_distribution<double> g(0.0, 1.0);
  return normalised({g(rng), g(rng), g(rng), g(rng)});
}

// A unit quaternion at angle `angle` from q in 4D (a direction orthogonal to q rotated in).
Quat at_angle(const Quat& q, double angle, std::mt19937& rng) {
  Quat r = random_unit(rng);
  const double d = dot(r, q);
  for (int c = 0; c < 4; ++c) r[c] -= d * q[c];
  r = normalised(r);
  Quat out{};
  for (int c = 0; c < 4; ++c) out[c] = std::cos(angle) * q[c] + std::sin(angle) * r[c];
  return out;
}

struct TrackKey {
  double t;
  std::array<double, 4> v;
  Interp interp = Interp::linear;
};

// The component specs of a track NAME (n components) and its table entry at `first`.
std::vector<ChannelSpec> track_specs(const std::string& name, ValueType type,
                                     const std::vector<TrackKey>& keys) {
  std::vector<ChannelSpec> specs;
  for (std::size_t c = 0; c < component_count(type); ++c) {
    ChannelSpec s;
    s.name = component_name(name, c);
    for (const TrackKey& k : keys) {
      Key key;
      key.t = k.t;
      key.v = k.v[c];
      key.interp = k.interp;
      s.keys.push_back(key);
    }
    specs.push_back(s);
  }
  return specs;
}

struct Built {
  std::vector<Channel> channels;
  Track track;
};

Built prepare_and_build(std::vector<ChannelSpec> specs, ValueType type) {
  Built b;
  b.track = {"q", type, 0};
  const std::vector<Track> tracks{b.track};
  const std::vector<SpecError> errors = prepare_tracks(specs, tracks);
  EXPECT_TRUE(errors.empty()) << (errors.empty() ? "" : errors[0].where + " " + errors[0].message);
  for (const ChannelSpec& s : specs) b.channels.push_back(test_support::build(s));
  return b;
}

Quat value(const Built& b, double t) {
  const glm::dvec4 v = evaluate_track(b.channels, b.track, t);
  return {v.x, v.y, v.z, v.w};
}

void expect_near(const Quat& got, const Quat& want, double tol, const std::string& what) {
  for (int c = 0; c < 4; ++c) {
    EXPECT_NEAR(got[c], want[c], tol) << what << " component " << c;
    EXPECT_FALSE(std::isnan(got[c])) << what;
  }
}

// Slerp over pairs of random unit quaternions against the specification, in five families:
// random pairs, nearly opposite ones (q · q' ≈ −1 + 1e-12: the shorter arc is the other way
// round), nearly equal ones (q · q' ≈ 1 − 1e-15, Ω ≈ 4.5e-8), Ω = 1e-8, and equal keys.
// The specification's cubic Hermite spline (glTF Appendix C) between p0 and p1 with slopes m0
// (out of p0) and m1 (into p1) per second, over an interval of h seconds, at s in [0, 1]:
// component by component, not normalised.
Quat cubic_hermite(const Quat& p0, const Quat& m0, const Quat& p1, const Quat& m1, double h,
                   double s) {
  const double h00 = 2 * s * s * s - 3 * s * s + 1, h10 = s * s * s - 2 * s * s + s;
  const double h01 = -2 * s * s * s + 3 * s * s, h11 = s * s * s - s * s;
  Quat q{};
  for (int c = 0; c < 4; ++c) {
    q[c] = h00 * p0[c] + h10 * h * m0[c] + h01 * p1[c] + h11 * h * m1[c];
  }
  return q;
}

TEST(Track, SlerpMatchesTheGltfFormula) {
  std::mt19937 rng(11);
  for (int family = 0; family < 5; ++family) {
    for (int pair = 0; pair < 40; ++pair) {
      const Quat q0 = random_unit(rng);
      Quat q1;
      switch (family) {
        case 0: q1 = random_unit(rng); break;
        case 1: q1 = negated(at_angle(q0, std::sqrt(2e-12), rng)); break;
        case 2: q1 = at_angle(q0, std::sqrt(2e-15), rng); break;
        case 3: q1 = at_angle(q0, 1e-8, rng); break;
        default: q1 = q0; break;
      }
      if (family == 1) {
        ASSERT_NEAR(dot(q0, q1), -1.0 + 1e-12, 1e-13);
      }
      if (family == 2) {
        ASSERT_NEAR(dot(q0, q1), 1.0 - 1e-15, 3e-16);
      }
      const Built b = prepare_and_build(track_specs("q", ValueType::quat, {{0.5, q0}, {2.0, q1}}),
                                        ValueType::quat);
      for (int j = 0; j <= 24; ++j) {
        const double s = j / 24.0;
        const double t = 0.5 + 1.5 * s;
        // At the second key itself the track is that key as stored (the slerp arrived at the
        // same rotation, −q1 when the arc was flipped).
        const Quat want = j == 24 ? q1 : normalised(gltf_slerp(q0, q1, (t - 0.5) / 1.5));
        expect_near(value(b, t), want, 1e-12,
                    "family " + std::to_string(family) + " pair " + std::to_string(pair) +
                        " s = " + std::to_string(s));
      }
    }
  }
}

// At every key the track is the key as given, normalised: a quaternion within rounding, a
// vector exactly; a quaternion track's rotation is continuous across a key whose shorter arc
// flips its sign, though the components jump there.
TEST(Track, KeysExactAndFlippedKeysContinuous) {
  std::mt19937 rng(5);
  std::vector<TrackKey> keys;
  Quat q = random_unit(rng);
  for (int k = 0; k < 6; ++k) {
    // Every other key on the far side (q · q_next < 0), and not of unit length as stored.
    const Quat next = at_angle(q, 0.7, rng);
    Quat stored = k % 2 == 1 ? negated(q) : q;
    for (double& c : stored) c *= 1.0 + 0.5 * k;
    keys.push_back({0.25 + 0.6 * k, stored});
    q = next;
  }
  const Built b = prepare_and_build(track_specs("q", ValueType::quat, keys), ValueType::quat);
  for (std::size_t k = 0; k < keys.size(); ++k) {
    expect_near(value(b, keys[k].t), normalised(keys[k].v), 1e-15, "key " + std::to_string(k));
    if (k == 0) continue;
    Quat left{};
    for (int c = 0; c < 4; ++c) left[c] = b.channels[c].evaluate_left(keys[k].t).value;
    left = normalised(left);
    const Quat right = value(b, keys[k].t);
    EXPECT_NEAR(std::abs(dot(left, right)), 1.0, 1e-12) << "key " << k;
    // The stored keys alternate sides: the components jump (the arc arrives at −q).
    EXPECT_NEAR(dot(left, right), -1.0, 1e-12) << "key " << k;
    // Between keys, the shorter arc between the normalised keys.
    const double tm = keys[k - 1].t + 0.3 * (keys[k].t - keys[k - 1].t);
    expect_near(value(b, tm),
                normalised(gltf_slerp(normalised(keys[k - 1].v), normalised(keys[k].v), 0.3)),
                1e-12, "between keys " + std::to_string(k - 1) + " and " + std::to_string(k));
  }

  std::vector<TrackKey> vkeys = {
      {0.1, {1.5, -2.25, 0.1, 0}}, {0.7, {3.0, 1e-7, -4.0, 0}}, {1.9, {-0.3, 2.0, 2.0, 0}}};
  vkeys[1].interp = Interp::bezier;
  const Built v = prepare_and_build(track_specs("p", ValueType::vec3, vkeys), ValueType::vec3);
  for (const TrackKey& k : vkeys) {
    const glm::dvec4 got = evaluate_track(v.channels, v.track, k.t);
    for (int c = 0; c < 3; ++c) EXPECT_EQ(got[c], k.v[c]);
    EXPECT_EQ(got.w, 0.0);
  }
}

// A wrapped quaternion track's closing segment (last key → first key one period later) takes
// the shorter arc as well.
TEST(Track, WrappedClosingSegmentTakesTheShorterArc) {
  std::mt19937 rng(8);
  const Quat q0 = random_unit(rng);
  const Quat q1 = at_angle(q0, 1.1, rng);
  const Quat q2 = negated(at_angle(q0, 0.4, rng));  // the far side of q0
  std::vector<ChannelSpec> specs =
      track_specs("q", ValueType::quat, {{0.0, q0}, {1.0, q1}, {2.5, q2}});
  for (ChannelSpec& s : specs) {
    s.wrap = true;
    s.period = 4.0;
  }
  const Built b = prepare_and_build(specs, ValueType::quat);
  for (const double s : {0.0, 0.2, 0.5, 0.9}) {
    expect_near(value(b, 2.5 + 1.5 * s), normalised(gltf_slerp(q2, q0, s)), 1e-12,
                "closing segment s = " + std::to_string(s));
  }
  Quat left{};
  for (int c = 0; c < 4; ++c) left[c] = b.channels[c].evaluate_left(4.0).value;
  EXPECT_NEAR(std::abs(dot(normalised(left), value(b, 0.0))), 1.0, 1e-12);
}

// hermite interpolates the components by the cubic Hermite basis, then normalises; held holds.
TEST(Track, HermiteAndHeldQuaternions) {
  const Quat q0 = normalised({0.1, 0.7, -0.2, 0.6});
  const Quat q1 = normalised({0.5, 0.1, 0.3, 0.8});
  const Quat m0 = {0.4, -0.3, 0.2, 0.1}, m1 = {-0.2, 0.5, 0.1, -0.3};
  std::vector<ChannelSpec> specs =
      track_specs("q", ValueType::quat, {{1.0, q0, Interp::hermite}, {3.0, q1, Interp::hermite}});
  for (int c = 0; c < 4; ++c) {
    Key& a = specs[c].keys[0];
    Key& z = specs[c].keys[1];
    a.out = {TangentRule::given, m0[c], std::nullopt};
    z.in = {TangentRule::given, m1[c], std::nullopt};
  }
  const Built b = prepare_and_build(specs, ValueType::quat);
  const double h = 2.0;
  for (int j = 0; j <= 20; ++j) {
    const double s = j / 20.0;
    expect_near(value(b, 1.0 + h * s), normalised(cubic_hermite(q0, m0, q1, m1, h, s)), 1e-13,
                "s = " + std::to_string(s));
  }

  const Quat k0 = {0.0, 0.0, 2.0, 0.0}, k1 = {0.3, 0.4, 0.5, 0.6};
  const Built held = prepare_and_build(
      track_specs("q", ValueType::quat, {{0.0, k0, Interp::held}, {1.0, k1, Interp::held}}),
      ValueType::quat);
  for (const double t : {-1.0, 0.0, 0.3, 0.999}) {
    expect_near(value(held, t), {0.0, 0.0, 1.0, 0.0}, 0.0, "held t = " + std::to_string(t));
  }
  expect_near(value(held, 1.0), normalised(k1), 1e-15, "held, second key");
}

// Stored key values are kept: a cubic segment between quaternions that are not of unit
// length interpolates them as stored, tangents included, and the result is normalised —
// glTF's CUBICSPLINE rule for rotations, written out here. A slerp after it starts from the
// normalised key; the rotation is continuous across that key though the components jump.
TEST(Track, CubicQuaternionsInterpolateTheStoredValues) {
  const Quat q0 = {0.2, 1.4, -0.4, 1.2};    // length 2
  const Quat q1 = {0.25, 0.05, 0.15, 0.4};  // length 0.5
  const Quat q2 = normalised({-0.3, 0.2, 0.6, 0.7});
  const Quat m0 = {0.4, -0.3, 0.2, 0.1}, m1 = {-0.2, 0.5, 0.1, -0.3};
  std::vector<ChannelSpec> specs = track_specs(
      "q", ValueType::quat,
      {{0.0, q0, Interp::hermite}, {2.0, q1, Interp::linear}, {3.0, q2, Interp::linear}});
  for (int c = 0; c < 4; ++c) {
    specs[c].keys[0].out = {TangentRule::given, m0[c], std::nullopt};
    specs[c].keys[1].in = {TangentRule::given, m1[c], std::nullopt};
  }
  const Built b = prepare_and_build(specs, ValueType::quat);
  const double h = 2.0;
  for (int j = 0; j < 20; ++j) {
    const double s = j / 20.0;
    expect_near(value(b, h * s), normalised(cubic_hermite(q0, m0, q1, m1, h, s)), 1e-13,
                "s = " + std::to_string(s));
  }
  // The cubic reaches the stored q1 (its components, before normalisation), the slerp leaves
  // from q1 normalised: the same rotation on both sides.
  const double t1 = 2.0;
  for (int c = 0; c < 4; ++c) {
    EXPECT_NEAR(b.channels[c].evaluate_left(t1).value, q1[c], 1e-15) << c;
    EXPECT_NEAR(b.channels[c].value(t1), normalised(q1)[c], 1e-15) << c;
  }
  expect_near(value(b, t1), normalised(q1), 1e-15, "at the key");
  for (const double s : {0.25, 0.5, 0.75}) {
    expect_near(value(b, t1 + s), gltf_slerp(normalised(q1), q2, s), 1e-12,
                "slerp s = " + std::to_string(s));
  }
}

// A vec3 track is its three component channels, each exactly as a scalar channel with the
// same keys built on its own.
TEST(Track, Vec3IsThreeScalarChannels) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> value(-3.0, 3.0);
  const Interp interps[] = {Interp::bezier, Interp::linear, Interp::hermite,
                            Interp::held,   Interp::quad,   Interp::bezier};
  std::vector<TrackKey> keys;
  for (int k = 0; k < 6; ++k) {
    keys.push_back(
        {0.4 * k + 0.1 * (k % 2), {value(rng), value(rng), value(rng), 0.0}, interps[k]});
  }
  const Built b = prepare_and_build(track_specs("p", ValueType::vec3, keys), ValueType::vec3);
  for (int c = 0; c < 3; ++c) {
    ChannelSpec s;
    s.name = "alone";
    for (const TrackKey& k : keys) {
      Key key;
      key.t = k.t;
      key.v = k.v[c];
      key.interp = k.interp;
      s.keys.push_back(key);
    }
    const Channel alone = test_support::build(s);
    for (int j = 0; j <= 300; ++j) {
      const double t = -0.5 + 3.0 * j / 300.0;
      EXPECT_EQ(evaluate_track(b.channels, b.track, t)[c], alone.value(t)) << "t = " << t;
    }
  }
}

// evaluate_rotation: glm::dquat's x, y, z, w are the track's x, y, z, w (glm's constructor
// takes w first); a quarter turn about z turns the x axis into the y axis.
TEST(Track, RotationComponentOrder) {
  const double h = std::sqrt(0.5);
  const Built b = prepare_and_build(
      track_specs("q", ValueType::quat, {{0.0, {0.0, 0.0, h, h}}, {1.0, {0.0, 0.0, h, h}}}),
      ValueType::quat);
  const glm::dquat q = evaluate_rotation(b.channels, b.track, 0.5);
  EXPECT_NEAR(q.x, 0.0, 1e-15);
  EXPECT_NEAR(q.y, 0.0, 1e-15);
  EXPECT_NEAR(q.z, h, 1e-15);
  EXPECT_NEAR(q.w, h, 1e-15);
  const glm::dvec3 turned = q * glm::dvec3(1.0, 0.0, 0.0);
  EXPECT_NEAR(turned.x, 0.0, 1e-15);
  EXPECT_NEAR(turned.y, 1.0, 1e-15);
  EXPECT_NEAR(turned.z, 0.0, 1e-15);

  const Built asym = prepare_and_build(
      track_specs("q", ValueType::quat, {{0.0, {0.1, 0.2, 0.3, 0.9}}}), ValueType::quat);
  const glm::dquat r = evaluate_rotation(asym.channels, asym.track, 0.0);
  const Quat want = normalised({0.1, 0.2, 0.3, 0.9});
  EXPECT_NEAR(r.x, want[0], 1e-15);
  EXPECT_NEAR(r.y, want[1], 1e-15);
  EXPECT_NEAR(r.z, want[2], 1e-15);
  EXPECT_NEAR(r.w, want[3], 1e-15);
}

// A slerp component channel built directly: θ(s) = (θ0 sin((1 − s)Ω) + θ1 sin(sΩ))/sin Ω,
// written out here, at arcs from 1e-8 to near π, its slope and curvature against central
// finite differences, the keys exact, and Ω = 0 the straight line.
Channel slerp_channel(double t0, double v0, double t1, double v1, double arc) {
  ChannelSpec s;
  s.name = "slerp";
  Key a, b;
  a.t = t0;
  a.v = v0;
  a.interp = Interp::slerp;
  a.arc = arc;
  b.t = t1;
  b.v = v1;
  s.keys = {a, b};
  return test_support::build(s);
}

TEST(Track, SlerpSegmentFormulaAndDerivatives) {
  const double v0 = 0.37, v1 = -0.81, t0 = 0.5, t1 = 2.5, h = t1 - t0;
  for (const double arc : {1e-8, 1e-4, 0.3, 1.2, std::numbers::pi / 2, std::numbers::pi - 1e-6}) {
    const Channel c = slerp_channel(t0, v0, t1, v1, arc);
    EXPECT_EQ(c.value(t0), v0);
    EXPECT_EQ(c.value(t1), v1);
    for (int j = 1; j < 40; ++j) {
      const double s = j / 40.0, t = t0 + h * s;
      const double want = (v0 * std::sin((1 - s) * arc) + v1 * std::sin(s * arc)) / std::sin(arc);
      const Evaluation e = c.evaluate(t);
      ASSERT_EQ(c.segments().size(), 1u);
      EXPECT_EQ(c.segments()[0].kind, SegmentKind::slerp);
      EXPECT_EQ(evaluate_segment(c.segments()[0], t).value, e.value);
      // Near π the weights are ~1/sin Ω ≈ 1e6 and sin Ω itself is known to ~1e-10 relative.
      const double tol = arc > 3.0 ? 1e-8 * std::abs(want) : 1e-14 * (1 + std::abs(want));
      EXPECT_NEAR(e.value, want, tol) << "arc " << arc << " s " << s;
      // Central differences of the exact formula's values (step 1e-5 of the interval).
      const double d = 1e-5 * h;
      const double up = c.value(t + d), down = c.value(t - d);
      const double slope = (up - down) / (2 * d);
      const double curvature = (up - 2 * e.value + down) / (d * d);
      const double scale = arc > 3.0 ? std::abs(want) + 1 : 1.0;
      EXPECT_NEAR(e.slope, slope, 1e-7 * scale) << "arc " << arc << " s " << s;
      EXPECT_NEAR(e.curvature, curvature, 2e-3 * scale) << "arc " << arc << " s " << s;
      // d²θ/dt² = −(Ω/h)² θ exactly.
      EXPECT_NEAR(e.curvature, -arc * arc / (h * h) * e.value, 1e-12 * scale);
      EXPECT_FALSE(std::isnan(e.value) || std::isnan(e.slope) || std::isnan(e.curvature));
    }
  }
  const Channel straight = slerp_channel(t0, v0, t1, v1, 0.0);
  for (int j = 0; j <= 10; ++j) {
    const double s = j / 10.0;
    EXPECT_NEAR(straight.value(t0 + h * s), (1 - s) * v0 + s * v1, 1e-15);
    EXPECT_NEAR(straight.evaluate(t0 + h * s).slope, (v1 - v0) / h, 1e-14);
  }
}

TEST(Track, SlerpArcOutsideItsRangeIsRefused) {
  for (const double arc : {-0.1, 3.1415926535, 4.0, std::nan("")}) {
    ChannelSpec s;
    s.name = "slerp";
    Key a, b;
    a.interp = Interp::slerp;
    a.arc = arc;
    b.t = 1.0;
    s.keys = {a, b};
    const ChannelBuild built = Channel::build(s);
    ASSERT_FALSE(built.ok()) << arc;
    EXPECT_EQ(built.errors[0].where, "/keys/0/arc");
  }
}

// prepare_tracks' errors, located as "/channels/K/…" with K the spec index, each of its kind.
TEST(Track, PrepareErrorsAreLocated) {
  const Quat q = {0.0, 0.0, 0.0, 1.0};
  std::vector<ChannelSpec> specs;
  ChannelSpec scalar;
  scalar.name = "before";
  scalar.keys = {Key{}};
  specs.push_back(scalar);
  for (ChannelSpec& s :
       track_specs("q", ValueType::quat, {{0.0, q}, {1.0, {0, 0, 0, 0}}, {2.0, q}})) {
    specs.push_back(s);
  }
  const std::vector<Track> tracks{{"q", ValueType::quat, 1}};
  {
    std::vector<ChannelSpec> copy = specs;
    const std::vector<SpecError> e = prepare_tracks(copy, tracks);
    ASSERT_EQ(e.size(), 1u);
    EXPECT_EQ(e[0].where, "/channels/1/keys/1/v");
    EXPECT_EQ(e[0].kind, ErrorKind::range);
    EXPECT_NE(e[0].message.find("a quaternion key of zero length"), std::string::npos);
  }
  {
    std::vector<ChannelSpec> copy = specs;
    for (int c = 0; c < 4; ++c) copy[1 + c].keys[1].v = 0.5;
    copy[1 + 2].keys[2].t = 2.5;  // q.z's third key at another time
    const std::vector<SpecError> e = prepare_tracks(copy, tracks);
    ASSERT_EQ(e.size(), 1u);
    EXPECT_EQ(e[0].where, "/channels/3/keys/2/t");
    EXPECT_EQ(e[0].kind, ErrorKind::mismatch);
    EXPECT_NE(e[0].message.find("q.z"), std::string::npos);
  }
  {
    std::vector<ChannelSpec> copy = specs;
    for (int c = 0; c < 4; ++c) {
      copy[1 + c].keys[1].v = 0.5;
      copy[1 + c].pre = Extrapolation::linear;
      copy[1 + c].post = Extrapolation::cycle_offset;
    }
    const std::vector<SpecError> e = prepare_tracks(copy, tracks);
    ASSERT_EQ(e.size(), 2u);
    EXPECT_EQ(e[0].where, "/channels/1/pre");
    EXPECT_EQ(e[1].where, "/channels/1/post");
    for (const SpecError& x : e) {
      EXPECT_EQ(x.kind, ErrorKind::conflict);
      EXPECT_NE(x.message.find("a quaternion track cannot extrapolate linearly; use hold, "
                               "cycle or oscillate"),
                std::string::npos);
    }
  }
  {
    std::vector<ChannelSpec> copy = specs;
    for (int c = 0; c < 4; ++c) copy[1 + c].keys[1].v = 0.5;
    copy[1 + 3].keys[0].v_in = 1.0;
    const std::vector<SpecError> e = prepare_tracks(copy, tracks);
    ASSERT_EQ(e.size(), 1u);
    EXPECT_EQ(e[0].where, "/channels/4/keys/0/v_in");
    EXPECT_EQ(e[0].kind, ErrorKind::mismatch);
  }
  {
    std::vector<ChannelSpec> copy = specs;
    const std::vector<Track> beyond{{"q", ValueType::quat, 3}};
    const std::vector<SpecError> e = prepare_tracks(copy, beyond);
    ASSERT_EQ(e.size(), 1u);
    EXPECT_EQ(e[0].where, "/channels/3");
    EXPECT_EQ(e[0].kind, ErrorKind::missing);
  }
}

TEST(Track, Names) {
  EXPECT_EQ(component_name("arm", 0), "arm.x");
  EXPECT_EQ(component_name("arm", 3), "arm.w");
  for (const ValueType t :
       {ValueType::scalar, ValueType::vec2, ValueType::vec3, ValueType::vec4, ValueType::quat}) {
    EXPECT_EQ(parse_value_type(to_string(t)), t);
  }
  EXPECT_EQ(to_string(ValueType::scalar), "float");
  EXPECT_FALSE(parse_value_type("quaternion").has_value());
  EXPECT_EQ(component_count(ValueType::vec2), 2u);
  EXPECT_EQ(component_count(ValueType::quat), 4u);
  EXPECT_EQ(to_string(Interp::slerp), "slerp");
  EXPECT_FALSE(parse_interp("slerp").has_value());
  EXPECT_FALSE(is_easing(Interp::slerp));
}

}  // namespace
}  // namespace animcurve
