// Image files through OpenImageIO. Writes go to a temporary file in the same folder
// and are renamed into place, so a reader never sees half a file.
#pragma once

#include <filesystem>

#include "image/image.h"

namespace pf {

enum class ExrPixelType { kFloat, kHalf };

void writeExr(const std::filesystem::path& path, const Image& image,
              const ImageMetadata& metadata = {}, ExrPixelType type = ExrPixelType::kFloat);
void writePng(const std::filesystem::path& path, const DisplayImage& image,
              const ImageMetadata& metadata = {});
// Any format OpenImageIO reads, as linear float RGB (PNG values are not decoded from
// sRGB: this is for tests and references, which use EXR).
Image readImage(const std::filesystem::path& path, ImageMetadata* metadata = nullptr);

}  // namespace pf
