// The scene pose a set of render settings asks for (time, animation), and the load
// options that place the scene in it: the scene is posed (and re-centred at the camera
// that renders) when it is loaded, so every loader call that renders with settings goes
// through loadOptionsFor(settings).
#pragma once

#include "api/render_settings.h"
#include "scene/gltf_loader.h"

namespace pf {

inline ScenePose scenePoseOf(const RenderSettings& settings) { return {settings.time, settings.animation}; }

// The pose, and the camera that renders: the loader re-centres the scene near it
// (scene/scene_origin.h), a frame of a batch near its own camera or transform.
inline LoadOptions loadOptionsFor(const RenderSettings& settings, LoadOptions options = {}) {
    options.pose = scenePoseOf(settings);
    options.viewpoint = {settings.camera, settings.cameraTransform};
    return options;
}

// Two poses place the scene alike: both at rest (the animation index then does not
// matter), or the same time of the same animation.
inline bool samePose(const ScenePose& a, const ScenePose& b) {
    if (!a.time && !b.time) return true;
    return a == b;
}

}  // namespace pf
