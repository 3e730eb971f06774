// animcurve: keyframe-animation curves — the public API in one include: what a program calls
// to load, build, evaluate, sample and export curves. The seed lecture's helpers that only
// engine/ uses (basis matrices, power and Hermite forms, joint classification, display) are
// in <animcurve/engine/lecture.hpp>, included by name.
#pragma once

#include <animcurve/engine/bezier.hpp>
#include <animcurve/engine/continuity.hpp>
#include <animcurve/engine/tridiagonal.hpp>

#include <animcurve/channels/channel.hpp>
#include <animcurve/channels/channel_spec.hpp>
#include <animcurve/channels/euler.hpp>
#include <animcurve/channels/sampler.hpp>
#include <animcurve/runtime/sampler.hpp>
#include <animcurve/channels/track.hpp>

#include <animcurve/io/gltf.hpp>
#include <animcurve/io/maya_anim.hpp>
#include <animcurve/io/scene.hpp>
