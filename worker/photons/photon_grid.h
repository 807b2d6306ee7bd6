// The uniform grid of the photon map (Purcell et al. 2003, §2.2): its layout
// (GpuPhotonGrid, shaders/shared/photon_types.h), how its resolution is chosen, and
// the CPU reference build that every GPU builder must match.
#pragma once

#include <cstdint>
#include <vector>

#include "gl/gpu_types.h"
#include "scene/scene.h"
#include "shared/photon_types.h"

namespace pf {

// Cells are cubes. With no override, the cell size is chosen so that a cell holds
// about `photonsPerCell` photons if they spread over the scene's surface area
// (photons live on surfaces, so density follows area, not volume), and never more
// than `maxCells` cells exist. `cellSize` > 0 overrides the choice.
struct PhotonGridOptions {
    float photonsPerCell = 8.0f;
    uint32_t maxCells = 1u << 24;
    float cellSize = 0.0f;
};

gpu::GpuPhotonGrid choosePhotonGrid(const Bounds& bounds, double surfaceArea, uint32_t photonCount,
                                    const PhotonGridOptions& options = {});

// Cell key of a position, exactly as the shaders compute it (lib/photon_grid.glsl).
uint32_t photonCellKey(const gpu::GpuPhotonGrid& grid, const glm::vec3& p);

// The exact map on the CPU: photons stably sorted by cell key.
struct PhotonGridReference {
    std::vector<uint32_t> cellStart;  // per cell; 0 for empty cells
    std::vector<uint32_t> cellCount;  // per cell
    std::vector<gpu::GpuPhoton> photons;  // in cell order, stable within a cell
    std::vector<uint32_t> order;          // photons[i] is input photon order[i]
};

PhotonGridReference buildPhotonGridReference(const std::vector<gpu::GpuPhoton>& photons,
                                             const gpu::GpuPhotonGrid& grid);

}  // namespace pf
