#include "scene/gltf_images.h"

#include <stb_image.h>

#include <cstring>
#include <memory>
#include <string>

#include "common/error.h"
#include "scene/tiny_gltf_config.h"

namespace pf {
namespace {

std::string describe(const tinygltf::Image& image, int index) {
    std::string s = "image " + std::to_string(index);
    if (!image.name.empty()) s += " '" + image.name + "'";
    if (!image.uri.empty() && image.uri.rfind("data:", 0) != 0)
        s += " ('" + image.uri + "')";
    return s;
}

// Always 4 channels, 8 or 16 bits; row 0 is the top row, as glTF's uv origin.
bool decode(tinygltf::Image* image, int index, std::string* err,
            const unsigned char* bytes, int size, size_t* pixelsLeft) {
    int w = 0, h = 0, comp = 0;
    if (size <= 0 || !stbi_info_from_memory(bytes, size, &w, &h, &comp)) {
        if (err)
            *err +=
                describe(*image, index) + " is not a PNG or JPEG stb_image can decode";
        return false;
    }
    const size_t pixels = size_t(w) * size_t(h);
    if (w <= 0 || h <= 0 || pixels > *pixelsLeft) {
        throw SceneError("GltfLoader::decodeImage(): " + describe(*image, index) +
                         " is " + std::to_string(w) + "x" + std::to_string(h) +
                         " pixels, over what is left of the texture budget (" +
                         std::to_string(*pixelsLeft) + " pixels)");
    }
    const bool wide = stbi_is_16_bit_from_memory(bytes, size);
    std::unique_ptr<void, void (*)(void*)> data(
        wide ? static_cast<void*>(stbi_load_16_from_memory(bytes, size, &w, &h, &comp, 4))
             : static_cast<void*>(stbi_load_from_memory(bytes, size, &w, &h, &comp, 4)),
        stbi_image_free);
    if (!data || size_t(w) * size_t(h) != pixels) {
        if (err) {
            *err += describe(*image, index) + " cannot be decoded: " +
                    (stbi_failure_reason() ? stbi_failure_reason() : "unknown reason");
        }
        return false;
    }
    *pixelsLeft -= pixels;
    const int bytesPerChannel = wide ? 2 : 1;
    image->width = w;
    image->height = h;
    image->component = 4;
    image->bits = 8 * bytesPerChannel;
    image->pixel_type = wide ? TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT
                             : TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE;
    image->image.resize(pixels * 4 * size_t(bytesPerChannel));
    std::memcpy(image->image.data(), data.get(), image->image.size());
    return true;
}

}  // namespace

void ImageDecoder::install(tinygltf::TinyGLTF& gltf) {
    gltf.SetImageLoader(
        [](tinygltf::Image* image, const int index, std::string* err, std::string*, int,
           int, const unsigned char* bytes, int size, void* self) {
            return decode(image, index, err, bytes, size,
                          &static_cast<ImageDecoder*>(self)->m_pixelsLeft);
        },
        this);
}

}  // namespace pf
