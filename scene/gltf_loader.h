// Loading glTF 2.0 scenes (.gltf with its buffers and images, or .glb) into a Scene:
// world-space triangles, materials reduced to what the photon mapper models exactly,
// punctual lights in radiometric units, perspective cameras, and a warning for
// everything that was not modelled or was repaired (see DESIGN.md, "Scene").
//
// Untrusted input is the normal case (uploads to the server): every index and byte
// range is validated before it is read, external files are confined to the scene's own
// folder (file_access_policy.h), and every failure is a pf::SceneError whose message
// starts with the function that refused, e.g.
//   "GltfLoader::readAccessor(): accessor 3 (POSITION): 480 bytes from offset 0 exceed
//   ..."
// Nothing else escapes: tinygltf's and nlohmann's exceptions are converted too.
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <span>

#include "scene/scene.h"
#include "scene/scene_origin.h"

namespace pf {

struct LoadOptions {
    ScenePose pose;  // at rest unless a time is given
    // The camera that will render: the scene is re-centred near it (scene_origin.h).
    // Any other camera still renders right, with the precision of its distance to it.
    Viewpoint viewpoint;
    size_t maxFileBytes = size_t(1) << 30;       // main file and each external file
    size_t maxTriangles = 20'000'000;            // after instancing, before dropping
    size_t maxTexturePixels = size_t(64) << 20;  // sum over all decoded images
};

// Loads a .gltf or .glb file; which one is decided by the magic bytes "glTF", not by
// the extension. External buffers and images may only be files inside file's folder.
Scene loadScene(const std::filesystem::path& file, const LoadOptions& options = {});

// Loads a scene held in memory (a .glb or the JSON of a .gltf). External URIs resolve
// inside baseDir; with an empty baseDir every external URI is refused, so only .glb
// and data: URIs load. Scene::sourcePath is left empty.
Scene loadSceneFromMemory(std::span<const uint8_t> bytes,
                          const std::filesystem::path& baseDir,
                          const LoadOptions& options = {});

}  // namespace pf
