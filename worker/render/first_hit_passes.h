// Binds and dispatches shaders/render/first_hit_passes.comp: the render passes a
// compositor reads (docs/render_passes.md) — depth, normal, position, albedo, denoising
// normal, object and material index — from each camera ray's first hit, summed per pixel on the device over
// the passes and read back, divided, only with the image (Renderer::image); the albedo
// and the denoising normal follow mirrors and glass to the first other surface. Made only
// when RenderSettings::renderPasses lists one; each listed pass is a variant define of
// the shader, so what is not asked is not compiled.
//   in:  the eye wave's RAYS_IN and HITS after its first intersect (EyePasses binds
//        them), the scene's buffer textures and FrameBlock (the Renderer binds them)
//   out: FIRST_HIT_PIXELS, a GpuFirstHitPixel a pixel (shaders/shared/types.h)
// The sums are the current camera's, like the image's: setCamera() and restore() clear
// them; a checkpoint does not carry them yet (a resumed render's passes start again).
#pragma once

#include <cstdint>
#include <vector>

#include "api/setting_enums.h"
#include "gl/buffer.h"
#include "gl/compute_program.h"
#include "gl/shader_library.h"
#include "image/image.h"
#include "render/image_bands.h"

namespace pf {

class FirstHitPasses {
public:
    static constexpr uint32_t kNoNode = 0xffffffffu;  // the shader's NO_NODE: index -1
    // `triangleNodes`: the glTF node of each triangle slot (BVH order, kNoNode where
    // unknown), one a triangle when objectIndex is asked, else unread.
    FirstHitPasses(const std::vector<RenderPass>& passes, const std::vector<uint32_t>& triangleNodes,
                   const gl::Defines& variant, const ImageBands& bands);

    // After the intersect of bounce `depth` of the wave from `firstPixel` (one band):
    // at depth 0 adds its camera rays to the sums; deeper, the albedo of the paths that
    // went through a mirror or glass (only with albedo or denoisingNormal asked:
    // otherwise nothing is dispatched). `queue`: the wave's GpuQueue (its ray count and dispatch arguments);
    // `waveSize`: its radiance slots per layer.
    void add(uint32_t firstPixel, uint32_t depth, uint32_t waveSize, const gl::Buffer& queue);
    void clear() { m_pixels.clear(); }
    // The passes in the order asked, as Blender names them (Depth.Z, Normal.XYZ, ...).
    std::vector<ImageLayer> read(int width, int height) const;
    size_t bytes() const { return m_pixels.size() + m_triangleNodes.size(); }

    // The shader's variant defines for `passes` (PASS_DEPTH, ...: 1 for each asked).
    static gl::Defines definesFor(const std::vector<RenderPass>& passes);
    // Blender's pass name and channels for `pass` ("Depth", {"Z"}).
    static ImageLayer layerOf(RenderPass pass);

private:
    std::vector<RenderPass> m_passes;
    bool m_pastSpecular = false;  // albedo or denoisingNormal: also after the deeper intersects
    ImageBands m_bands;
    gl::Buffer m_pixels, m_triangleNodes;
    gl::ComputeProgram m_program;
};

}  // namespace pf
