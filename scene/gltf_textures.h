// glTF textures to Scene::textures: the image decoded to linear RGBA float (sRGB
// decoded for colour, alpha kept linear), row 0 at the top, with the sampler's wrap
// modes. Filters are not modelled (the renderer samples bilinearly). A texture used
// with two samplers becomes two Scene textures; each (image, sampler) pair is
// converted once.
//
// A missing or undecodable image file is an error, not a dropped texture: a scene
// that silently renders untextured is the "silently wrong" DESIGN.md rules out, and a
// server upload that lacks a file should be refused with the file's name.
#pragma once

#include <map>
#include <tuple>
#include <string>
#include <utility>

#include "scene/gltf_context.h"

namespace pf::gltf {

class TextureConverter {
public:
    explicit TextureConverter(Context& ctx) : m_ctx(ctx) {}
    // Scene texture index for glTF texture `texture` used as baseColor by `user`
    // (a material's name, for messages); -1 when the texture has no image we decode.
    // `info` is the textureInfo's extensions, for KHR_texture_transform; `secondUvSet`
    // says the texture reads its material's second uv set (Texture::secondUvSet).
    int baseColorTexture(int texture, const std::string& user, const tinygltf::ExtensionMap& info = {},
                         bool secondUvSet = false) {
        return convert(texture, user, true, info, secondUvSet);
    }
    // The same for data textures (metallicRoughnessTexture): texels kept linear.
    int linearTexture(int texture, const std::string& user, const tinygltf::ExtensionMap& info = {},
                      bool secondUvSet = false) {
        return convert(texture, user, false, info, secondUvSet);
    }

private:
    int convert(int texture, const std::string& user, bool srgb, const tinygltf::ExtensionMap& info,
                bool secondUvSet);
    Context& m_ctx;
    // (image, sampler, sRGB, second uv set) -> Scene index
    std::map<std::tuple<int, int, bool, bool>, int> m_converted;
    // (image, sRGB) -> the Scene index that decoded it first (Texture::texelsOf)
    std::map<std::pair<int, bool>, int> m_decoded;
};

// The uv set a textureInfo reads: KHR_texture_transform's texCoord when it has one
// (the extension overrides), else the textureInfo's `texCoord` (negative: 0).
int texCoordOf(const tinygltf::ExtensionMap& info, int texCoord);

// sRGB transfer function to linear (IEC 61966-2-1).
float srgbToLinear(float encoded);

}  // namespace pf::gltf
