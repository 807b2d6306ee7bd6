#include "gl/dispatch.h"

#include <chrono>
#include <cstdlib>
#include <string>

#include "common/check.h"
#include "gl/gl_debug.h"
#include "shared/bindings.h"

namespace pf::gl {
namespace {

thread_local GpuProfiler* t_profiler = nullptr;

void launch(std::string_view name, const ComputeProgram& program, auto&& issue) {
    PF_CHECK(program);
    const std::string pass(name);
    glPushDebugGroup(GL_DEBUG_SOURCE_APPLICATION, 0, static_cast<GLsizei>(pass.size()), pass.data());
    if (t_profiler) t_profiler->begin(pass);
    glUseProgram(program.id());
    issue();
    if (t_profiler) t_profiler->end();
    // Texture fetch too: buffer textures read what storage writes left (the photon map).
    glMemoryBarrier(GL_SHADER_STORAGE_BARRIER_BIT | GL_COMMAND_BARRIER_BIT | GL_UNIFORM_BARRIER_BIT |
                    GL_BUFFER_UPDATE_BARRIER_BIT | GL_TEXTURE_FETCH_BARRIER_BIT);
    glPopDebugGroup();
    throwPendingError(pass);
}

}  // namespace

namespace {

double nowMs() {
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now().time_since_epoch())
        .count();
}

bool softwareRenderer() {
    const GLubyte* r = glGetString(GL_RENDERER);
    const std::string name = r ? reinterpret_cast<const char*>(r) : "";
    return name.find("llvmpipe") != std::string::npos || name.find("softpipe") != std::string::npos;
}

}  // namespace

GpuProfiler::GpuProfiler() {
    const char* env = std::getenv("PHOTONFARM_STAGE_CLOCK");
    m_wallClock = env ? std::string(env) == "wall" : softwareRenderer();
}

GpuProfiler::~GpuProfiler() {
    for (const auto& p : m_pending) m_free.push_back(p.query);
    if (!m_free.empty()) glDeleteQueries(static_cast<GLsizei>(m_free.size()), m_free.data());
    if (t_profiler == this) t_profiler = nullptr;
}

void GpuProfiler::begin(std::string_view stage) {
    if (m_wallClock) {
        glFinish();
        m_wallStage = stage;
        m_wallStart = nowMs();
        return;
    }
    GLuint q;
    if (m_free.empty()) {
        glGenQueries(1, &q);
    } else {
        q = m_free.back();
        m_free.pop_back();
    }
    glBeginQuery(GL_TIME_ELAPSED, q);
    m_pending.push_back({q, std::string(stage)});
}

void GpuProfiler::end() {
    if (m_wallClock) {
        glFinish();
        StageTime& s = m_stages[m_wallStage];
        s.gpuMs += nowMs() - m_wallStart;
        s.launches += 1;
        return;
    }
    glEndQuery(GL_TIME_ELAPSED);
}

void GpuProfiler::collect() {
    for (const auto& p : m_pending) {
        GLuint64 ns = 0;
        glGetQueryObjectui64v(p.query, GL_QUERY_RESULT, &ns);
        StageTime& s = m_stages[p.stage];
        s.gpuMs += static_cast<double>(ns) * 1e-6;
        s.launches += 1;
        m_free.push_back(p.query);
    }
    m_pending.clear();
}

void setProfiler(GpuProfiler* profiler) { t_profiler = profiler; }
GpuProfiler* profiler() { return t_profiler; }

Groups groupsFor(uint64_t threads) {
    const uint64_t groups = (threads + WORKGROUP_SIZE - 1) / WORKGROUP_SIZE;
    if (groups == 0) return {0, 1, 1};
    Groups g;
    g.x = static_cast<GLuint>(groups < MAX_GROUPS_X ? groups : MAX_GROUPS_X);
    g.y = static_cast<GLuint>((groups + g.x - 1) / g.x);
    PF_CHECK_LE(g.y, 65535u);
    return g;
}

void dispatch(std::string_view name, const ComputeProgram& program, uint64_t threads) {
    const Groups g = groupsFor(threads);
    launch(name, program, [&] {
        if (g.x) glDispatchCompute(g.x, g.y, g.z);
    });
}

void dispatchIndirect(std::string_view name, const ComputeProgram& program, const Buffer& args,
                      size_t offset) {
    launch(name, program, [&] {
        glBindBuffer(GL_DISPATCH_INDIRECT_BUFFER, args.id());
        glDispatchComputeIndirect(static_cast<GLintptr>(offset));
    });
}

void finish() { glFinish(); }

}  // namespace pf::gl
