#include "render/first_hit_passes.h"

#include <algorithm>
#include <cstddef>

#include "common/check.h"
#include "gl/dispatch.h"
#include "gl/gpu_types.h"

namespace pf {
namespace {

// Cycles' depth where nothing was hit (its far value); Blender's compositor reads it as "far".
constexpr float kNoDepth = 1e10f;

const char* defineOf(RenderPass pass) {
    switch (pass) {
        case RenderPass::kDepth: return "PASS_DEPTH";
        case RenderPass::kNormal: return "PASS_NORMAL";
        case RenderPass::kPosition: return "PASS_POSITION";
        case RenderPass::kAlbedo: return "PASS_ALBEDO";
        case RenderPass::kDenoisingNormal: return "PASS_DENOISING_NORMAL";
        case RenderPass::kObjectIndex: return "PASS_OBJECT_INDEX";
        case RenderPass::kMaterialIndex: return "PASS_MATERIAL_INDEX";
    }
    return "PASS_UNKNOWN";
}

}  // namespace

gl::Defines FirstHitPasses::definesFor(const std::vector<RenderPass>& passes) {
    gl::Defines out;
    for (RenderPass p : passes) out.emplace_back(defineOf(p), "1");
    return out;
}

ImageLayer FirstHitPasses::layerOf(RenderPass pass) {
    switch (pass) {
        case RenderPass::kDepth: return {"Depth", {"Z"}, {}};
        case RenderPass::kNormal: return {"Normal", {"X", "Y", "Z"}, {}};
        case RenderPass::kPosition: return {"Position", {"X", "Y", "Z"}, {}};
        case RenderPass::kAlbedo: return {"Denoising Albedo", {"R", "G", "B"}, {}};
        case RenderPass::kDenoisingNormal: return {"Denoising Normal", {"X", "Y", "Z"}, {}};
        case RenderPass::kObjectIndex: return {"IndexOB", {"X"}, {}};
        case RenderPass::kMaterialIndex: return {"IndexMA", {"X"}, {}};
    }
    return {};
}

FirstHitPasses::FirstHitPasses(const std::vector<RenderPass>& passes, const std::vector<uint32_t>& triangleNodes,
                               const gl::Defines& variant, const ImageBands& bands)
    : m_passes(passes), m_bands(bands), m_pixels(size_t(bands.pixels()) * sizeof(gpu::GpuFirstHitPixel)) {
    PF_CHECK(!passes.empty());
    gl::Defines defines = variant;
    for (const auto& d : definesFor(passes)) defines.push_back(d);
    m_program = gl::ComputeProgram("render/first_hit_passes.comp", defines);
    if (std::find(passes.begin(), passes.end(), RenderPass::kObjectIndex) != passes.end())
        m_triangleNodes = gl::Buffer::of(triangleNodes.empty() ? std::vector<uint32_t>{kNoNode} : triangleNodes);
    auto asked = [&](RenderPass p) { return std::find(passes.begin(), passes.end(), p) != passes.end(); };
    m_pastSpecular = asked(RenderPass::kAlbedo) || asked(RenderPass::kDenoisingNormal);
    m_pixels.clear();
}

void FirstHitPasses::add(uint32_t firstPixel, uint32_t depth, uint32_t waveSize, const gl::Buffer& queue) {
    if (depth > 0 && !m_pastSpecular) return;
    const uint32_t band = m_bands.bandOf(firstPixel);
    const size_t pixelBytes = sizeof(gpu::GpuFirstHitPixel);
    m_pixels.bindStorageRange(BINDING_FIRST_HIT_PIXELS, size_t(m_bands.first(band)) * pixelBytes,
                              size_t(m_bands.size(band)) * pixelBytes);
    if (m_triangleNodes) m_triangleNodes.bindStorage(BINDING_TRIANGLE_NODES);
    m_program.set("u_depth", depth);
    m_program.set("u_waveSize", waveSize);
    m_program.set("u_bandFirst", m_bands.first(band));
    const char* name = depth == 0 ? "render: first-hit passes" : "render: albedo through mirrors and glass";
    gl::dispatchIndirect(name, m_program, queue, offsetof(gpu::GpuQueue, rayDispatch));
}

std::vector<ImageLayer> FirstHitPasses::read(int width, int height) const {
    const size_t pixels = size_t(width) * height;
    PF_CHECK_EQ(pixels, size_t(m_bands.pixels()));
    const auto sums = m_pixels.download<gpu::GpuFirstHitPixel>(pixels);
    std::vector<ImageLayer> out;
    for (RenderPass pass : m_passes) {
        ImageLayer layer = layerOf(pass);
        layer.values.reserve(pixels * layer.channels.size());
        for (const gpu::GpuFirstHitPixel& s : sums) {
            // Depth and position over the samples that hit (a blend with the background's
            // far value means nothing); normal and albedo over all samples, as Cycles
            // averages them, so a silhouette's features blend as its colour does.
            const float hits = s.positionHits.w, seen = s.albedo.w;
            const float perHit = hits > 0 ? 1.0f / hits : 0.0f, perSample = seen > 0 ? 1.0f / seen : 0.0f;
            switch (pass) {
                case RenderPass::kDepth: layer.values.push_back(hits > 0 ? s.normalDepth.w * perHit : kNoDepth); break;
                case RenderPass::kNormal:
                    for (int c = 0; c < 3; ++c) layer.values.push_back(s.normalDepth[c] * perSample);
                    break;
                case RenderPass::kPosition:
                    for (int c = 0; c < 3; ++c) layer.values.push_back(s.positionHits[c] * perHit);
                    break;
                case RenderPass::kAlbedo:
                    for (int c = 0; c < 3; ++c) layer.values.push_back(s.albedo[c] * perSample);
                    break;
                case RenderPass::kDenoisingNormal:
                    for (int c = 0; c < 3; ++c) layer.values.push_back(s.denoisingNormal[c] * perSample);
                    break;
                case RenderPass::kObjectIndex: layer.values.push_back(seen > 0 ? s.index.y : -1.0f); break;
                case RenderPass::kMaterialIndex: layer.values.push_back(seen > 0 ? s.index.z : -1.0f); break;
            }
        }
        out.push_back(std::move(layer));
    }
    return out;
}

}  // namespace pf
