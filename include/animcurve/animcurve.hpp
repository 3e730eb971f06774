// animcurve: keyframe-animation curves — the whole public API in one include.
#pragma once

#include <animcurve/engine/basis.hpp>
#include <animcurve/engine/bezier.hpp>
#include <animcurve/engine/continuity.hpp>
#include <animcurve/engine/display.hpp>
#include <animcurve/engine/tridiagonal.hpp>

#include <animcurve/channels/channel.hpp>
#include <animcurve/channels/channel_spec.hpp>
#include <animcurve/channels/sampler.hpp>
#include <animcurve/runtime/sampler.hpp>
#include <animcurve/channels/track.hpp>

#include <animcurve/io/gltf.hpp>
#include <animcurve/io/scene.hpp>
