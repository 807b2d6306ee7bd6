// The environment light's image as the GPU samples it (shaders/lib/environment_light.glsl):
// its texels, and a piecewise-constant 2D distribution over (u, v) whose cells weigh the
// texel's luminance times sin(theta) at its row's centre (Pharr, Jakob & Humphreys, PBR
// 3rd ed., §14.2.4), as a marginal cdf over the rows and a conditional cdf per row.
// A constant environment has no image and no tables: it is sampled uniformly over the
// sphere. The functions below are the GLSL's twins, for tests and for the light table.
#pragma once

#include <cstddef>
#include <vector>

#include <glm/glm.hpp>

#include "scene/scene.h"

namespace pf {

struct EnvironmentMap {
    uint32_t width = 0, height = 0;  // 0: a constant environment
    std::vector<glm::vec4> texels;   // rgb the image's texels (without colour x strength), a 0
    // The marginal cdf (height + 1 values from 0 to 1), then each row's conditional cdf
    // (width + 1 values); a row of no weight is uniform (the marginal never picks it).
    std::vector<float> cdf;
    // The integral over the sphere of the texels' luminance (sr x luminance): the
    // environment's radiance times its solid angle, what its power follows.
    double luminanceIntegral = 0;
    float rotation = 0;  // radians about +y

    size_t bytes() const { return texels.size() * sizeof(glm::vec4) + cdf.size() * sizeof(float); }
};

// The tables of `environment`'s image (empty ones for a constant environment; its
// luminanceIntegral is then 4 pi). The texels must be finite and non-negative (the image
// reader, image/environment_image.h, repairs them); others are a PF_CHECK failure.
EnvironmentMap buildEnvironmentMap(const EnvironmentLight& environment);

// The image coordinates (u right from the -x side, v down from +y) of direction w.
glm::vec2 environmentUv(float rotation, const glm::vec3& w);
glm::vec3 environmentDirection(float rotation, const glm::vec2& uv);
// The solid-angle pdf with which sampleEnvironment draws w.
double environmentPdf(const EnvironmentMap& map, const glm::vec3& w);

// Rec. 709 luminance of linear RGB: what the environment's and the lights' sampling
// weights are proportional to.
double luminance(const glm::vec3& c);
// A direction drawn with the numbers u, and its pdf (0: none).
glm::vec3 sampleEnvironment(const EnvironmentMap& map, const glm::vec2& u, double* pdf);

}  // namespace pf
