// A real multi-camera glTF for batch tests: scenes/cornell_box.glb (one camera) with
// more camera nodes added beside the first, written back as a valid GLB.
#pragma once

#include <cstdint>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>

#include <nlohmann/json.hpp>

#include "support/test_paths.h"

namespace pf::test {

inline std::string multiCameraGlb(int cameras) {
    std::ifstream in(scenePath("cornell_box.glb"), std::ios::binary);
    std::ostringstream s;
    s << in.rdbuf();
    const std::string glb = s.str();
    auto u32 = [&](size_t at) {
        uint32_t v;
        std::memcpy(&v, glb.data() + at, 4);
        return v;
    };
    if (glb.size() < 20 || glb.compare(0, 4, "glTF") != 0) throw std::runtime_error("multiCameraGlb: not a GLB");
    const uint32_t jsonLength = u32(12);
    nlohmann::json gltf = nlohmann::json::parse(glb.substr(20, jsonLength));
    const std::string rest = glb.substr(20 + jsonLength);  // the BIN chunk, header and all
    const nlohmann::json camera = gltf["cameras"][0];
    for (int i = 1; i < cameras; ++i) {
        gltf["cameras"].push_back(camera);
        // Side by side along x, each looking down -z like the original.
        gltf["nodes"].push_back({{"name", "camera " + std::to_string(i)},
                                 {"camera", int(gltf["cameras"].size()) - 1},
                                 {"translation", {-0.3 + 0.6 * double(i) / double(cameras), 1.0, 3.9}}});
        gltf["scenes"][0]["nodes"].push_back(int(gltf["nodes"].size()) - 1);
    }
    std::string json = gltf.dump();
    while (json.size() % 4) json += ' ';
    auto put32 = [](std::string& out, uint32_t v) { out.append(reinterpret_cast<const char*>(&v), 4); };
    std::string out = "glTF";
    put32(out, 2);
    put32(out, uint32_t(12 + 8 + json.size() + rest.size()));
    put32(out, uint32_t(json.size()));
    out += "JSON";
    out += json;
    out += rest;
    return out;
}

}  // namespace pf::test
