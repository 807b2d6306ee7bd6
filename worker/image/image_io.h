// Image files through OpenImageIO. Writes go to a temporary file in the same folder
// and are renamed into place, so a reader never sees half a file.
#pragma once

#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "image/image.h"

namespace pf {

enum class ExrPixelType { kFloat, kHalf };

// An image without layers is a plain RGB EXR (R, G, B). One with layers is a multilayer
// EXR named as Blender names a view layer's passes (docs/render_passes.md):
// ViewLayer.Combined.R/G/B/A (A = 1, an opaque film) and ViewLayer.<pass>.<channel> for
// each layer; Blender's compositor reads it as a MultiLayer image.
void writeExr(const std::filesystem::path& path, const Image& image,
              const ImageMetadata& metadata = {}, ExrPixelType type = ExrPixelType::kFloat);
void writePng(const std::filesystem::path& path, const DisplayImage& image,
              const ImageMetadata& metadata = {});
// Any format OpenImageIO reads, as linear float RGB (PNG values are not decoded from
// sRGB: this is for tests and references, which use EXR).
Image readImage(const std::filesystem::path& path, ImageMetadata* metadata = nullptr);
// Every channel of an image file by name, as float planes (tests, and readers of
// multilayer files); `width`, `height` set from the file.
std::map<std::string, std::vector<float>> readChannels(const std::filesystem::path& path, int* width, int* height);
// The view layer's name in a multilayer EXR's channels.
inline constexpr const char* kExrViewLayer = "ViewLayer";

}  // namespace pf
