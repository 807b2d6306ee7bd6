// What one benchmark run does: the scenes, the configurations (photon-map builder x
// estimator), the image size, passes and photons, and where results go. Read from
// the command line (photonfarm_bench --help prints this table):
//
// | option            | default (full / --quick)                 | meaning                          |
// |-------------------|------------------------------------------|----------------------------------|
// | --quick           | off                                      | tiny smoke run (CTest BenchQuick)|
// | --scenes a,b      | all 7 / furnace,point_over_plane         | scenes/<name>.gltf               |
// | --builders a,b    | bitonic,stencil,counting                 | RenderSettings::photonMap        |
// | --estimators a,b  | auto,sppm,progressive,knn,radius         | RenderSettings::estimator        |
// | --width, --height | 96x72 / 32x24                            | image size                       |
// | --passes N        | 64 / 4                                   | last pass; checkpoints 1,2,4,..,N|
// | --photons N|auto  | 20000 / 5000                             | photons emitted per pass ("auto": the engine's default, render/photon_budget.h) |
// | --caustic-photons N|auto | 100000 (the tables' count; "auto": half of --photons) | photons aimed at mirrors/glass a pass (scenes with them) |
// | --emission-guide auto|all|off | auto                          | RenderSettings::emissionGuide (photons/emission_guide.h) |
// | --camera-connections auto|off|only | auto                     | RenderSettings::cameraConnections (lib/camera_connection.glsl) |
// | --seed N          | 1                                        | render seed (references use 1000+)|
// | --out DIR         | bench/results / bench/results-quick      | CSVs, final images, references   |
// | --reference-dir D | bench/references                         | <scene>.exr long renders         |
// | --scene-dir D     | scenes                                   | where <scene>.gltf files are     |
// | --references-only | off                                      | write <out>/references and stop  |
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "api/setting_enums.h"

namespace pf::bench {

struct BenchConfig {
    bool quick = false;
    bool referencesOnly = false;  // only write the references (analytic ones at this size)
    std::vector<std::string> scenes;
    std::vector<std::string> builders{"bitonic", "stencil", "counting"};
    std::vector<std::string> estimators{"auto", "sppm", "progressive", "knn", "radius"};
    int width = 96, height = 72;
    int passes = 64;
    int photons = 20000;            // RenderSettings::kAutoPhotons: "auto"
    int causticPhotons = 100000;    // RenderSettings::kAutoPhotons: "auto"
    EmissionGuideMode emissionGuide = EmissionGuideMode::kAuto;
    CameraConnectionsMode cameraConnections = CameraConnectionsMode::kAuto;
    uint32_t seed = 1;
    std::filesystem::path outDir, referenceDir, sceneDir;
};

// Parses the command line over the defaults of the mode (--quick or full).
// Raises std::invalid_argument naming the bad option; `help` is set for --help.
BenchConfig parseBenchConfig(int argc, char** argv, bool* help);
const char* benchUsage();

// Passes after which the image is measured: 1, 2, 4, ... and always the last one.
std::vector<int> checkpointPasses(int passes);

}  // namespace pf::bench
