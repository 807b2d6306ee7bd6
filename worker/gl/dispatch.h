// The only way GPU work is launched: `dispatch("render: intersect", program, n)`.
// Each launch opens a KHR_debug group with its name (visible in GPU debuggers),
// times itself with a GL_TIME_ELAPSED query when a profiler is installed, raises any
// GL error as GlError naming the pass, and ends with a memory barrier, so that every
// pass sees what the passes before it wrote.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "gl/buffer.h"
#include "gl/compute_program.h"

namespace pf::gl {

struct StageTime {
    double gpuMs = 0;    // summed GL_TIME_ELAPSED
    uint64_t launches = 0;
};

// Collects per-stage GPU times. Queries are read back in collect(), which waits for
// the GPU, so call it once per pass, never per dispatch.
//
// On a software renderer (llvmpipe) GL_TIME_ELAPSED does not measure the work, which
// runs on CPU threads; there each stage is timed by the wall clock between two
// glFinish calls instead (`clock()` says which). PHOTONFARM_STAGE_CLOCK=gpu|wall
// overrides the choice.
class GpuProfiler {
public:
    GpuProfiler();
    ~GpuProfiler();
    GpuProfiler(const GpuProfiler&) = delete;
    GpuProfiler& operator=(const GpuProfiler&) = delete;

    void begin(std::string_view stage);
    void end();
    void collect();
    const std::map<std::string, StageTime>& stages() const { return m_stages; }
    void reset() { m_stages.clear(); }
    const char* clock() const { return m_wallClock ? "wall (glFinish around each stage)" : "GL_TIME_ELAPSED"; }

private:
    bool m_wallClock = false;
    double m_wallStart = 0;
    std::string m_wallStage;
    struct Pending {
        GLuint query;
        std::string stage;
    };
    std::vector<GLuint> m_free;
    std::vector<Pending> m_pending;
    std::map<std::string, StageTime> m_stages;
};

// Installs the profiler that dispatch() reports to on this thread (nullptr: none).
void setProfiler(GpuProfiler* profiler);
GpuProfiler* profiler();

struct Groups {
    GLuint x = 0, y = 1, z = 1;
};
// Work groups for `threads` one-dimensional invocations (shaders/lib/dispatch.glsl).
Groups groupsFor(uint64_t threads);

void dispatch(std::string_view name, const ComputeProgram& program, uint64_t threads);
// Groups are read by the GPU from `args` at `offset` (three uints), no host round trip.
void dispatchIndirect(std::string_view name, const ComputeProgram& program, const Buffer& args,
                      size_t offset);

// Waits until the GPU has finished all work issued so far.
void finish();

}  // namespace pf::gl
