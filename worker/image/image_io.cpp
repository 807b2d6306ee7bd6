#include "image/image_io.h"

#include <OpenImageIO/imageio.h>

#include <unistd.h>

#include "common/error.h"

namespace pf {
namespace {

namespace OIIO = OIIO_NAMESPACE;

std::filesystem::path temporaryBeside(const std::filesystem::path& path) {
    return path.parent_path() / ("." + path.filename().string() + ".tmp" + std::to_string(::getpid()) +
                                 path.extension().string());
}

void writeWith(const std::filesystem::path& path, const OIIO::ImageSpec& spec, OIIO::TypeDesc type,
               const void* pixels, const char* who) {
    if (!path.parent_path().empty()) {
        std::error_code ec;
        std::filesystem::create_directories(path.parent_path(), ec);
    }
    const auto tmp = temporaryBeside(path);
    auto out = OIIO::ImageOutput::create(path.string());
    if (!out) throw ImageError(std::string(who) + ": no image writer for '" + path.string() + "'");
    if (!out->open(tmp.string(), spec) || !out->write_image(type, pixels) || !out->close()) {
        std::error_code ec;
        std::filesystem::remove(tmp, ec);
        throw ImageError(std::string(who) + ": cannot write '" + path.string() + "': " + out->geterror());
    }
    std::error_code ec;
    std::filesystem::rename(tmp, path, ec);
    if (ec) throw ImageError(std::string(who) + ": cannot rename into '" + path.string() + "': " + ec.message());
}

void addMetadata(OIIO::ImageSpec& spec, const ImageMetadata& metadata) {
    for (const auto& [key, value] : metadata) spec.attribute("photonfarm:" + key, value);
}

// The image and its layers interleaved into one buffer, the channel names Blender's.
void writeMultilayerExr(const std::filesystem::path& path, const Image& image, const ImageMetadata& metadata,
                        OIIO::TypeDesc type) {
    const std::string view = std::string(kExrViewLayer) + ".";
    std::vector<std::string> names;
    for (const char* c : {"R", "G", "B", "A"}) names.push_back(view + "Combined." + c);
    for (const ImageLayer& l : image.layers)
        for (const std::string& c : l.channels) names.push_back(view + l.name + "." + c);
    const size_t pixels = size_t(image.width) * image.height, channels = names.size();
    std::vector<float> all(pixels * channels);
    for (size_t p = 0; p < pixels; ++p) {
        float* out = &all[p * channels];
        for (int c = 0; c < 3; ++c) *out++ = image.rgb[p * 3 + c];
        *out++ = 1.0f;
        for (const ImageLayer& l : image.layers) {
            if (l.values.size() != pixels * l.channels.size())
                throw ImageError("writeExr(): layer '" + l.name + "' has " + std::to_string(l.values.size()) +
                                 " values, not " + std::to_string(pixels * l.channels.size()));
            for (size_t c = 0; c < l.channels.size(); ++c) *out++ = l.values[p * l.channels.size() + c];
        }
    }
    OIIO::ImageSpec spec(image.width, image.height, int(channels), type);
    spec.channelnames = names;
    spec.alpha_channel = 3;
    spec.attribute("compression", "zip");
    addMetadata(spec, metadata);
    writeWith(path, spec, OIIO::TypeDesc::FLOAT, all.data(), "writeExr()");
}

}  // namespace

void writeExr(const std::filesystem::path& path, const Image& image, const ImageMetadata& metadata,
              ExrPixelType type) {
    const OIIO::TypeDesc pixelType = type == ExrPixelType::kHalf ? OIIO::TypeDesc::HALF : OIIO::TypeDesc::FLOAT;
    if (!image.layers.empty()) return writeMultilayerExr(path, image, metadata, pixelType);
    OIIO::ImageSpec spec(image.width, image.height, 3, pixelType);
    spec.attribute("compression", "zip");
    addMetadata(spec, metadata);
    writeWith(path, spec, OIIO::TypeDesc::FLOAT, image.rgb.data(), "writeExr()");
}

void writePng(const std::filesystem::path& path, const DisplayImage& image, const ImageMetadata& metadata) {
    OIIO::ImageSpec spec(image.width, image.height, 4, OIIO::TypeDesc::UINT8);
    spec.attribute("oiio:ColorSpace", "sRGB");
    addMetadata(spec, metadata);
    writeWith(path, spec, OIIO::TypeDesc::UINT8, image.rgba8.data(), "writePng()");
}

Image readImage(const std::filesystem::path& path, ImageMetadata* metadata) {
    auto in = OIIO::ImageInput::open(path.string());
    if (!in) throw ImageError("readImage(): cannot open '" + path.string() + "': " + OIIO::geterror());
    const OIIO::ImageSpec& spec = in->spec();
    Image image;
    image.width = spec.width;
    image.height = spec.height;
    image.rgb.resize(size_t(spec.width) * spec.height * 3);
    const int channels = std::min(spec.nchannels, 3);
    std::vector<float> all(size_t(spec.width) * spec.height * spec.nchannels);
    if (!in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::FLOAT, all.data()))
        throw ImageError("readImage(): cannot read '" + path.string() + "': " + in->geterror());
    for (size_t p = 0; p < size_t(spec.width) * spec.height; ++p)
        for (int c = 0; c < 3; ++c) image.rgb[p * 3 + c] = all[p * spec.nchannels + std::min(c, channels - 1)];
    if (metadata) {
        for (const auto& attr : spec.extra_attribs) {
            const std::string name = attr.name().string();
            if (name.rfind("photonfarm:", 0) == 0) (*metadata)[name.substr(11)] = attr.get_string();
        }
    }
    return image;
}

std::map<std::string, std::vector<float>> readChannels(const std::filesystem::path& path, int* width, int* height) {
    auto in = OIIO::ImageInput::open(path.string());
    if (!in) throw ImageError("readChannels(): cannot open '" + path.string() + "': " + OIIO::geterror());
    const OIIO::ImageSpec& spec = in->spec();
    const size_t pixels = size_t(spec.width) * spec.height;
    std::vector<float> all(pixels * spec.nchannels);
    if (!in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::FLOAT, all.data()))
        throw ImageError("readChannels(): cannot read '" + path.string() + "': " + in->geterror());
    std::map<std::string, std::vector<float>> out;
    for (int c = 0; c < spec.nchannels; ++c) {
        std::vector<float>& plane = out[spec.channel_name(c)];
        plane.resize(pixels);
        for (size_t p = 0; p < pixels; ++p) plane[p] = all[p * spec.nchannels + c];
    }
    if (width) *width = spec.width;
    if (height) *height = spec.height;
    return out;
}

}  // namespace pf
