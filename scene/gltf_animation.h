// glTF 2.0 animations: reading and validating them (every index, count, component type
// and keyframe time checked like any other accessor), evaluating their samplers at a
// time t per the spec's Appendix C, and the node poses that result. Node TRS channels
// are modelled (translation, rotation, scale); morph target weights, channels without a
// node and paths of extensions are warnings. Times before the first keyframe hold the first value, after the last
// the last (glTF's clamping).
#pragma once

#include <glm/glm.hpp>
#include <glm/gtc/quaternion.hpp>
#include <optional>
#include <string>
#include <vector>

#include "scene/gltf_context.h"

namespace pf::gltf {

enum class Interpolation { kLinear, kStep, kCubicSpline };

// One sampler's keyframes: input times (strictly increasing) and width (3 or 4) values
// per output element; CUBICSPLINE has three elements a key (in-tangent, value,
// out-tangent), the others one.
struct AnimationSampler {
    Interpolation interpolation = Interpolation::kLinear;
    std::vector<double> input;
    std::vector<double> output;
    int width = 3;
};

// The sampler's value at time t (width numbers). A rotation (width 4, x y z w) is
// slerped along the shortest path for LINEAR and normalised in every mode.
std::vector<double> sampleAt(const AnimationSampler& sampler, double t, bool rotation);

enum class ChannelPath { kTranslation, kRotation, kScale };

struct AnimationChannel {
    int node = -1;
    ChannelPath path = ChannelPath::kTranslation;
    int sampler = -1;
};

struct Animation {
    std::string name;
    std::vector<AnimationSampler> samplers;
    std::vector<AnimationChannel> channels;  // the modelled ones
    size_t channelCount = 0;                 // every channel in the file
    double start = 0.0, end = 0.0;           // first and last keyframe time
};

// Every animation of the model, validated; unmodelled channels become warnings.
// A SceneError names the animation, sampler or channel and what is wrong.
std::vector<Animation> readAnimations(Context& ctx);

// A node's local transform as translation, rotation, scale (from its TRS properties).
struct NodeTrs {
    glm::dvec3 translation{0.0};
    glm::dquat rotation{1.0, 0.0, 0.0, 0.0};
    glm::dvec3 scale{1.0};
    glm::dmat4 matrix() const;
};

// The local transforms of the animated nodes at time t, for animation `which` (-1:
// all of them, applied in file order); nodes no channel targets are absent
// (std::nullopt), keeping their own transform. A node with a matrix cannot be
// animated (glTF forbids it): SceneError.
std::vector<std::optional<glm::dmat4>> poseNodes(const Context& ctx, const std::vector<Animation>& animations,
                                                 int which, double t);

}  // namespace pf::gltf
