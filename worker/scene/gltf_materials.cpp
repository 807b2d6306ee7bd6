#include "scene/gltf_materials.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "common/error.h"
#include "scene/gltf_textures.h"
#include "scene/gltf_values.h"

namespace pf::gltf {
namespace {

std::string number(double v) {
    std::ostringstream s;
    s << v;
    return s.str();
}

glm::vec3 checkedColor(const std::vector<double>& v, const std::string& what,
                       const std::string& who) {
    if (v.size() < 3) {
        throw SceneError("GltfLoader::convertMaterial(): " + who + ": " + what +
                         " needs 3 numbers, has " + std::to_string(v.size()));
    }
    for (size_t i = 0; i < 3; ++i) {
        if (!std::isfinite(v[i]) || v[i] < 0.0) {
            throw SceneError("GltfLoader::convertMaterial(): " + who + ": " + what + " " +
                             number(v[i]) + " is negative or not finite");
        }
    }
    return glm::vec3(float(v[0]), float(v[1]), float(v[2]));
}

float checkedFactor(double v, const std::string& what, const std::string& who) {
    if (!std::isfinite(v)) {
        throw SceneError("GltfLoader::convertMaterial(): " + who + ": " + what +
                         " is not finite");
    }
    return float(v);
}

void warnIgnoredTextures(Context& ctx, const tinygltf::Material& m,
                         const std::string& who) {
    std::string ignored;
    auto add = [&](bool present, const char* name) {
        if (present) ignored += (ignored.empty() ? "" : ", ") + std::string(name);
    };
    add(m.normalTexture.index >= 0, "normalTexture");
    add(m.occlusionTexture.index >= 0, "occlusionTexture");
    add(m.pbrMetallicRoughness.metallicRoughnessTexture.index >= 0,
        "metallicRoughnessTexture");
    if (!ignored.empty()) ctx.warn(who + ": " + ignored + " ignored (factors used)");
    if (m.emissiveTexture.index >= 0)
        ctx.warn(who + ": emissiveTexture ignored (emissiveFactor used uniformly)");
}

void convertGlass(Context& ctx, const tinygltf::Material& m, const std::string& who,
                  Material* out) {
    const tinygltf::Value* transmission =
        findExtension(m.extensions, "KHR_materials_transmission");
    if (!transmission) return;
    out->transmission =
        std::clamp(checkedFactor(numberOr(transmission, "transmissionFactor", 0.0),
                                 "transmissionFactor", who),
                   0.0f, 1.0f);
    if (hasMember(transmission, "transmissionTexture"))
        ctx.warn(who + ": transmissionTexture ignored (transmissionFactor used)");

    const tinygltf::Value* ior = findExtension(m.extensions, "KHR_materials_ior");
    const double iorValue = numberOr(ior, "ior", 1.5);
    if (std::isfinite(iorValue) && iorValue >= 1.0) {
        out->ior = float(iorValue);
    } else {
        ctx.warn(who + ": ior " + number(iorValue) + " is not >= 1, using 1.5");
    }
    const tinygltf::Value* volume = findExtension(m.extensions, "KHR_materials_volume");
    out->thinWalled = !(numberOr(volume, "thicknessFactor", 0.0) > 0.0);
    if (std::optional<double> d = numberMember(volume, "attenuationDistance");
        d && std::isfinite(*d))
        ctx.warn(who + ": volume attenuation (attenuationDistance " + number(*d) +
                 ") not modelled: rendered as clear glass");
}

void warnUnmodelledSurface(Context& ctx, const tinygltf::Material& m,
                           const std::string& who, const Material& out,
                           float metallicFactor, float roughness) {
    if (m.alphaMode != "OPAQUE" && !m.alphaMode.empty())
        ctx.warn(who + ": alphaMode " + m.alphaMode + " ignored (rendered opaque)");
    if (metallicFactor != 0.0f && metallicFactor != 1.0f) {
        ctx.warn(who + ": metallicFactor " + number(metallicFactor) + " rounded to " +
                 number(out.metallic) + " (a surface is metal or not)");
    }
    if (out.metallic > 0.0f) {
        if (roughness > kMirrorRoughnessLimit)
            ctx.warn(who + ": metal with roughness " + number(roughness) +
                     " rendered as a perfect mirror");
        return;
    }
    if (out.transmission > 0.0f) {
        if (roughness > kMirrorRoughnessLimit)
            ctx.warn(who + ": rough transmission (roughness " + number(roughness) +
                     ") rendered as smooth glass");
        return;
    }
    const tinygltf::Value* specular =
        findExtension(m.extensions, "KHR_materials_specular");
    const bool explicitlyLambertian = numberOr(specular, "specularFactor", 1.0) == 0.0;
    if (roughness < kMirrorRoughnessLimit && !explicitlyLambertian) {
        ctx.warn(who + ": smooth non-metal (roughness " + number(roughness) +
                 "): its specular coat is not modelled, rendered Lambertian");
    }
}

Material convertMaterial(Context& ctx, TextureConverter& textures, int index) {
    const tinygltf::Material& m = ctx.model.materials[size_t(index)];
    const std::string who = named("material", index, m.name);
    const tinygltf::PbrMetallicRoughness& pbr = m.pbrMetallicRoughness;
    Material out;
    out.name = m.name.empty() ? "material " + std::to_string(index) : m.name;
    out.doubleSided = m.doubleSided;

    glm::vec3 base = checkedColor(pbr.baseColorFactor, "baseColorFactor", who);
    if (glm::any(glm::greaterThan(base, glm::vec3(1.0f)))) {
        ctx.warn(who + ": baseColorFactor above 1 clamped (it would create energy)");
        base = glm::min(base, glm::vec3(1.0f));
    }
    out.baseColor = base;
    if (pbr.baseColorTexture.index >= 0) {
        out.baseColorTexture = textures.baseColorTexture(pbr.baseColorTexture.index, who);
        if (out.baseColorTexture >= 0)
            ctx.baseColorTexCoord[size_t(index)] =
                std::max(0, pbr.baseColorTexture.texCoord);
        if (findExtension(pbr.baseColorTexture.extensions, "KHR_texture_transform"))
            ctx.warn(who + ": KHR_texture_transform on baseColorTexture ignored");
    }
    const float metallicFactor = checkedFactor(pbr.metallicFactor, "metallicFactor", who);
    const float roughness = checkedFactor(pbr.roughnessFactor, "roughnessFactor", who);
    out.metallic = metallicFactor >= 0.5f ? 1.0f : 0.0f;
    convertGlass(ctx, m, who, &out);

    const tinygltf::Value* strength =
        findExtension(m.extensions, "KHR_materials_emissive_strength");
    const float emissiveStrength = checkedFactor(
        numberOr(strength, "emissiveStrength", 1.0), "emissiveStrength", who);
    if (emissiveStrength < 0.0f)
        throw SceneError("GltfLoader::convertMaterial(): " + who +
                         ": emissiveStrength is negative");
    out.emission =
        checkedColor(m.emissiveFactor, "emissiveFactor", who) * emissiveStrength;

    warnUnmodelledSurface(ctx, m, who, out, metallicFactor, roughness);
    warnIgnoredTextures(ctx, m, who);
    return out;
}

}  // namespace

void convertMaterials(Context& ctx) {
    TextureConverter textures(ctx);
    const size_t count = ctx.model.materials.size();
    ctx.baseColorTexCoord.assign(count + 1, -1);
    ctx.scene.materials.clear();
    for (size_t i = 0; i < count; ++i)
        ctx.scene.materials.push_back(convertMaterial(ctx, textures, int(i)));

    Material grey;
    grey.name = "default grey Lambertian";
    grey.baseColor = glm::vec3(kDefaultGrey);
    ctx.defaultMaterial = uint32_t(ctx.scene.materials.size());
    ctx.scene.materials.push_back(grey);
}

}  // namespace pf::gltf
