#include "scene/gltf_environment.h"

#include <cmath>

#include "common/error.h"

namespace pf::gltf {
namespace {

[[noreturn]] void fail(const std::string& why) {
    throw SceneError(std::string("GltfLoader::readEnvironment(): ") + kEnvironmentExtension + ": " + why);
}

float finiteNumber(const tinygltf::Value& v, const char* key, bool nonNegative) {
    const tinygltf::Value& n = v.Get(key);
    const double x = n.IsNumber() ? n.GetNumberAsDouble() : std::nan("");
    if (!std::isfinite(x) || (nonNegative && x < 0))
        fail(std::string("'") + key + "' must be a finite " + (nonNegative ? "non-negative " : "") + "number");
    return float(x);
}

}  // namespace

void readEnvironment(Context& ctx, const FileAccessPolicy& policy) {
    const auto it = ctx.model.extensions.find(kEnvironmentExtension);
    if (it == ctx.model.extensions.end()) return;
    const tinygltf::Value& v = it->second;
    if (!v.IsObject()) fail("the root extension must be an object");
    EnvironmentLight env;
    for (const std::string& key : v.Keys())
        if (key != "color" && key != "strength" && key != "rotation" && key != "uri" && key != "extras" &&
            key != "extensions")
            fail("unknown member '" + key + "'");
    if (v.Has("color")) {
        const tinygltf::Value& c = v.Get("color");
        if (!c.IsArray() || c.ArrayLen() != 3) fail("'color' must be an array of three numbers");
        for (int k = 0; k < 3; ++k) {
            const tinygltf::Value& x = c.Get(k);
            const double n = x.IsNumber() ? x.GetNumberAsDouble() : std::nan("");
            if (!std::isfinite(n) || n < 0) fail("'color' must be three finite non-negative numbers");
            env.color[k] = float(n);
        }
    }
    if (v.Has("strength")) env.strength = finiteNumber(v, "strength", true);
    if (v.Has("rotation")) env.rotation = finiteNumber(v, "rotation", false);
    if (v.Has("uri")) {
        const tinygltf::Value& u = v.Get("uri");
        if (!u.IsString() || u.Get<std::string>().empty()) fail("'uri' must be a non-empty string");
        const std::string uri = u.Get<std::string>();
        if (uri.rfind("data:", 0) == 0)
            fail("'uri' is a data: URI; the environment image must be a file beside the glTF (.hdr or .exr)");
        if (policy.baseDirForTinygltf().empty())
            fail("the image '" + uri +
                 "' is a file beside the glTF, which a scene loaded from memory (a .glb, or one uploaded to the "
                 "farm) cannot reach yet: render the .gltf with photonfarm render, or give a colour");
        env.image = policy.resolveUri(uri).string();  // throws a SceneError naming a refused URI
    }
    if (!(env.strength > 0) || !(env.color.x > 0 || env.color.y > 0 || env.color.z > 0))
        ctx.warn(std::string(kEnvironmentExtension) + ": its colour x strength is 0: it lights nothing");
    ctx.scene.environment = env;
}

}  // namespace pf::gltf
