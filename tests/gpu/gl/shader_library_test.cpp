#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>

#include "common/error.h"
#include "gl/compute_program.h"
#include "gl/shader_library.h"
#include "support/gpu_context.h"
#include "support/test_paths.h"

namespace pf {

TEST(ShaderLibrary, EmbedsTheSharedHeaders) {
    auto paths = gl::embeddedShaderPaths();
    EXPECT_NE(std::find(paths.begin(), paths.end(), "shared/types.h"), paths.end());
    EXPECT_NE(gl::shaderSource("shared/types.h").find("GpuBvhNode"), std::string::npos);
    EXPECT_THROW(gl::shaderSource("no/such.comp"), GlError);
}

TEST(ShaderLibrary, AssemblesIncludesOnceWithLineMarkers) {
    auto source = gl::assembleShader("lib/dispatch.glsl", {{"FOO", "1"}});
    EXPECT_EQ(source.text.rfind("#version 450 core\n", 0), 0u);
    EXPECT_NE(source.text.find("#define FOO 1"), std::string::npos);
    ASSERT_GE(source.files.size(), 2u);
    EXPECT_EQ(source.files[1], "lib/dispatch.glsl");
    EXPECT_NE(source.text.find("#line 1 1\n"), std::string::npos);
    EXPECT_EQ(source.text.find("#include"), std::string::npos);
}

TEST(ShaderLibrary, RewritesDriverLogsToFileAndLine) {
    gl::AssembledSource s;
    s.files = {"<defines>", "render/shade.comp", "lib/rng.glsl"};
    EXPECT_EQ(s.rewriteLog("2:41(7): error: bad\n"), "shaders/lib/rng.glsl:41(7): error: bad\n");
    // NVIDIA's form: "file(line) : error".
    EXPECT_EQ(s.rewriteLog("1(12) : error C0000: x\n"), "shaders/render/shade.comp:12 : error C0000: x\n");
}

// Every compute shader in the library compiles with its default variant (the
// estimate with each of its estimators, which it needs named), so a syntax error in
// any pass fails here, naming the file.
TEST(ShaderLibrary, EveryComputeShaderCompiles) {
    test::gpuContext();
    for (const auto& path : gl::embeddedShaderPaths()) {
        if (path.size() < 5 || path.substr(path.size() - 5) != ".comp") continue;
        SCOPED_TRACE(path);
        if (path == "render/estimate.comp") {
            for (const char* estimator : {"0u", "1u", "2u"}) {
                SCOPED_TRACE(estimator);
                EXPECT_NO_THROW(gl::ComputeProgram program(path, {{"ESTIMATOR", estimator}}));
            }
            EXPECT_THROW(gl::ComputeProgram program(path), GlError);  // the #error names the define
            continue;
        }
        EXPECT_NO_THROW(gl::ComputeProgram program(path));
    }
}

TEST(ComputeProgram, CompileErrorNamesTheIncludedFileAndLine) {
    test::gpuContext();
    auto dir = test::scratchDir("shaders");
    std::filesystem::create_directories(dir / "lib");
    std::ofstream(dir / "main.comp") << "#include \"lib/bad.glsl\"\nlayout(local_size_x = 1) in;\n"
                                        "void main() {}\n";
    std::ofstream(dir / "lib/bad.glsl") << "// line 1\n// line 2\nfloat f() { return undefinedThing; }\n";
    setenv("PHOTONFARM_SHADER_DIR", dir.c_str(), 1);
    try {
        gl::ComputeProgram program("main.comp");
        unsetenv("PHOTONFARM_SHADER_DIR");
        FAIL() << "compiled";
    } catch (const GlError& e) {
        unsetenv("PHOTONFARM_SHADER_DIR");
        EXPECT_NE(std::string(e.what()).find("shaders/lib/bad.glsl:3"), std::string::npos) << e.what();
        EXPECT_NE(e.pass().find("main.comp"), std::string::npos);
    }
}

}  // namespace pf
