// Blender's automatic F-curve handles (BKE_fcurve_handles_recalc with BKE_nurb_handle_calc for
// F-curves and, for continuous-acceleration smoothing, BKE_nurb_handle_smooth_fcurve),
// reimplemented in double precision on our keys.
//
// Blender works in frames; every rule below is invariant under scaling time (handle widths are
// fractions of key intervals, slopes ratios of value to time), so seconds give the same curve.
//
// 1. Each key with an automatic side gets the direction
//      tvec = (p3 − p2)/dx_b + (p2 − p1)/dx_a        (chords divided by their time spans)
//    i.e. the slope is the mean of the two chord slopes. Without smoothing the handle widths
//    are dx_a/2.5614 and dx_b/2.5614, each span first limited to 5× the other; with
//    continuous-acceleration smoothing they are a third of the interval. A first or last key
//    without a neighbour mirrors the one it has (p1 = 2 p2 − p3).
// 2. Auto-clamped sides with neighbours on both sides: flat at an extreme (or a plateau, and the
//    key is then locked for smoothing); otherwise a handle that would pass the neighbouring
//    key's value is cut to it, and the other handle realigned with it.
// 3. Open channels: a key with automatic handles on both sides that is the first (last) key is
//    flat when the extrapolation on that side is hold (Blender's constant extrapolation).
//    Cyclic channels (Blender's Cycles modifier) take the neighbours across the cycle when the
//    first and last keys have automatic handles on both sides; when auto-clamping locked either
//    end, both ends are made flat so the seam stays symmetric.
// 4. Smoothing: each run of consecutive freely movable automatic keys (bounded by the curve's
//    ends or by other keys) is solved at once for second-derivative continuity at its inner
//    keys, a tridiagonal system in the handle heights; the bounding keys are either fixed
//    (their handle enters the system) or, for vector sides and free automatic curve ends,
//    zero-acceleration conditions. Auto-clamped keys limit their handle heights so they neither
//    reverse nor overshoot their neighbours; the solve locks violators and releases them when
//    they pull back inside (at most twice each). A fully automatic cyclic curve is solved as
//    one cyclic system.
#include "tangents.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <optional>
#include <vector>

#include <glm/vec2.hpp>

#include <animcurve/engine/tridiagonal.hpp>

namespace animcurve::detail {
namespace {

// Blender's handle types as far as the handle calculation distinguishes them.
enum class Handle : unsigned char {
  fixed,      // free / aligned / anything set by another rule
  vector,     // HD_VECT: a third of the chord to the neighbour
  automatic,  // HD_AUTO
  clamped,    // HD_AUTO_ANIM
};

bool is_auto(Handle h) { return h == Handle::automatic || h == Handle::clamped; }

Handle handle_type(TangentRule r) {
  switch (r) {
    case TangentRule::automatic: return Handle::automatic;
    case TangentRule::auto_clamped: return Handle::clamped;
    case TangentRule::linear: return Handle::vector;
    default: return Handle::fixed;
  }
}

// A key as Blender's BezTriple: the key point, the two handle points and the handle types.
struct Bez {
  glm::dvec2 key{0.0}, left{0.0}, right{0.0};
  Handle h1 = Handle::fixed, h2 = Handle::fixed;
  bool locked = false;    // auto_handle_type != HD_AUTOTYPE_NORMAL
  bool left_set = false;  // written by the handle calculation
  bool right_set = false;
};

bool both_auto(const Bez& b) { return is_auto(b.h1) && is_auto(b.h2); }
bool free_auto(const Bez& b) { return both_auto(b) && !b.locked; }

// BKE_nurb_handle_calc for an F-curve: the automatic and vector handles of b from its
// neighbours' key points.
void calc_handles(Bez& b, std::optional<glm::dvec2> prev, std::optional<glm::dvec2> next,
                  bool smoothing) {
  b.locked = false;
  if (b.h1 == Handle::fixed && b.h2 == Handle::fixed) return;

  const glm::dvec2 p2 = b.key;
  const glm::dvec2 p1 = prev ? *prev : 2.0 * p2 - *next;
  const glm::dvec2 p3 = next ? *next : 2.0 * p2 - p1;
  const glm::dvec2 dvec_a = p2 - p1, dvec_b = p3 - p2;
  double len_a = dvec_a.x, len_b = dvec_b.x;
  if (len_a == 0.0) len_a = 1.0;
  if (len_b == 0.0) len_b = 1.0;

  if (is_auto(b.h1) || is_auto(b.h2)) {
    const glm::dvec2 tvec = dvec_b / len_b + dvec_a / len_a;
    // Smoothing forces handle widths of a third of the interval (tvec.x = 2).
    const double len = smoothing ? 6.0 : tvec.x * 2.5614;
    if (len != 0.0) {
      if (!smoothing) {
        if (len_a > 5.0 * len_b) len_a = 5.0 * len_b;
        if (len_b > 5.0 * len_a) len_b = 5.0 * len_a;
      }
      bool left_violate = false, right_violate = false;
      const bool both = prev && next;
      const double ydiff1 = both ? prev->y - p2.y : 0.0;
      const double ydiff2 = both ? next->y - p2.y : 0.0;
      const bool extreme = (ydiff1 <= 0.0 && ydiff2 <= 0.0) || (ydiff1 >= 0.0 && ydiff2 >= 0.0);
      if (is_auto(b.h1)) {
        b.left = p2 - tvec * (len_a / len);
        b.left_set = true;
        if (b.h1 == Handle::clamped && both) {
          if (extreme) {
            b.left.y = p2.y;
            b.locked = true;
          } else if (ydiff1 <= 0.0 ? prev->y > b.left.y : prev->y < b.left.y) {
            b.left.y = prev->y;
            left_violate = true;
          }
        }
      }
      if (is_auto(b.h2)) {
        b.right = p2 + tvec * (len_b / len);
        b.right_set = true;
        if (b.h2 == Handle::clamped && both) {
          if (extreme) {
            b.right.y = p2.y;
            b.locked = true;
          } else if (ydiff1 <= 0.0 ? next->y < b.right.y : next->y > b.right.y) {
            b.right.y = next->y;
            right_violate = true;
          }
        }
      }
      // Realign: the other handle takes the slope of the cut one (the left one if both were).
      if (left_violate || right_violate) {
        const double h1_x = b.left.x - p2.x;
        const double h2_x = p2.x - b.right.x;
        if (left_violate) {
          b.right.y = p2.y + ((p2.y - b.left.y) / h1_x) * h2_x;
        } else {
          b.left.y = p2.y + ((p2.y - b.right.y) / h2_x) * h1_x;
        }
      }
    }
  }
  if (b.h1 == Handle::vector) {
    b.left = p2 - dvec_a / 3.0;
    b.left_set = true;
  }
  if (b.h2 == Handle::vector) {
    b.right = p2 + dvec_b / 3.0;
    b.right_set = true;
  }
}

// --- Continuous-acceleration smoothing (BKE_nurb_handle_smooth_fcurve) ---
//
// h[i] is the height of key i's right handle above the key; its left handle is at −h[i]/l[i]
// with l[i] = dx[i+1]/dx[i], which keeps the slope continuous. The rows:
//   inner:             l_i² h_{i−1} + 2(l_i + 1) h_i + h_{i+1}/l_{i+1} = dy_i l_i² + dy_{i+1}
//   free first end:    2 h_0 + h_1/l_1 = dy_1
//   free last end:     l² h_{n−2} + 2 l h_{n−1} = dy_{n−1} l²
//   fixed end:         h = that handle's height

struct System {
  std::vector<double> a, b, c, d;
};

void eq_continuous(System& s, const std::vector<double>& dy, const std::vector<double>& l,
                   std::size_t i) {
  s.a[i] = l[i] * l[i];
  s.b[i] = 2.0 * (l[i] + 1.0);
  s.c[i] = 1.0 / l[i + 1];
  s.d[i] = dy[i] * l[i] * l[i] + dy[i + 1];
}

void eq_noaccel_right(System& s, const std::vector<double>& dy, const std::vector<double>& l,
                      std::size_t i) {
  s.a[i] = 0.0;
  s.b[i] = 2.0;
  s.c[i] = 1.0 / l[i + 1];
  s.d[i] = dy[i + 1];
}

void eq_noaccel_left(System& s, const std::vector<double>& dy, const std::vector<double>& l,
                     std::size_t i) {
  s.a[i] = l[i] * l[i];
  s.b[i] = 2.0 * l[i];
  s.c[i] = 0.0;
  s.d[i] = dy[i] * l[i] * l[i];
}

void lock_unknown(System& s, std::size_t i, double value) {
  s.a[i] = s.c[i] = 0.0;
  s.b[i] = 1.0;
  s.d[i] = value;
}

// Auto-clamped keys: their own handle does not reverse, the adjacent one does not overshoot.
void clamp_range(std::vector<double>& hmax, std::vector<double>& hmin, std::size_t i, double dy,
                 bool clamped) {
  if (!clamped) return;
  if (dy > 0.0) {
    hmax[i] = std::min(hmax[i], dy);
    hmin[i] = 0.0;
  } else if (dy < 0.0) {
    hmax[i] = 0.0;
    hmin[i] = std::max(hmin[i], dy);
  } else {
    hmax[i] = hmin[i] = 0.0;
  }
}

bool solve(const System& s, std::vector<double>& h, std::size_t n, bool cyclic) {
  const std::span<const double> a(s.a.data(), n), b(s.b.data(), n), c(s.c.data(), n);
  std::vector<glm::dvec2> rhs(n);
  for (std::size_t i = 0; i < n; ++i) rhs[i] = {s.d[i], 0.0};
  const std::vector<glm::dvec2> x =
      cyclic ? solve_cyclic_tridiagonal(a, b, c, rhs) : solve_tridiagonal(a, b, c, rhs);
  if (x.size() != n) return false;
  for (std::size_t i = 0; i < n; ++i) {
    if (!std::isfinite(x[i].x)) return false;
    h[i] = x[i].x;
  }
  return true;
}

// Solves the system with every h[i] kept within [hmin[i], hmax[i]]: violators are locked at
// the bound they crossed (first only those whose bound is not zero, if there are any) and
// released again, at most twice each, when the equations pull them back inside.
bool solve_with_limits(System s, std::vector<double>& h, const std::vector<double>& hmin,
                       const std::vector<double>& hmax, std::size_t n) {
  const System s0 = s;
  const bool cyclic = s.a[0] != 0.0 || s.c[n - 1] != 0.0;
  std::vector<char> locked(n, 0), unlocks(n, 0);
  bool overshoot = false, unlocked = false;
  std::size_t guard = 0;
  do {
    if (!solve(s, h, n, cyclic)) return false;
    bool all = false, any_locked = false;
    overshoot = unlocked = false;
    do {
      for (std::size_t i = 0; i < n; ++i) {
        if (h[i] >= hmin[i] && h[i] <= hmax[i]) continue;
        overshoot = true;
        const double target = h[i] > hmax[i] ? hmax[i] : hmin[i];
        if (target != 0.0 || all) {
          locked[i] = 1;
          lock_unknown(s, i, target);
          any_locked = true;
        }
      }
      all = true;
    } while (overshoot && !any_locked);

    if (!any_locked) {
      for (std::size_t i = 0; i < n; ++i) {
        if (!locked[i] || unlocks[i] >= 2) continue;
        const double prev = h[(i + n - 1) % n], next = h[(i + 1) % n];
        const double state = s0.a[i] * prev + s0.b[i] * h[i] + s0.c[i] * next - s0.d[i];
        const double relax = -state * s0.b[i];
        if ((relax > 0.0 && h[i] < hmax[i]) || (relax < 0.0 && h[i] > hmin[i])) {
          s.a[i] = s0.a[i], s.b[i] = s0.b[i], s.c[i] = s0.c[i], s.d[i] = s0.d[i];
          locked[i] = 0;
          ++unlocks[i];
          unlocked = true;
        }
      }
    }
  } while ((overshoot || unlocked) && ++guard < 8 * n + 16);
  return true;
}

// Writes a smoothed handle height to an automatic or vector side; at a curve end the other
// side, when automatic or vector too, mirrors it.
void output_handle(Bez& b, bool right, double dy, bool endpoint) {
  const Handle hr = right ? b.h2 : b.h1;
  const Handle hm = right ? b.h1 : b.h2;
  if (hr == Handle::fixed) return;
  glm::dvec2& side = right ? b.right : b.left;
  glm::dvec2& other = right ? b.left : b.right;
  side.y = b.key.y + dy;
  (right ? b.right_set : b.left_set) = true;
  if (endpoint && hm != Handle::fixed) {
    other = 2.0 * b.key - side;
    (right ? b.left_set : b.right_set) = true;
  }
}

bool solve_end(const Bez& b, Handle h, bool end) {
  return h == Handle::vector || (end && is_auto(h) && !b.locked);
}

// A fixed handle at a run's end whose width is not a third of the interval: scaled to fit the
// interval if needed, and the correction of the neighbouring row's diagonal.
double handle_adjustment(glm::dvec2& hsize, double dx) {
  const double fac = dx / (hsize.x + dx / 3.0);
  if (fac < 1.0) hsize *= fac;
  return 1.0 - 3.0 * hsize.x / dx;
}

void smooth_run(std::vector<Bez>& bez, std::size_t start, std::size_t count, bool cycle) {
  const std::size_t total = bez.size();
  if (count < 2) return;
  const bool full_cycle = start == 0 && count == total && cycle;
  Bez& first = bez[start];
  Bez& last = bez[start + count > total ? start + count - total : start + count - 1];
  bool solve_first = solve_end(first, first.h2, start == 0);
  bool solve_last = solve_end(last, last.h1, start + count == total);
  if (count == 2 && !full_cycle && solve_first == solve_last) return;

  const double nan = std::numeric_limits<double>::quiet_NaN();
  std::vector<double> dx(count, nan), dy(count, nan), l(count, 1.0), h(count, 0.0);
  for (std::size_t i = 1, j = start + 1; i < count; ++i, ++j) {
    dx[i] = bez[j].key.x - bez[j - 1].key.x;
    dy[i] = bez[j].key.y - bez[j - 1].key.y;
    if (cycle && j == total - 1) j = 0;
  }
  if (full_cycle) {
    dx[0] = dx[count - 1];
    dy[0] = dy[count - 1];
    l[0] = l[count - 1] = dx[1] / dx[0];
  }
  for (std::size_t i = 1; i + 1 < count; ++i) l[i] = dx[i + 1] / dx[i];

  std::vector<double> hmax(count, std::numeric_limits<double>::max());
  std::vector<double> hmin(count, -std::numeric_limits<double>::max());
  bool clamped_prev = false;
  bool clamped_cur = first.h1 == Handle::clamped || first.h2 == Handle::clamped;
  for (std::size_t i = 1, j = start + 1; i < count; ++i, ++j) {
    clamped_prev = clamped_cur;
    clamped_cur = bez[j].h1 == Handle::clamped || bez[j].h2 == Handle::clamped;
    if (cycle && j == total - 1) {
      j = 0;
      clamped_cur = clamped_cur || bez[0].h1 == Handle::clamped || bez[0].h2 == Handle::clamped;
    }
    clamp_range(hmax, hmin, i - 1, dy[i], clamped_prev);
    clamp_range(hmax, hmin, i, dy[i] * l[i], clamped_cur);
  }

  System s{std::vector<double>(count, 0.0), std::vector<double>(count, 0.0),
           std::vector<double>(count, 0.0), std::vector<double>(count, 0.0)};
  std::size_t solve_count = count;
  double first_adj = 0.0, last_adj = 0.0;
  if (full_cycle) {
    solve_count = count - 1;
    hmin[0] = std::max(hmin[0], hmin[solve_count]);
    hmax[0] = std::min(hmax[0], hmax[solve_count]);
    solve_first = solve_last = true;
    eq_continuous(s, dy, l, 0);
  } else {
    if (!solve_first) {
      glm::dvec2 size = first.right - first.key;
      first_adj = handle_adjustment(size, dx[1]);
      lock_unknown(s, 0, size.y);
    } else {
      eq_noaccel_right(s, dy, l, 0);
    }
    if (!solve_last) {
      glm::dvec2 size = last.key - last.left;
      last_adj = handle_adjustment(size, dx[count - 1]);
      lock_unknown(s, count - 1, size.y);
    } else {
      eq_noaccel_left(s, dy, l, count - 1);
    }
  }
  for (std::size_t i = 1; i + 1 < count; ++i) eq_continuous(s, dy, l, i);
  if (!full_cycle) {
    if (count > 2 || solve_last) s.b[1] += l[1] * first_adj;
    if (count > 2 || solve_first) s.b[count - 2] += last_adj;
  }

  if (!solve_with_limits(s, h, hmin, hmax, solve_count)) return;
  if (full_cycle) h[count - 1] = h[0];
  for (std::size_t i = 1, j = start + 1; i + 1 < count; ++i, ++j) {
    const bool end = j == total - 1;
    output_handle(bez[j], false, -h[i] / l[i], end);
    if (end) j = 0;
    output_handle(bez[j], true, h[i], end);
  }
  if (solve_first) output_handle(first, true, h[0], start == 0);
  if (solve_last) {
    output_handle(last, false, -h[count - 1] / l[count - 1], start + count == total);
  }
}

void smooth(std::vector<Bez>& bez, bool cyclic) {
  const std::size_t total = bez.size();
  cyclic = cyclic && free_auto(bez[0]) && free_auto(bez[total - 1]);
  std::size_t search_base = 0;
  if (cyclic) {
    for (std::size_t i = 1; i + 1 < total; ++i) {
      if (!free_auto(bez[i])) {
        search_base = i;
        break;
      }
    }
    if (search_base == 0) {
      smooth_run(bez, 0, total, true);
      return;
    }
  }
  std::size_t start = search_base, count = 1;
  for (std::size_t i = 1, j = start + 1; i < total; ++i, ++j) {
    if (j == total - 1 && cyclic) j = 0;
    if (!free_auto(bez[j])) {
      smooth_run(bez, start, count + 1, cyclic);
      start = j;
      count = 1;
    } else {
      ++count;
    }
  }
  if (count > 1) smooth_run(bez, start, count, cyclic);
}

ResolvedTangent tangent_of(const glm::dvec2& key, const glm::dvec2& handle,
                           const ResolvedTangent& fallback) {
  const double width = std::abs(handle.x - key.x);
  if (!(width > 0.0) || !std::isfinite(width)) return fallback;
  const double slope = (handle.y - key.y) / (handle.x - key.x);
  return std::isfinite(slope) ? ResolvedTangent{slope, width} : fallback;
}

}  // namespace

void blender_auto_handles(const TangentInput& in, std::vector<ResolvedKey>& out) {
  const std::size_t n = in.keys.size();
  if (n == 0 || out.size() != n) return;
  bool any = false;
  for (const Key& k : in.keys) {
    any = any || is_auto(handle_type(k.in.rule)) || is_auto(handle_type(k.out.rule));
  }
  if (!any) return;

  // Blender's F-curve: a cyclic curve's first and last keys are the same phase point. A
  // wrapped channel without its closing key gets it back, as key 0 one period later.
  const double span = in.keys[n - 1].t - in.keys[0].t;
  const bool closing_included =
      in.cyclic && n >= 2 &&
      std::abs(span - in.period) <= 1e-9 * std::max({1.0, std::abs(span), std::abs(in.period)});
  const bool add_closing = in.cyclic && !closing_included;
  if (!in.cyclic && n < 2) return;
  if (add_closing && !(in.period > 0.0)) return;

  std::vector<Bez> bez(n + (add_closing ? 1 : 0));
  for (std::size_t i = 0; i < n; ++i) {
    const Key& k = in.keys[i];
    Bez& b = bez[i];
    b.key = {k.t, k.v};
    b.h1 = handle_type(k.in.rule);
    b.h2 = handle_type(k.out.rule);
    b.left = b.key - out[i].in.width * glm::dvec2(1.0, out[i].in.slope);
    b.right = b.key + out[i].out.width * glm::dvec2(1.0, out[i].out.slope);
  }
  if (add_closing) {
    const glm::dvec2 shift{in.period, in.value_shift};
    Bez& c = bez[n];
    c = bez[0];
    c.key += shift, c.left += shift, c.right += shift;
  }
  const std::size_t total = bez.size();
  Bez& first = bez[0];
  Bez& last = bez[total - 1];
  const glm::dvec2 cycle_shift = last.key - first.key;
  const bool cycle = in.cyclic && both_auto(first) && both_auto(last);
  const bool smoothing = in.smoothing == Smoothing::continuous_acceleration;

  for (std::size_t a = 0; a < total; ++a) {
    std::optional<glm::dvec2> prev, next;
    if (a > 0) {
      prev = bez[a - 1].key;
    } else if (cycle) {
      prev = bez[total - 2].key - cycle_shift;
    }
    if (a + 1 < total) {
      next = bez[a + 1].key;
    } else if (cycle) {
      next = bez[1].key + cycle_shift;
    }
    Bez& b = bez[a];
    calc_handles(b, prev, next, smoothing);
    // Flat ends under constant extrapolation. A cyclic channel whose ends are not both fully
    // automatic is not smoothed across the cycle; Blender keeps such a curve's own (constant)
    // extrapolation, so its automatic end is flat too.
    if (both_auto(b) && !cycle && (a == 0 || a + 1 == total)) {
      const bool flat = in.cyclic || (a == 0 ? in.pre : in.post) == Extrapolation::hold;
      if (flat) {
        b.left.y = b.right.y = b.key.y;
        b.left_set = b.right_set = true;
        b.locked = true;
      }
    }
  }
  if (cycle && (first.locked || last.locked)) {
    first.left.y = first.right.y = first.key.y;
    last.left.y = last.right.y = last.key.y;
    first.left_set = first.right_set = last.left_set = last.right_set = true;
    first.locked = last.locked = true;
  }
  if (smoothing) smooth(bez, cycle);

  for (std::size_t i = 0; i < n; ++i) {
    const Key& k = in.keys[i];
    // A wrapped channel's key 0 is entered from the closing key's side.
    const Bez& left_of = (i == 0 && add_closing) ? bez[n] : bez[i];
    const Bez& right_of = bez[i];
    // Automatic sides take Blender's handles; vector sides only where smoothing moved them.
    if (is_auto(left_of.h1) || (smoothing && k.in.rule == TangentRule::linear)) {
      if (left_of.left_set) out[i].in = tangent_of(left_of.key, left_of.left, out[i].in);
    }
    if (is_auto(right_of.h2) || (smoothing && k.out.rule == TangentRule::linear)) {
      if (right_of.right_set) out[i].out = tangent_of(right_of.key, right_of.right, out[i].out);
    }
  }
}

}  // namespace animcurve::detail
