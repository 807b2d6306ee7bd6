#include "scene/gltf_textures.h"

#include <algorithm>
#include <optional>
#include <array>
#include <cmath>

#include "common/error.h"
#include "scene/gltf_values.h"

namespace pf::gltf {
namespace {

[[noreturn]] void fail(const std::string& why) {
    throw SceneError("GltfLoader::convertTexture(): " + why);
}

Texture::Wrap wrapMode(int glWrap) {
    switch (glWrap) {
        case TINYGLTF_TEXTURE_WRAP_CLAMP_TO_EDGE:
            return Texture::Wrap::kClamp;
        case TINYGLTF_TEXTURE_WRAP_MIRRORED_REPEAT:
            return Texture::Wrap::kMirror;
        default:
            return Texture::Wrap::kRepeat;
    }
}

std::string imageName(const tinygltf::Image& image, int index) {
    if (!image.name.empty()) return image.name;
    if (!image.uri.empty() && image.uri.rfind("data:", 0) != 0) return image.uri;
    return "image " + std::to_string(index);
}

// The decoder (gltf_images.cpp) always yields 4 channels of 8 or 16 bits.
void decodeToLinear(const tinygltf::Image& image, int index, bool srgb, Texture* out) {
    const size_t bytesPerChannel = image.bits == 16 ? 2 : 1;
    const size_t pixels =
        size_t(std::max(image.width, 0)) * size_t(std::max(image.height, 0));
    if (image.component != 4 || (image.bits != 8 && image.bits != 16) || pixels == 0 ||
        image.image.size() != pixels * 4 * bytesPerChannel) {
        fail("image " + std::to_string(index) + " ('" + imageName(image, index) +
             "') has no decoded pixels");
    }
    static const std::array<float, 256> kSrgb8 = [] {
        std::array<float, 256> table{};
        for (int i = 0; i < 256; ++i) table[size_t(i)] = srgbToLinear(float(i) / 255.0f);
        return table;
    }();
    out->width = image.width;
    out->height = image.height;
    out->rgba.resize(pixels * 4);
    const unsigned char* src = image.image.data();
    for (size_t i = 0; i < pixels * 4; ++i) {
        const bool alpha = i % 4 == 3 || !srgb;
        if (bytesPerChannel == 1) {
            out->rgba[i] = alpha ? float(src[i]) / 255.0f : kSrgb8[src[i]];
        } else {
            const float v =
                float(uint32_t(src[2 * i]) | uint32_t(src[2 * i + 1]) << 8) / 65535.0f;
            out->rgba[i] = alpha ? v : srgbToLinear(v);
        }
    }
}

}  // namespace

float srgbToLinear(float c) {
    return c <= 0.04045f ? c / 12.92f : std::pow((c + 0.055f) / 1.055f, 2.4f);
}

// KHR_texture_transform as a matrix: translation * rotation * scale (the extension's
// own GLSL); its texCoord override is texCoordOf()'s.
static glm::mat3 uvTransformOf(const tinygltf::ExtensionMap& info, const std::string& user) {
    const tinygltf::Value* t = findExtension(info, "KHR_texture_transform");
    if (!t) return glm::mat3(1.0f);
    auto pair = [&](const char* key, glm::vec2 fallback) {
        if (!t->Has(key) || !t->Get(key).IsArray() || t->Get(key).ArrayLen() < 2) return fallback;
        const tinygltf::Value& v = t->Get(key);
        glm::vec2 r(float(v.Get(0).GetNumberAsDouble()), float(v.Get(1).GetNumberAsDouble()));
        if (!std::isfinite(r.x) || !std::isfinite(r.y))
            fail(user + ": KHR_texture_transform " + key + " is not finite");
        return r;
    };
    const glm::vec2 offset = pair("offset", glm::vec2(0.0f)), scale = pair("scale", glm::vec2(1.0f));
    const float rotation = float(numberOr(t, "rotation", 0.0));
    if (!std::isfinite(rotation)) fail(user + ": KHR_texture_transform rotation is not finite");
    const float c = std::cos(rotation), s = std::sin(rotation);
    const glm::mat3 translation(1, 0, 0, 0, 1, 0, offset.x, offset.y, 1);
    const glm::mat3 rotate(c, s, 0, -s, c, 0, 0, 0, 1);
    const glm::mat3 scaling(scale.x, 0, 0, 0, scale.y, 0, 0, 0, 1);
    return translation * rotate * scaling;
}

int texCoordOf(const tinygltf::ExtensionMap& info, int texCoord) {
    const std::optional<int> override = indexMember(findExtension(info, "KHR_texture_transform"), "texCoord");
    return std::max(0, override.value_or(texCoord));
}

int TextureConverter::convert(int textureIndex, const std::string& user, bool srgb,
                              const tinygltf::ExtensionMap& info, bool secondUvSet) {
    const tinygltf::Model& model = m_ctx.model;
    if (textureIndex < 0 || size_t(textureIndex) >= model.textures.size()) {
        fail(user + ": texture " + std::to_string(textureIndex) +
             " out of range (the file has " + std::to_string(model.textures.size()) +
             " textures)");
    }
    const tinygltf::Texture& texture = model.textures[size_t(textureIndex)];
    if (texture.source < 0) {
        m_ctx.warn(user + ": texture " + std::to_string(textureIndex) +
                   " has no PNG/JPEG source (an extension format?): texture dropped");
        return -1;
    }
    if (size_t(texture.source) >= model.images.size()) {
        fail("texture " + std::to_string(textureIndex) + " names image " +
             std::to_string(texture.source) + ", out of range (the file has " +
             std::to_string(model.images.size()) + " images)");
    }
    if (texture.sampler >= 0 && size_t(texture.sampler) >= model.samplers.size()) {
        fail("texture " + std::to_string(textureIndex) + " names sampler " +
             std::to_string(texture.sampler) + ", out of range (the file has " +
             std::to_string(model.samplers.size()) + " samplers)");
    }
    const glm::mat3 uvTransform = uvTransformOf(info, user);
    const bool transformed = uvTransform != glm::mat3(1.0f);
    const auto key = std::make_tuple(texture.source, texture.sampler, srgb, secondUvSet);
    if (auto it = m_converted.find(key); !transformed && it != m_converted.end()) return it->second;

    const tinygltf::Image& image = model.images[size_t(texture.source)];
    if (image.image.empty()) {
        fail("image " + std::to_string(texture.source) + " ('" +
             imageName(image, texture.source) + "') used by " + user +
             " could not be loaded (missing or unreadable file)");
    }
    Texture out;
    out.name = imageName(image, texture.source);
    // An image decoded before in the same colour space is copied, not decoded again.
    if (auto it = m_decoded.find({texture.source, srgb}); it != m_decoded.end()) {
        const Texture& first = m_ctx.scene.textures[size_t(it->second)];
        out.width = first.width;
        out.height = first.height;
        out.rgba = first.rgba;
        out.texelsOf = it->second;
    } else {
        decodeToLinear(image, texture.source, srgb, &out);
        m_decoded[{texture.source, srgb}] = int(m_ctx.scene.textures.size());
    }
    out.uvTransform = uvTransform;
    out.secondUvSet = secondUvSet;
    if (texture.sampler >= 0) {
        out.wrapS = wrapMode(model.samplers[size_t(texture.sampler)].wrapS);
        out.wrapT = wrapMode(model.samplers[size_t(texture.sampler)].wrapT);
        const tinygltf::Sampler& sampler = model.samplers[size_t(texture.sampler)];
        out.nearest = sampler.magFilter == TINYGLTF_TEXTURE_FILTER_NEAREST;
        const bool minNearest = sampler.minFilter == TINYGLTF_TEXTURE_FILTER_NEAREST ||
                                sampler.minFilter == TINYGLTF_TEXTURE_FILTER_NEAREST_MIPMAP_NEAREST ||
                                sampler.minFilter == TINYGLTF_TEXTURE_FILTER_NEAREST_MIPMAP_LINEAR;
        if (sampler.minFilter >= 0 && sampler.magFilter >= 0 && minNearest != out.nearest) {
            m_ctx.warn("sampler " + std::to_string(texture.sampler) + ": minFilter " +
                       std::to_string(sampler.minFilter) + " differs from magFilter " +
                       std::to_string(sampler.magFilter) + "; one filter (magFilter's, " +
                       (out.nearest ? "nearest" : "bilinear") + ") is used for both");
        }
    }
    m_ctx.scene.textures.push_back(std::move(out));
    const int index = int(m_ctx.scene.textures.size() - 1);
    if (!transformed) m_converted[key] = index;
    return index;
}

}  // namespace pf::gltf
