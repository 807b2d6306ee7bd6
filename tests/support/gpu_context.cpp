#include "support/gpu_context.h"

#include <memory>

namespace pf::test {

gl::EglContext& gpuContext() {
    static std::unique_ptr<gl::EglContext> context = [] {
        auto options = gl::EglContext::optionsFromEnvironment();
        options.validation = true;  // tests want errors attributed to the right call
        return gl::EglContext::create(options);
    }();
    return *context;
}

}  // namespace pf::test
