// The environment light's image file (Scene::environment's `image`) read into its
// texels, through OpenImageIO: Radiance .hdr, OpenEXR, or anything else it reads, as
// linear RGB (one channel is grey; a fourth is dropped). The scene library only names
// the file, so that the server never decodes one; the worker side calls this before
// the renderer is made.
// Refused, with a SceneError naming the file: a missing or unreadable file, a 0 x 0
// image, one of more than kMaxEnvironmentTexels texels (before its pixels are read).
// Repaired, with a warning in Scene::warnings saying what was done: NaN, infinite and
// negative texel values (set to 0), an image that is not 2:1 (used as it is, stretched
// over the sphere), and an image whose texels are all 0 (it lights nothing).
#pragma once

#include <cstddef>

#include "api/render_settings.h"
#include "scene/scene.h"

namespace pf {

// 16384 x 8192: 2 GiB of texels on the device (16 bytes each) and half a GiB of cdfs.
inline constexpr size_t kMaxEnvironmentTexels = size_t(16384) * 8192;

// Fills scene.environment's texels from its image file; nothing without an image, or
// where they are already there (a scene made in code).
void readEnvironmentImage(Scene& scene);

// Where an image file may come from: any path (photonfarm render and info, the user's
// own files), or none (a farm worker, which has only the uploaded scene).
enum class EnvironmentFiles { kAllowed, kRefused };

// The render settings' environment over the scene's, then its image read: `environment`
// replaces the scene's (a colour "r,g,b", or an image file, relative to the working
// folder), environmentStrength multiplies its strength and environmentRotation (degrees)
// is added to its rotation. Strength or rotation with no environment at all is a
// warning in Scene::warnings; an image file where files are refused is a SettingsError.
void applyEnvironmentSettings(Scene& scene, const RenderSettings& settings, EnvironmentFiles files);

}  // namespace pf
