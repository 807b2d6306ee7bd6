#include "scene/gltf_materials.h"

#include <algorithm>
#include <array>
#include <cmath>

#include "common/error.h"
#include "common/format.h"
#include "scene/gltf_textures.h"
#include "scene/gltf_values.h"

namespace pf::gltf {
namespace {

glm::vec3 checkedColor(const std::vector<double>& v, const std::string& what,
                       const std::string& who) {
    if (v.size() < 3) {
        throw SceneError("GltfLoader::convertMaterial(): " + who + ": " + what +
                         " needs 3 numbers, has " + std::to_string(v.size()));
    }
    for (size_t i = 0; i < 3; ++i) {
        if (!std::isfinite(v[i]) || v[i] < 0.0) {
            throw SceneError("GltfLoader::convertMaterial(): " + who + ": " + what + " " +
                             formatNumber(v[i]) + " is negative or not finite");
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
    if (m.occlusionTexture.index >= 0)
        ctx.warn(who + ": occlusionTexture ignored: a global-illumination renderer computes "
                       "occlusion itself");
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

    const tinygltf::Value* volume = findExtension(m.extensions, "KHR_materials_volume");
    out->thinWalled = !(numberOr(volume, "thicknessFactor", 0.0) > 0.0);
    // Beer-Lambert inside a solid: sigma = -ln(attenuationColor) / attenuationDistance.
    const std::optional<double> d = numberMember(volume, "attenuationDistance");
    if (volume && volume->Has("attenuationColor") && volume->Get("attenuationColor").IsArray() &&
        !(d && std::isfinite(*d) && *d > 0.0))
        ctx.warn(who + ": attenuationColor without a finite attenuationDistance: no attenuation");
    if (d && std::isfinite(*d) && *d > 0.0) {
        glm::vec3 color(1.0f);
        if (volume->Has("attenuationColor") && volume->Get("attenuationColor").IsArray()) {
            const tinygltf::Value& c = volume->Get("attenuationColor");
            std::vector<double> v;
            for (size_t i = 0; i < c.ArrayLen(); ++i)
                v.push_back(c.Get(int(i)).IsNumber() ? c.Get(int(i)).GetNumberAsDouble() : -1.0);
            color = glm::min(checkedColor(v, "attenuationColor", who), glm::vec3(1.0f));
        }
        if (out->thinWalled) {
            ctx.warn(who + ": volume attenuation on a thin wall (thicknessFactor 0) not modelled");
        } else {
            for (int c = 0; c < 3; ++c)
                out->attenuation[c] = color[c] > 0.0f ? float(-std::log(double(color[c])) / *d) : 1e30f;
        }
    }
}

// KHR_materials_ior (for the layer's F0 and for glass) and KHR_materials_specular.
void convertDielectric(Context& ctx, const tinygltf::Material& m, const std::string& who,
                       Material* out) {
    const tinygltf::Value* ior = findExtension(m.extensions, "KHR_materials_ior");
    const double iorValue = numberOr(ior, "ior", 1.5);
    if (std::isfinite(iorValue) && iorValue >= 1.0) {
        out->ior = float(iorValue);
    } else {
        ctx.warn(who + ": ior " + formatNumber(iorValue) + " is not >= 1, using 1.5");
    }
    const tinygltf::Value* specular =
        findExtension(m.extensions, "KHR_materials_specular");
    out->specular = std::clamp(
        checkedFactor(numberOr(specular, "specularFactor", 1.0), "specularFactor", who),
        0.0f, 1.0f);
    if (specular && specular->Has("specularColorFactor") &&
        specular->Get("specularColorFactor").IsArray()) {
        const tinygltf::Value& c = specular->Get("specularColorFactor");
        std::vector<double> v;
        for (size_t i = 0; i < c.ArrayLen(); ++i)
            v.push_back(c.Get(int(i)).IsNumber() ? c.Get(int(i)).GetNumberAsDouble() : -1.0);
        out->specularColor = checkedColor(v, "specularColorFactor", who);
    }
}

void warnUnmodelledSurface(Context& ctx, const std::string& who, const Material& out) {
    const bool smoothLobe = out.metallic > 0 || (out.transmission < 1 && out.specular > 0);
    if (smoothLobe && out.roughness > 0 && !out.rough())
        ctx.warn(who + ": roughness " + formatNumber(out.roughness) + " below " +
                 formatNumber(Material::kSmoothRoughness) +
                 ": its specular lobe is rendered as a perfect mirror");
    if (out.transmission > 0.0f && out.metallic < 1.0f && out.roughness > 0 && !out.rough())
        ctx.warn(who + ": rough transmission (roughness " + formatNumber(out.roughness) + ") rendered as smooth glass" +
                 " (below " + formatNumber(Material::kSmoothRoughness) + ")");
}

// glTF alphaMode, alphaCutoff and baseColorFactor's alpha.
void convertAlpha(Context& ctx, const tinygltf::Material& m, const std::string& who, Material* out) {
    const std::vector<double>& factor = m.pbrMetallicRoughness.baseColorFactor;
    if (factor.size() >= 4)
        out->alpha = std::clamp(checkedFactor(factor[3], "baseColorFactor alpha", who), 0.0f, 1.0f);
    if (m.alphaMode == "MASK") {
        out->alphaMode = Material::AlphaMode::kMask;
        out->alphaCutoff = checkedFactor(m.alphaCutoff, "alphaCutoff", who);
    } else if (m.alphaMode == "BLEND") {
        out->alphaMode = Material::AlphaMode::kBlend;
    } else if (m.alphaMode != "OPAQUE" && !m.alphaMode.empty()) {
        ctx.warn(who + ": alphaMode '" + m.alphaMode + "' unknown: rendered opaque");
    }
}

// The scene texture of one of `material`'s textureInfos (`what`): glTF texture
// `texture` read through TEXCOORD_`set`, decoded as sRGB colour or linear data. A
// material's textures read at most two sets (ctx.uvSets: the first named is slot 0,
// the second slot 1); a third set is read as slot 0's, with a warning. -1 when the
// texture has no image we decode.
int materialTexture(Context& ctx, TextureConverter& textures, int material, int texture, int set,
                    const tinygltf::ExtensionMap& extensions, bool srgb, const char* what, const std::string& who) {
    std::array<int, 2>& sets = ctx.uvSets[size_t(material)];
    int slot = set == sets[0] || sets[0] < 0 ? 0 : set == sets[1] || sets[1] < 0 ? 1 : -1;
    if (slot < 0) {
        ctx.warn(who + ": " + what + " reads TEXCOORD_" + std::to_string(set) + ", a third uv set (the material's " +
                 "other textures read TEXCOORD_" + std::to_string(sets[0]) + " and TEXCOORD_" +
                 std::to_string(sets[1]) + "; a material carries two): TEXCOORD_" + std::to_string(sets[0]) +
                 " used");
        slot = 0;
    }
    const bool second = slot == 1;
    const int t = srgb ? textures.baseColorTexture(texture, who, extensions, second)
                       : textures.linearTexture(texture, who, extensions, second);
    if (t >= 0 && sets[size_t(slot)] < 0) sets[size_t(slot)] = set;
    return t;
}

// The same for a tinygltf textureInfo (its texCoord and KHR_texture_transform's override).
template <class Info>
int materialTexture(Context& ctx, TextureConverter& textures, int material, const Info& info, bool srgb,
                    const char* what, const std::string& who) {
    return materialTexture(ctx, textures, material, info.index, texCoordOf(info.extensions, info.texCoord),
                           info.extensions, srgb, what, who);
}

// A textureInfo inside a material extension (KHR_materials_transmission's
// transmissionTexture, KHR_materials_specular's two): its index, texCoord and
// KHR_texture_transform, as for the core textures; -1 when absent.
int extensionTexture(Context& ctx, TextureConverter& textures, int material, const tinygltf::Value* extension,
                     const char* key, bool srgb, const std::string& who) {
    if (!hasMember(extension, key)) return -1;
    const tinygltf::Value& info = extension->Get(key);
    const std::optional<int> texture = indexMember(&info, "index");
    if (!texture) {
        ctx.warn(who + ": " + key + " without a valid index ignored");
        return -1;
    }
    tinygltf::ExtensionMap extensions;
    if (info.Has("extensions") && info.Get("extensions").IsObject())
        for (const std::string& name : info.Get("extensions").Keys())
            extensions[name] = info.Get("extensions").Get(name);
    return materialTexture(ctx, textures, material, *texture,
                           texCoordOf(extensions, indexMember(&info, "texCoord").value_or(0)), extensions, srgb, key,
                           who);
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
    convertAlpha(ctx, m, who, &out);
    // baseColor first: its set is slot 0 (Scene::uvs) whenever it has a texture.
    if (pbr.baseColorTexture.index >= 0)
        out.baseColorTexture =
            materialTexture(ctx, textures, index, pbr.baseColorTexture, true, "baseColorTexture", who);
    if (pbr.metallicRoughnessTexture.index >= 0)
        out.metallicRoughnessTexture = materialTexture(ctx, textures, index, pbr.metallicRoughnessTexture, false,
                                                       "metallicRoughnessTexture", who);
    if (m.normalTexture.index >= 0) {
        out.normalTexture = materialTexture(ctx, textures, index, m.normalTexture, false, "normalTexture", who);
        out.normalScale = checkedFactor(m.normalTexture.scale, "normalTexture scale", who);
    }
    const float metallicFactor = checkedFactor(pbr.metallicFactor, "metallicFactor", who);
    const float roughness = checkedFactor(pbr.roughnessFactor, "roughnessFactor", who);
    out.metallic = std::clamp(metallicFactor, 0.0f, 1.0f);
    out.roughness = std::clamp(roughness, 0.0f, 1.0f);
    convertGlass(ctx, m, who, &out);
    convertDielectric(ctx, m, who, &out);
    const tinygltf::Value* transmission = findExtension(m.extensions, "KHR_materials_transmission");
    if (out.transmission > 0.0f)
        out.transmissionTexture =
            extensionTexture(ctx, textures, index, transmission, "transmissionTexture", false, who);
    const tinygltf::Value* specular = findExtension(m.extensions, "KHR_materials_specular");
    if (out.specular > 0.0f) {
        out.specularTexture = extensionTexture(ctx, textures, index, specular, "specularTexture", false, who);
        out.specularColorTexture = extensionTexture(ctx, textures, index, specular, "specularColorTexture", true, who);
    }

    const tinygltf::Value* strength =
        findExtension(m.extensions, "KHR_materials_emissive_strength");
    const float emissiveStrength = checkedFactor(
        numberOr(strength, "emissiveStrength", 1.0), "emissiveStrength", who);
    if (emissiveStrength < 0.0f)
        throw SceneError("GltfLoader::convertMaterial(): " + who +
                         ": emissiveStrength is negative");
    out.emission =
        checkedColor(m.emissiveFactor, "emissiveFactor", who) * emissiveStrength;
    if (m.emissiveTexture.index >= 0 && out.isEmissive()) {
        out.emissiveTexture = materialTexture(ctx, textures, index, m.emissiveTexture, true, "emissiveTexture", who);
    }

    warnUnmodelledSurface(ctx, who, out);
    warnIgnoredTextures(ctx, m, who);
    return out;
}

}  // namespace

void convertMaterials(Context& ctx) {
    TextureConverter textures(ctx);
    const size_t count = ctx.model.materials.size();
    ctx.uvSets.assign(count + 1, {-1, -1});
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
