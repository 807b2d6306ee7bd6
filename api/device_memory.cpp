#include "api/device_memory.h"

#include <algorithm>

#include "common/error.h"

namespace pf {

using namespace device_bytes;

namespace {

std::string mib(size_t bytes) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.0f MiB", double(bytes) / double(1 << 20));
    return buf;
}

}  // namespace

SceneCounts sceneCountsFromTriangles(size_t triangles, size_t texels, bool sppm, bool photons) {
    // Measured on the scenes in scenes/ and generated meshes: a smooth mesh has about
    // one distinct (normal, uv) corner per two triangles, a flat one up to three; the
    // wide BVH has about one node per two triangles. The upper ends keep the estimate
    // from passing a job that the worker then refuses.
    SceneCounts c;
    c.triangles = triangles;
    c.vertices = triangles * 3 / 2;
    c.bvhNodes = triangles / 2 + 1;
    c.texels = texels;
    c.sppm = sppm;
    c.photons = photons;
    c.cameraConnections = sppm && photons;  // planDeviceMemory also asks the setting
    return c;
}

size_t DeviceMemoryPlan::total() const {
    size_t t = 0;
    for (const DeviceMemoryPart& p : parts) t += p.bytes;
    return t;
}

nlohmann::json DeviceMemoryPlan::toJson() const {
    nlohmann::json parts_ = nlohmann::json::object();
    for (const DeviceMemoryPart& p : parts) parts_[p.what] = p.bytes;
    return {{"totalBytes", total()}, {"parts", parts_}};
}

DeviceMemoryPlan planDeviceMemory(const SceneCounts& c, const RenderSettings& s) {
    DeviceMemoryPlan plan;
    const size_t pixels = size_t(s.width) * size_t(s.height);
    const size_t layers = 1 + size_t(s.finalGather);
    plan.parts.push_back({"the scene's triangles and BVH",
                          c.triangles * (kTriangle + kTriangleShading) +
                              c.vertices * kVertex + c.bvhNodes * kBvhNode,
                          "fewer triangles (simplify or decimate the meshes)"});
    if (c.texels > 0)
        plan.parts.push_back({"the textures", c.texels * kTexel, "smaller textures"});
    if (c.environmentBytes > 0)
        plan.parts.push_back({"the environment image and its distribution", c.environmentBytes,
                              "a smaller environment image"});
    // Even and odd sums and the resolved mean (3 floats a pixel each), the display word.
    plan.parts.push_back({"the image buffers", pixels * (3 * 3 * sizeof(float) + sizeof(uint32_t)),
                          "a smaller --width/--height"});
    if (c.sppm)
        plan.parts.push_back({"SPPM's per-pixel statistics", pixels * layers * 2 * kSppmPixel,
                              "a smaller image, fewer --final-gather rays, or --estimator progressive"});
    const size_t wave = std::min(pixels, kMaxWavePaths / layers) * layers;
    // The wave is as many paths as pixels, at most kMaxWavePaths, times the gather layers.
    plan.parts.push_back({"the eye wavefront", wave * kEyePath,
                          s.finalGather > 0 ? "fewer --final-gather rays"
                          : pixels < kMaxWavePaths ? "a smaller --width/--height"
                                                   : "none: at most 2^20 paths a wave"});
    if (c.photons && s.mostPhotonsPerPass() > 0) {
        // PhotonMaps: the global buffer holds 4 stored photons an emitted one, the caustic
        // one as many as emitted, each at most kMaxStoredPhotons; each map's grid copy
        // holds as many again.
        const size_t photons = size_t(s.mostPhotonsPerPass());
        const size_t stored =
            std::min<size_t>(photons, kMaxStoredPhotons) + std::min<size_t>(4 * photons, kMaxStoredPhotons);
        plan.parts.push_back({"the photon maps", 2 * stored * kPhoton, "fewer --photons"});
    }
    if (c.photons && c.cameraConnections && s.cameraConnections != CameraConnectionsMode::kOff) {
        // A light vertex per caustic photon the caustic buffer holds (as many as the maps'
        // part counts for it), and the pixels' splat.
        const size_t caustic = std::min<size_t>(size_t(std::max(s.mostPhotonsPerPass(), 0)), kMaxStoredPhotons);
        plan.parts.push_back({"the camera connections", caustic * kLightVertex + pixels * kCameraSplat,
                              "--camera-connections off, fewer --caustic-photons or a smaller image"});
    }
    if (!s.renderPasses.empty()) {
        // render/first_hit_passes.h: a pixel's sums, and each triangle's node for objectIndex.
        const size_t nodes = s.wants(RenderPass::kObjectIndex) ? c.triangles * kTriangleNode : 0;
        plan.parts.push_back({"the render passes", pixels * kFirstHitPixel + nodes,
                              "fewer --render-passes or a smaller image"});
    }
    return plan;
}

void checkDeviceMemory(const DeviceMemoryPlan& plan, size_t budget, const std::string& source) {
    const size_t total = plan.total();
    if (budget == 0 || total <= budget) return;
    std::vector<DeviceMemoryPart> parts = plan.parts;
    std::sort(parts.begin(), parts.end(), [](const auto& a, const auto& b) { return a.bytes > b.bytes; });
    std::string message = "the render needs " + mib(total) + " of device memory, " + mib(total - budget) +
                          " more than the " + mib(budget) + " " + source + "; the largest parts: ";
    for (size_t i = 0; i < std::min<size_t>(2, parts.size()); ++i)
        message += (i ? "; " : "") + parts[i].what + " " + mib(parts[i].bytes) + " (" + parts[i].knob + ")";
    throw SettingsError(message);
}

}  // namespace pf
