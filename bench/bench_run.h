// One configuration of one scene, measured: a progressive render with the given
// builder and estimator, timed pass by pass, its image compared with the reference
// at each checkpoint (bench_config.h), one CSV row per checkpoint, the stage times and
// rates, and the checks that make a fast wrong result fail.
#pragma once

#include <filesystem>
#include <string>

#include "bench_config.h"
#include "csv_writer.h"
#include "references.h"
#include "scene/scene.h"

namespace pf::bench {

// The files every configuration appends to (their columns are in bench_run.cpp).
struct BenchOutputs {
    explicit BenchOutputs(const std::filesystem::path& outDir);
    CsvWriter progress;  // progress.csv: one row per scene x configuration x checkpoint
    CsvWriter stages;    // stages.csv: each named stage's time at each checkpoint
    CsvWriter rates;     // rates.csv: stage rates per scene x configuration
    CsvWriter checks;    // checks.csv: every check, passed or failed
    std::filesystem::path imageDir;
    std::string device;  // GL_RENDERER
};

struct ConfigResult {
    int failures = 0;        // checks failed
    double seconds = 0;      // wall time of the passes (no read-backs, no set-up)
    double finalRelMse = 0;  // NaN without a reference
};

struct RunSpec {
    std::string scene;
    std::string builder;
    std::string estimator;
};

ConfigResult runConfiguration(const BenchConfig& config, const RunSpec& spec, const Scene& scene,
                              const Reference& reference, BenchOutputs& out);

}  // namespace pf::bench
