#include "scene/gltf_textures.h"

#include <algorithm>
#include <array>
#include <cmath>

#include "common/error.h"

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
void decodeToLinear(const tinygltf::Image& image, int index, Texture* out) {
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
        const bool alpha = i % 4 == 3;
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

int TextureConverter::baseColorTexture(int textureIndex, const std::string& user) {
    const tinygltf::Model& model = m_ctx.model;
    if (textureIndex < 0 || size_t(textureIndex) >= model.textures.size()) {
        fail(user + ": baseColorTexture " + std::to_string(textureIndex) +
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
    const auto key = std::make_pair(texture.source, texture.sampler);
    if (auto it = m_converted.find(key); it != m_converted.end()) return it->second;

    const tinygltf::Image& image = model.images[size_t(texture.source)];
    if (image.image.empty()) {
        fail("image " + std::to_string(texture.source) + " ('" +
             imageName(image, texture.source) + "') used by " + user +
             " could not be loaded (missing or unreadable file)");
    }
    Texture out;
    out.name = imageName(image, texture.source);
    decodeToLinear(image, texture.source, &out);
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
    m_converted[key] = index;
    return index;
}

}  // namespace pf::gltf
