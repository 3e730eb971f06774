// Internal to io/: Maya's ASCII animation curves (.anim, animImportExport, animVersion 1.1 and
// 1.0) read into a scene of key-form channels (docs/interop.md, "Maya .anim"). Every problem is
// a SceneError at the line and column of the token that caused it; nothing here throws but
// std::bad_alloc.
#pragma once

#include <string_view>

#include <animcurve/io/scene.hpp>

namespace animcurve::detail {

// The animation curves of a .anim file's text as a scene (format version 2): one key-form
// channel NODE.ATTRIBUTE per animated attribute, times in seconds from the file's time unit,
// values in the file's units. What the key-form channel only approximates (Maya's clamped,
// plateau, slow and fast tangents) is listed in SceneLoad::notes. `file` names it in errors.
SceneLoad load_maya_anim(std::string_view text, std::string_view file,
                         const LoadLimits& limits = {});

}  // namespace animcurve::detail
