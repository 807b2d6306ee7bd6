#include "bench_run.h"

#include <chrono>
#include <cmath>
#include <sstream>

#include "common/log.h"
#include "error_metrics.h"
#include "image/image_io.h"
#include "render/renderer.h"
#include "render/usefulness_shares.h"
#include "stage_rates.h"

namespace pf::bench {
namespace {

const std::vector<std::string> kProgressColumns{
    "scene", "builder", "estimator", "config", "width", "height", "photonsPerPass", "causticPhotonsPerPass",
    "pass", "samplesPerPixel",
    "seconds", "traceMs", "buildMs", "estimateMs", "eyeMs", "shadowMs", "otherMs", "photonsEmitted",
    "photonsStored", "photonsDropped", "eyeRays", "shadowRays", "relMse", "rmse", "meanRatio", "errorEstimate",
    "nonFinitePixels", "nonFiniteSamples", "truncatedSearches", "globalUsefulPerEmitted",
    "causticUsefulPerEmitted", "causticEstimateMs", "causticEstimateShare", "relMseBlocks4", "relMseBlocks16",
    "reference"};
const std::vector<std::string> kStageColumns{"scene", "builder", "estimator", "pass", "stage",
                                             "ms", "deltaMs", "launches"};
const std::vector<std::string> kRateColumns{
    "scene", "builder", "estimator", "width", "height", "pixels", "passes", "photonsPerPass",
    "causticPhotonsPerPass", "photonsEmitted", "photonsStored", "photonsDropped", "traceMs", "photonsTracedPerS",
    "buildMs", "photonsBuiltPerS", "estimateMs", "estimateQueriesMin", "estimateQueriesMax", "queriesPerSMin",
    "queriesPerSMax", "eyeRays", "eyeIntersectMs", "eyeRaysPerS", "shadowRays", "shadowMs", "shadowRaysPerS",
    "passSeconds", "device", "stageClock"};
const std::vector<std::string> kCheckColumns{"scene", "builder", "estimator", "check", "ok", "detail"};

std::string configName(const RunSpec& s) { return s.builder + "/" + s.estimator; }

// Records one check; returns 1 when it failed (the failures are summed).
int check(BenchOutputs& out, const RunSpec& spec, const std::string& what, bool ok, const std::string& detail) {
    out.checks.row({spec.scene, spec.builder, spec.estimator, what, ok ? "ok" : "FAIL", detail});
    if (!ok)
        log::error("photonfarm_bench: " + spec.scene + " " + configName(spec) + ": " + what + " failed: " + detail);
    return ok ? 0 : 1;
}

int mapsEstimated(const PhotonPassStats& p) { return (p.trace.caustic > 0 ? 1 : 0) + (p.trace.global > 0 ? 1 : 0); }

void writeStages(BenchOutputs& out, const RunSpec& spec, int pass, const RenderStats& now,
                 const std::map<std::string, gl::StageTime>& before) {
    for (const auto& [name, t] : now.stages) {
        const auto it = before.find(name);
        const double previous = it == before.end() ? 0.0 : it->second.gpuMs;
        out.stages.row({spec.scene, spec.builder, spec.estimator, cell(pass), name, cell(t.gpuMs),
                        cell(t.gpuMs - previous), cell(t.launches)});
    }
}

void writeRates(BenchOutputs& out, const BenchConfig& c, const RunSpec& spec, const RenderStats& s,
                double seconds) {
    const StageGroups g = groupStages(s.stages);
    const StageRates r = stageRates(g, s.photonsEmitted, s.photonsStored, s.eyeRays, s.shadowRays,
                                    mapsEstimated(s.lastPhotonPass));
    out.rates.row({spec.scene, spec.builder, spec.estimator, cell(c.width), cell(c.height),
                   cell(c.width * c.height), cell(s.passes), cell(int(s.lastPhotonPass.counts.photons)),
                   cell(int(s.lastPhotonPass.counts.causticPhotons)), cell(s.photonsEmitted),
                   cell(s.photonsStored), cell(s.photonsDropped), cell(g.traceMs), cell(r.photonsTracedPerS),
                   cell(g.buildMs), cell(r.photonsBuiltPerS), cell(g.estimateMs), cell(r.queriesMin),
                   cell(r.queriesMax), cell(r.queriesPerSMin), cell(r.queriesPerSMax), cell(s.eyeRays),
                   cell(g.eyeIntersectMs), cell(r.eyeRaysPerS), cell(s.shadowRays), cell(g.shadowMs),
                   cell(r.shadowRaysPerS), cell(seconds), out.device, s.stageClock});
}

std::string fmt(double v) { return cell(v); }

// The checks that make a fast wrong result fail: no non-finite pixel at any
// checkpoint, no non-finite sample dropped by the renderer (it replaces them, so the
// image alone would hide them), and the final image near its reference.
int finalChecks(BenchOutputs& out, const RunSpec& spec, const BenchConfig& c, const Image& image,
                uint64_t nonFinitePixels, uint64_t nonFiniteSamples, const Reference& reference) {
    int failures = check(out, spec, "finite pixels", nonFinitePixels == 0,
                         std::to_string(nonFinitePixels) + " non-finite pixels over all checkpoints");
    failures += check(out, spec, "no non-finite samples", nonFiniteSamples == 0,
                      std::to_string(nonFiniteSamples) + " non-finite samples dropped by the renderer");
    if (reference.kind == Reference::Kind::kNone) return failures;
    const ImageComparison e = compareImages(image, reference.image);
    const double deviation = std::abs(e.meanRatio - 1.0);
    failures += check(out, spec, "mean within " + fmt(reference.maxMeanDeviation) + " of reference",
                      std::isfinite(deviation) && deviation <= reference.maxMeanDeviation,
                      "mean ratio " + fmt(e.meanRatio) + " (" + reference.source + ")");
    failures += check(out, spec, "relMSE below " + fmt(reference.maxRelMse),
                      std::isfinite(e.relMse) && e.relMse <= reference.maxRelMse,
                      "relMSE " + fmt(e.relMse) + " after " + std::to_string(c.passes) + " passes");
    return failures;
}

}  // namespace

BenchOutputs::BenchOutputs(const std::filesystem::path& outDir)
    : progress(outDir / "progress.csv", kProgressColumns),
      stages(outDir / "stages.csv", kStageColumns),
      rates(outDir / "rates.csv", kRateColumns),
      checks(outDir / "checks.csv", kCheckColumns),
      imageDir(outDir / "images") {}

ConfigResult runConfiguration(const BenchConfig& c, const RunSpec& spec, const Scene& scene,
                              const Reference& reference, BenchOutputs& out) {
    RenderSettings settings;
    settings.width = c.width;
    settings.height = c.height;
    settings.passes = c.passes;
    settings.seed = c.seed;
    settings.photons = c.photons;
    settings.causticPhotons = c.causticPhotons;
    settings.emissionGuide = c.emissionGuide;
    settings.cameraConnections = c.cameraConnections;
    settings.photonMap = settingNamed<PhotonMapBuilderKind>(spec.builder);
    settings.estimator = settingNamed<Estimator>(spec.estimator);
    // llvmpipe compiles a program's machine code at its first dispatch, not at link
    // (Mesa's disk cache keeps it for later processes), so a cold first pass would
    // time the compiler. One untimed pass of a throwaway renderer with the same
    // settings compiles every program the timed one runs; Mitsuba's peer warms up
    // the same way (bench/peer/render_mitsuba.py).
    {
        RenderSettings warmUp = settings;
        warmUp.passes = 1;
        Renderer warm(scene, warmUp);
        warm.renderPass();
    }
    Renderer renderer(scene, settings);

    ConfigResult result;
    const std::vector<int> checkpoints = checkpointPasses(c.passes);
    size_t next = 0;
    std::map<std::string, gl::StageTime> before;
    Image image;
    uint64_t nonFiniteTotal = 0;
    for (int pass = 1; pass <= c.passes; ++pass) {
        // Only the pass is timed: renderPass() ends waiting for the GPU (its profiler
        // collects every pass), so the wall clock around it is the pass's cost.
        const auto t0 = std::chrono::steady_clock::now();
        renderer.renderPass();
        result.seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        if (next >= checkpoints.size() || pass != checkpoints[next]) continue;
        ++next;
        image = renderer.image();
        const float estimate = renderer.errorEstimate();
        const RenderStats s = renderer.stats();
        const StageGroups g = groupStages(s.stages);
        // The last counted photon pass's usefulness (NaN before one was counted, and
        // without photons), and the caustic estimate's share of the passes' GPU time.
        UsefulShares useful{std::nan(""), std::nan("")};
        if (s.lastPhotonPass.usefulness.measured) useful = usefulShares(s.lastPhotonPass);
        const double causticShare = g.passMs() > 0 ? g.causticEstimateMs / g.passMs() : std::nan("");
        ImageComparison e;
        e.nonFinite = countNonFinite(image);
        if (reference.kind != Reference::Kind::kNone) e = compareImages(image, reference.image);
        else e.relMse = e.rmse = e.meanRatio = e.relMseBlocks4 = e.relMseBlocks16 = std::nan("");
        nonFiniteTotal += e.nonFinite;
        result.finalRelMse = e.relMse;
        out.progress.row({spec.scene, spec.builder, spec.estimator, configName(spec), cell(c.width),
                          cell(c.height), cell(int(s.lastPhotonPass.counts.photons)),
                          cell(int(s.lastPhotonPass.counts.causticPhotons)), cell(pass), cell(s.passes),
                          cell(result.seconds),
                          cell(g.traceMs), cell(g.buildMs), cell(g.estimateMs), cell(g.eyeMs), cell(g.shadowMs),
                          cell(g.otherMs), cell(s.photonsEmitted), cell(s.photonsStored), cell(s.photonsDropped),
                          cell(s.eyeRays), cell(s.shadowRays), cell(e.relMse), cell(e.rmse), cell(e.meanRatio),
                          cell(double(estimate)), cell(e.nonFinite), cell(s.nonFiniteSamples),
                          cell(s.truncatedSearches), cell(useful.global), cell(useful.caustic),
                          cell(g.causticEstimateMs), cell(causticShare), cell(e.relMseBlocks4),
                          cell(e.relMseBlocks16), reference.kindName()});
        writeStages(out, spec, pass, s, before);
        before = s.stages;
        if (pass == c.passes) writeRates(out, c, spec, s, result.seconds);
    }
    writeExr(out.imageDir / (spec.scene + "__" + spec.builder + "_" + spec.estimator + ".exr"), image,
             {{"settings", settings.toJson().dump()}, {"renderer", out.device}});
    result.failures = finalChecks(out, spec, c, image, nonFiniteTotal, renderer.stats().nonFiniteSamples, reference);
    return result;
}

}  // namespace pf::bench
