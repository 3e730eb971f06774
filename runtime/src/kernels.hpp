// The Sampler's hot loops (a detail header, not installed). Per block of channels: a vectorised
// check of every cursor piece against the time (and against the next frame's predicted time), then
// — after runtime.cpp's scalar fix-up of the few that left their piece or will leave it next frame
// — the vectorised Horner loop; before them, where a block's channels have different times (t, or t
// mod a period), each channel's time from the call's table of them. kernels.cpp compiles these
// loops once per instruction set (a Kernels table each: portable x86-64, AVX2 + FMA, AVX-512 + FMA)
// and picks one when a sampler is built (SamplerSettings::kernel).
#pragma once

#include <cstddef>
#include <cstdint>
#include <limits>

#include <animcurve/runtime/sampler.hpp>

namespace animcurve::detail {

// The highest polynomial degree of a piece. Degree 7 against 5: 20 % fewer pieces and less memory
// for two more multiply-adds per sample (docs/performance.md).
constexpr int kDegree = 7;
constexpr int kCoefs = kDegree + 1;
// Channels per block of the hot loop: the cursor's arrays for one block stay in L1 between the
// check and the Horner pass.
constexpr std::uint32_t kBlock = 64;
// Normalised local times are clamped to this, so that the piece before or after the keys never
// computes 0 · ∞ far away (x is ≥ 0: the piece before the keys runs backwards).
constexpr float kClampf = 1e38f;
// Samples are clamped to float's finite range: a value whose exact θ lies beyond it (a linear
// extrapolation or cycle-offset far away) is the largest float of its sign, never infinity.
constexpr float kMaxf = std::numeric_limits<float>::max();

// The portable runtime arithmetic, for the compiler's verification of every piece (the AVX2 and
// AVX-512 loops fuse the multiply-adds; the fit tolerance leaves room for that difference of an
// ulp or two).
inline float local_x(double t, double origin, float scale) {
  const float x = static_cast<float>(t - origin) * scale;
  return x < kClampf ? x : kClampf;
}
inline float horner(const float* c, int n, float x) {
  float v = 0.0f;
  for (int k = n - 1; k >= 0; --k) v = v * x + c[k];
  return v;
}
// A sample saturated to float's finite range, as the hot loops store it (an overflow of Horner
// is ±inf, never NaN).
inline float saturate(float v) {
  v = v < kMaxf ? v : kMaxf;
  return v > -kMaxf ? v : -kMaxf;
}

// At its end (x within two float ulps of 1, where x lands for every time that rounds to just before
// the next piece's start: t mod period, a repetition's local time) a piece gives its end value, θ
// there rounded once to float as Channel gives it, instead of a Horner sum of terms anchored at
// the piece's start, which is a rounding or two off (or many, where the start value is much larger
// than the end's). NaN end: the pieces before and after an open channel's keys, which have none.
// The difference from the polynomial there is the slope over 2^−23 of the piece: a negligible part
// of the bound, and the fitter verifies every piece with it.
constexpr float kPinX = 1.0f - 0x1p-23f;
constexpr float kNoPin = 2e38f;  // above every x (kClampf)
inline float pin_end(float v, float x, float end) {
  const float from = end == end ? kPinX : kNoPin;
  return x >= from ? end : v;
}

// What the hot loops read: the cursor's arrays and the block.
struct Block {
  const double* lo;
  const double* hi;
  const float* scale;
  const float* pin;  // the value at the piece's end (pin_end)
  const float* c;    // coefficient k of channel i at c[k * stride + i]
  std::size_t stride;
  std::uint32_t begin, end;
};

// What the check found in a block, a bit per channel (bit j: channel begin + j, j < kBlock).
struct Flags {
  std::uint64_t miss;   // the cursor's piece does not hold the time: refill it first
  std::uint64_t leave;  // it will not hold the predicted time of the next frame: prefetch
};

constexpr std::uint32_t kIndicesSlack = 16;

struct SamplerData;
struct SeekFrame;

// One instruction set's loops.
struct Kernels {
  // Every channel of the block at one shared time u[0] (check) or its own u[i − begin]
  // (check_each) against its cursor piece, and against u + step, the next frame's predicted time.
  Flags (*check)(const Block&, const double* u, double step);
  Flags (*check_each)(const Block&, const double* u, double step);
  // Horner in every channel of the block at u[0] (evaluate) or u[i − begin] (evaluate_each), into
  // out[i − begin], saturated to float's finite range.
  void (*evaluate)(const Block&, const double* u, float* out);
  void (*evaluate_each)(const Block&, const double* u, float* out);
  // For n ≤ kBlock channels: times[j] = table[slot[j]] (each channel's time from its time slot;
  // every slot[j] < size).
  void (*gather)(const std::uint8_t* slot, std::uint32_t n, const double* table, std::uint32_t size,
                 double* times);
  // The channels of count consecutive blocks whose bits are set, as a list: for every bit j of
  // masks[k], lowest first, base + k · kBlock + j into out; returns how many. out has room for
  // count · kBlock + kIndicesSlack (the vector forms store whole registers past the last).
  std::uint32_t (*indices)(const std::uint64_t* masks, std::uint32_t count, std::uint32_t base,
                           std::uint32_t* out);
  // The stateless seek (Sampler::sample without a cursor) of channels [begin, end) into
  // out[i − begin]: per channel its group's time and bucket row from the frame, the entry's piece
  // and forward steps, the piece evaluated where it is stored (its coefficients by a masked load,
  // zero past its count, as in the cursor), with the arithmetic of evaluate. Mapped channels are
  // clipped to the times that map to themselves (the caller redoes those outside them), and a
  // wrapped slot's NaN time (beyond shared_below) gives a finite value the caller replaces.
  void (*seek)(const SamplerData&, const SeekFrame&, std::uint32_t begin, std::uint32_t end,
               float* out);
  const char* name;  // Sampler::kernel()
};

// The x86-64 baseline loops (any CPU).
const Kernels& portable_kernels();
// The loops a SamplerSettings::kernel names: automatic is the best this CPU runs (AVX-512, AVX2,
// portable); a named one the CPU lacks throws std::invalid_argument naming what it lacks.
const Kernels& select_kernels(SamplerKernel kernel);

}  // namespace animcurve::detail
