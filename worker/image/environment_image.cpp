#include "image/environment_image.h"

#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <cmath>

#include "common/error.h"

namespace pf {
namespace {

[[noreturn]] void fail(const std::string& file, const std::string& why) {
    throw SceneError("readEnvironmentImage(): the environment image '" + file + "' " + why);
}

}  // namespace

void readEnvironmentImage(Scene& scene) {
    if (!scene.environment || !scene.environment->hasImage() || !scene.environment->rgb.empty()) return;
    EnvironmentLight& env = *scene.environment;
    const std::string& file = env.image;
    auto in = OIIO::ImageInput::open(file);
    if (!in) fail(file, "cannot be read: " + OIIO::geterror());
    const OIIO::ImageSpec& spec = in->spec();
    if (spec.width <= 0 || spec.height <= 0 || spec.nchannels <= 0)
        fail(file, "is empty (" + std::to_string(spec.width) + " x " + std::to_string(spec.height) + ")");
    const size_t texels = size_t(spec.width) * size_t(spec.height);
    if (texels > kMaxEnvironmentTexels)
        fail(file, "has " + std::to_string(spec.width) + " x " + std::to_string(spec.height) +
                       " texels, more than the " + std::to_string(kMaxEnvironmentTexels) +
                       " (16384 x 8192) an environment may have; scale it down");
    std::vector<float> all(texels * size_t(spec.nchannels));
    if (!in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::FLOAT, all.data()))
        fail(file, "cannot be read: " + in->geterror());
    env.width = uint32_t(spec.width);
    env.height = uint32_t(spec.height);
    env.rgb.resize(3 * texels);
    const int channels = std::min(spec.nchannels, 3);
    size_t repaired = 0;
    bool lit = false;
    for (size_t p = 0; p < texels; ++p)
        for (int c = 0; c < 3; ++c) {
            float v = all[p * size_t(spec.nchannels) + size_t(std::min(c, channels - 1))];
            if (!std::isfinite(v) || v < 0) {
                v = 0;
                ++repaired;
            }
            lit |= v > 0;
            env.rgb[3 * p + size_t(c)] = v;
        }
    const std::string name = "environment image '" + file + "'";
    if (repaired > 0)
        scene.warnings.push_back(name + ": " + std::to_string(repaired) +
                                 " NaN, infinite or negative texel values set to 0");
    if (spec.width != 2 * spec.height)
        scene.warnings.push_back(name + " is " + std::to_string(spec.width) + " x " + std::to_string(spec.height) +
                                 ", not 2:1 as an equirectangular image is: stretched over the sphere as it is");
    if (!lit) scene.warnings.push_back(name + " is black: it lights nothing");
}

void applyEnvironmentSettings(Scene& scene, const RenderSettings& settings, EnvironmentFiles files) {
    if (!settings.environment.empty()) {
        EnvironmentLight env;
        if (const auto colour = settings.environmentColour()) {
            env.color = glm::vec3(float((*colour)[0]), float((*colour)[1]), float((*colour)[2]));
        } else {
            if (files == EnvironmentFiles::kRefused)
                throw SettingsError("RenderSettings: /environment: an image file ('" + settings.environment +
                                    "') is read where the render runs, and a farm worker has only the uploaded "
                                    "scene: give a colour r,g,b, or render with photonfarm render");
            env.image = settings.environment;
        }
        scene.environment = env;
    }
    const bool adjusted = settings.environmentStrength != 1.0 || settings.environmentRotation != 0.0;
    if (scene.environment) {
        scene.environment->strength *= float(settings.environmentStrength);
        scene.environment->rotation += float(glm::radians(settings.environmentRotation));
    } else if (adjusted) {
        scene.warnings.push_back(
            "environmentStrength or environmentRotation given, but there is no environment light (give "
            "--environment, or a scene with PHOTONFARM_lights_environment): ignored");
    }
    readEnvironmentImage(scene);
}

}  // namespace pf
