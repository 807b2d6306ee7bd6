#include "scene/gltf_extensions.h"

#include <algorithm>
#include <array>
#include <string_view>

namespace pf::gltf {
namespace {

constexpr std::array<std::string_view, 9> kSupported = {
    "KHR_lights_punctual",    "KHR_materials_emissive_strength", "KHR_materials_ior",
    "KHR_materials_specular", "KHR_materials_transmission",      "KHR_materials_volume",
    "KHR_texture_transform",  "PHOTONFARM_light_portals",        "PHOTONFARM_lights_environment"};

// "1 primitive" / "3 primitives".
std::string count(size_t n, const char* noun) {
    return std::to_string(n) + " " + noun + (n == 1 ? "" : "s");
}

}  // namespace

bool isSupportedExtension(const std::string& name) {
    return std::find(kSupported.begin(), kSupported.end(), name) != kSupported.end();
}

void warnAboutExtensions(Context& ctx) {
    const tinygltf::Model& model = ctx.model;
    const auto& required = model.extensionsRequired;
    for (const std::string& name : required) {
        if (!isSupportedExtension(name))
            ctx.warn("required extension " + name +
                     " is not supported: the scene may render wrong");
    }
    for (const std::string& name : model.extensionsUsed) {
        const bool alsoRequired =
            std::find(required.begin(), required.end(), name) != required.end();
        if (!isSupportedExtension(name) && !alsoRequired)
            ctx.warn("extension " + name + " is not supported and is ignored");
    }
    if (!model.skins.empty())
        ctx.warn(count(model.skins.size(), "skin") +
                 " ignored (meshes rendered in their bind pose)");
}

void warnAboutRepairs(Context& ctx) {
    const RepairCounts& r = ctx.repairs;
    if (r.nonFiniteTriangles)
        ctx.warn("dropped " + count(r.nonFiniteTriangles, "triangle") +
                 " with NaN/Inf vertices");
    if (r.zeroAreaTriangles)
        ctx.warn("dropped " + count(r.zeroAreaTriangles, "zero-area triangle"));
    if (r.invalidNormals) {
        ctx.warn("replaced " +
                 count(r.invalidNormals, "zero-length or NaN vertex normal") +
                 " by the geometric normal");
    }
    if (r.pointOrLinePrimitives) {
        ctx.warn("skipped " + count(r.pointOrLinePrimitives, "primitive") +
                 " of mode POINTS/LINES (only triangles are rendered)");
    }
    if (r.unknownModePrimitives)
        ctx.warn("skipped " + count(r.unknownModePrimitives, "primitive") +
                 " of unknown mode");
    if (r.primitivesWithoutPosition)
        ctx.warn("skipped " + count(r.primitivesWithoutPosition, "primitive") +
                 " without POSITION");
    if (r.primitivesWithoutMaterial) {
        ctx.warn("primitive without material: default grey Lambertian (" +
                 count(r.primitivesWithoutMaterial, "primitive") + ")");
    }
    if (r.primitivesMissingTexCoord) {
        ctx.warn(count(r.primitivesMissingTexCoord, "primitive") +
                 " lack the TEXCOORD set their baseColor texture uses: uv (0, 0) used");
    }
    if (r.morphTargetPrimitives)
        ctx.warn("morph targets ignored on " +
                 count(r.morphTargetPrimitives, "primitive"));
    if (r.vertexColorPrimitives)
        ctx.warn("COLOR_0 vertex colours ignored on " +
                 count(r.vertexColorPrimitives, "primitive"));
}

}  // namespace pf::gltf
