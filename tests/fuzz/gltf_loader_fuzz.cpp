// libFuzzer entry point: arbitrary bytes into the loader, the way an upload reaches
// it (loadSceneFromMemory without a folder, so no file is ever read). A SceneError is
// the correct answer to bad input; any other exception escaping, a crash, a sanitizer
// report, a hang or an allocation past the RSS limit is a bug.
#include <cstddef>
#include <cstdint>
#include <span>

#include "common/error.h"
#include "common/log.h"
#include "scene/camera_selection.h"
#include "scene/gltf_loader.h"
#include "scene/scene_summary.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    static const bool kQuiet = [] {
        pf::log::setLevel(pf::log::Level::kError);
        return true;
    }();
    (void)kQuiet;
    // Tighter than the defaults, so that one input cannot take seconds or gigabytes.
    pf::LoadOptions options;
    options.maxTriangles = 1'000'000;
    options.maxTexturePixels = size_t(1) << 22;
    try {
        const pf::Scene scene =
            pf::loadSceneFromMemory(std::span(data, size), {}, options);
        (void)pf::describeScene(scene).dump();
        (void)pf::selectCamera(scene, -1, 1.5f);
        // An animated scene is also posed: mid-way, and past its end (clamping).
        if (!scene.animations.empty()) {
            for (double t : {0.5 * scene.animations[0].end, scene.animations[0].end + 1.0}) {
                options.pose.time = t;
                (void)pf::loadSceneFromMemory(std::span(data, size), {}, options);
            }
        }
    } catch (const pf::SceneError&) {
    }
    return 0;
}
