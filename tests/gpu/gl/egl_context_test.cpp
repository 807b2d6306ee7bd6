#include <gtest/gtest.h>

#include "common/error.h"
#include "gl/egl_context.h"
#include "gl/gl.h"
#include "support/gpu_context.h"

namespace pf {

TEST(EglContext, GivesOpenGl45CoreWithComputeShaders) {
    const gl::DeviceInfo& info = test::gpuContext().info();
    EXPECT_FALSE(info.renderer.empty());
    EXPECT_NE(info.version.find("4."), std::string::npos) << info.version;
    GLint major = 0, minor = 0, profile = 0;
    glGetIntegerv(GL_MAJOR_VERSION, &major);
    glGetIntegerv(GL_MINOR_VERSION, &minor);
    glGetIntegerv(GL_CONTEXT_PROFILE_MASK, &profile);
    EXPECT_GE(major * 10 + minor, 45);
    EXPECT_TRUE(profile & GL_CONTEXT_CORE_PROFILE_BIT);
    GLint ssbos = 0;
    glGetIntegerv(GL_MAX_COMPUTE_SHADER_STORAGE_BLOCKS, &ssbos);
    EXPECT_GE(ssbos, 8);
}

TEST(EglContext, DescribesTheChosenDevice) {
    const gl::DeviceInfo& info = test::gpuContext().info();
    const std::string text = info.describe();
    EXPECT_NE(text.find(info.renderer), std::string::npos);
    EXPECT_NE(text.find(info.software ? "software" : "hardware"), std::string::npos);
}

TEST(EglContext, UnknownDeviceIndexIsAOneLineError) {
    test::gpuContext();
    gl::EglContext::Options options;
    options.device = 999;
    try {
        auto other = gl::EglContext::create(options);
        FAIL() << "device 999 accepted";
    } catch (const ContextError& e) {
        EXPECT_NE(std::string(e.what()).find("EGL device 999 requested"), std::string::npos) << e.what();
        EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos);
    }
    test::gpuContext().makeCurrent();
}

TEST(EglContext, RequireHardwareRefusesSoftwareRenderer) {
    if (!test::gpuContext().info().software) GTEST_SKIP() << "a hardware device is present";
    gl::EglContext::Options options;
    options.requireHardware = true;
    EXPECT_THROW(gl::EglContext::create(options), ContextError);
    test::gpuContext().makeCurrent();
}

}  // namespace pf
