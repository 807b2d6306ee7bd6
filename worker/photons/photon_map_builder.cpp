#include "photons/photon_map_builder.h"

#include "common/error.h"
#include "photons/bitonic_builder.h"
#include "photons/counting_builder.h"
#include "photons/grow_buffer.h"
#include "photons/stencil_builder.h"
#include "shared/bindings.h"

namespace pf {

void PhotonMap::bind() const {
    grid.bindStorage(BINDING_PHOTON_GRID);
    cellStart.bindStorage(BINDING_CELL_START);
    cellCount.bindStorage(BINDING_CELL_COUNT);
    photons.bindStorage(BINDING_GRID_PHOTONS);
}

void preparePhotonMap(PhotonMap& out, const gpu::GpuPhotonGrid& grid, uint64_t photonSlots) {
    const size_t cells = grid.dims.w;
    growBuffer(out.grid, sizeof(gpu::GpuPhotonGrid));
    growBuffer(out.cellStart, cells * sizeof(uint32_t));
    growBuffer(out.cellCount, cells * sizeof(uint32_t));
    growBuffer(out.photons, photonSlots * sizeof(gpu::GpuPhoton));
}

std::vector<std::string> photonMapBuilderNames() { return {"bitonic", "stencil", "counting"}; }

std::unique_ptr<PhotonMapBuilder> makePhotonMapBuilder(const std::string& name) {
    if (name == "bitonic") return std::make_unique<BitonicBuilder>();
    if (name == "stencil") return std::make_unique<StencilBuilder>();
    if (name == "counting") return std::make_unique<CountingBuilder>();
    std::string valid;
    for (const std::string& n : photonMapBuilderNames()) valid += (valid.empty() ? "'" : ", '") + n + "'";
    throw SettingsError("makePhotonMapBuilder(): unknown photon map builder '" + name +
                        "' (valid: " + valid + ")");
}

}  // namespace pf
