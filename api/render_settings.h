// Render settings: the one set of knobs the CLI, the worker and (later) the server
// read, validated in one place. The JSON form is described by
// api/render_settings.schema.json; tests/unit/api/render_settings_test.cpp fails when
// this table and the schema drift apart.
//
// | key        | type    | default | meaning                                   | limit        |
// |------------|---------|---------|-------------------------------------------|--------------|
// | width      | integer | 640     | image width in pixels                     | 1 .. 16384   |
// | height     | integer | 480     | image height in pixels                    | 1 .. 16384   |
// | passes     | integer | 16      | progressive passes (one sample per pixel) | 1 .. 1000000 |
// | timeLimit  | number  | 0       | stop after this many seconds; 0: no limit | 0 .. 604800  |
// | seed       | integer | 1       | random seed: same seed, same image        | 0 .. 2^32-1  |
// | camera     | integer | -1      | glTF camera index; -1: first or framing   | -1 .. 65535  |
// | maxDepth   | integer | 8       | specular bounces an eye path may take     | 1 .. 64      |
// | exposure   | number  | 0       | PNG exposure in stops                     | -20 .. 20    |
// | toneCurve  | string  | "clamp" | PNG tone curve: "clamp" or "aces"         |              |
#pragma once

#include <cstdint>
#include <string>

#include <nlohmann/json.hpp>

namespace pf {

struct RenderSettings {
    int width = 640;
    int height = 480;
    int passes = 16;
    double timeLimit = 0.0;
    uint32_t seed = 1;
    int camera = -1;
    int maxDepth = 8;
    float exposure = 0.0f;
    std::string toneCurve = "clamp";

    // Reads the keys present over the defaults. Unknown keys, wrong types and values
    // outside the limits raise SettingsError naming the key (as a JSON pointer).
    static RenderSettings fromJson(const nlohmann::json& json);
    nlohmann::json toJson() const;
    // Raises SettingsError for a value outside its limit.
    void validate() const;
};

}  // namespace pf
