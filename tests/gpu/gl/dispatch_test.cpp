#include <gtest/gtest.h>

#include "common/error.h"
#include "gl/buffer.h"
#include "gl/dispatch.h"
#include "shared/bindings.h"
#include "support/gpu_context.h"

namespace pf {

TEST(Dispatch, GroupsWrapIntoSecondDimension) {
    EXPECT_EQ(gl::groupsFor(0).x, 0u);
    EXPECT_EQ(gl::groupsFor(1).x, 1u);
    auto g = gl::groupsFor(uint64_t(MAX_GROUPS_X) * WORKGROUP_SIZE + 1);
    EXPECT_EQ(g.x, unsigned(MAX_GROUPS_X));
    EXPECT_EQ(g.y, 2u);
}

TEST(Dispatch, EveryIndexRunsExactlyOnceAcrossTheWrap) {
    test::gpuContext();
    // Just over one row of groups, so that the y wrap is exercised.
    const uint32_t count = MAX_GROUPS_X * WORKGROUP_SIZE + 3 * WORKGROUP_SIZE + 5;
    gl::Buffer hits(count * sizeof(uint32_t));
    hits.bindStorage(BINDING_TEST_OUT);
    gl::ComputeProgram program("tests/dispatch_index.comp");
    program.set("u_count", count);
    gl::GpuProfiler profiler;
    gl::setProfiler(&profiler);
    gl::dispatch("test: dispatch index", program, count);
    gl::setProfiler(nullptr);
    profiler.collect();
    auto result = hits.download<uint32_t>(count);
    size_t wrong = 0;
    for (uint32_t v : result) wrong += v != 1;
    EXPECT_EQ(wrong, 0u);
    ASSERT_EQ(profiler.stages().count("test: dispatch index"), 1u);
    EXPECT_EQ(profiler.stages().at("test: dispatch index").launches, 1u);
}

TEST(Dispatch, GlErrorsBecomeExceptionsNamingThePass) {
    test::gpuContext();
    gl::ComputeProgram program("tests/dispatch_index.comp");
    gl::Buffer args(16);  // too small for an indirect dispatch at offset 64
    try {
        gl::dispatchIndirect("test: bad indirect", program, args, 64);
        FAIL() << "no error";
    } catch (const GlError& e) {
        EXPECT_EQ(e.pass(), "test: bad indirect");
    }
}

}  // namespace pf
