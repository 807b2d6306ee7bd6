// Binds and dispatches shaders/photons/grid_scan.comp: the exclusive prefix sum of
// a uint buffer on the GPU (counting build, step 2), any length up to 2^32 - 1.
// A level scans blocks of kBlock values and writes one total per block; the totals
// are scanned by the next level (recursively, until one block remains) and added
// back. 2^24 cells take three levels: 2^24 -> 2^15 -> 2^6 -> done.
#pragma once

#include <cstdint>
#include <vector>

#include "gl/buffer.h"
#include "gl/compute_program.h"
#include "shared/bindings.h"
#include "shared/photon_build.h"

namespace pf {

class GridScanPass {
public:
    static constexpr uint32_t kItemsPerThread = SCAN_PER_THREAD;
    static constexpr uint32_t kBlock = WORKGROUP_SIZE * kItemsPerThread;

    GridScanPass();

    // sums[i] = values[0] + ... + values[i-1] for i < count. With emptyIsZero,
    // sums[i] = 0 wherever values[i] == 0 (buildPhotonGridReference()'s cellStart).
    // `values` and `sums` must be different buffers.
    void run(const gl::Buffer& values, gl::Buffer& sums, uint32_t count, bool emptyIsZero = false);

private:
    struct Level {
        gl::Buffer totals;   // one per block of the level below
        gl::Buffer scanned;  // their exclusive prefix sum
    };
    void scanLevel(const gl::Buffer& values, gl::Buffer& sums, uint32_t count, size_t level,
                   bool emptyIsZero);

    gl::ComputeProgram m_blocks;
    gl::ComputeProgram m_add;
    std::vector<Level> m_levels;
};

}  // namespace pf
