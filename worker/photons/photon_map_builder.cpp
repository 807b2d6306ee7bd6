#include "photons/photon_map_builder.h"

#include "common/check.h"
#include "common/error.h"
#include "photons/bitonic_builder.h"
#include "photons/counting_builder.h"
#include "photons/grow_buffer.h"
#include "photons/stencil_builder.h"
#include "shared/bindings.h"

namespace pf {

void PhotonMap::bind() const {
    grid.bindStorage(BINDING_PHOTON_GRID);
    cellStartTexels.bindUnit(TEXUNIT_CELL_START);
    cellCountTexels.bindUnit(TEXUNIT_CELL_COUNT);
    photonTexels.bindUnit(TEXUNIT_GRID_PHOTONS);
}

void preparePhotonMap(PhotonMap& out, const gpu::GpuPhotonGrid& grid, uint64_t photonSlots) {
    const size_t cells = grid.dims.w;
    growBuffer(out.grid, sizeof(gpu::GpuPhotonGrid));
    // Read as buffer textures (bind()): GL_MAX_TEXTURE_BUFFER_SIZE, 2^27 texels on
    // llvmpipe and NVIDIA, is 44 million photons a map, more than any budget plans.
    PF_CHECK_LE(photonSlots * (sizeof(gpu::GpuPhoton) / 16), gl::BufferTexture::maxTexels());
    PF_CHECK_LE(uint64_t(cells), gl::BufferTexture::maxTexels());
    if (growBuffer(out.cellStart, cells * sizeof(uint32_t)) || !out.cellStartTexels)
        out.cellStartTexels = gl::BufferTexture(out.cellStart, GL_R32UI);
    if (growBuffer(out.cellCount, cells * sizeof(uint32_t)) || !out.cellCountTexels)
        out.cellCountTexels = gl::BufferTexture(out.cellCount, GL_R32UI);
    if (growBuffer(out.photons, photonSlots * sizeof(gpu::GpuPhoton)) || !out.photonTexels)
        out.photonTexels = gl::BufferTexture(out.photons, GL_RGBA32UI);
}

std::vector<std::string> photonMapBuilderNames() { return settingNames<PhotonMapBuilderKind>(); }

std::unique_ptr<PhotonMapBuilder> makePhotonMapBuilder(PhotonMapBuilderKind kind) {
    switch (kind) {
        case PhotonMapBuilderKind::kBitonic: return std::make_unique<BitonicBuilder>();
        case PhotonMapBuilderKind::kStencil: return std::make_unique<StencilBuilder>();
        case PhotonMapBuilderKind::kCounting: return std::make_unique<CountingBuilder>();
    }
    PF_CHECK(false);
    return nullptr;
}

std::unique_ptr<PhotonMapBuilder> makePhotonMapBuilder(const std::string& name) {
    if (std::optional<PhotonMapBuilderKind> kind = parseSetting<PhotonMapBuilderKind>(name))
        return makePhotonMapBuilder(*kind);
    std::string valid;
    for (const std::string& n : photonMapBuilderNames()) valid += (valid.empty() ? "'" : ", '") + n + "'";
    throw SettingsError("makePhotonMapBuilder(): unknown photon map builder '" + name +
                        "' (valid: " + valid + ")");
}

}  // namespace pf
