#include "scene/gltf_animation.h"

#include <algorithm>
#include <cmath>
#include <glm/gtc/matrix_transform.hpp>

#include "common/error.h"
#include "scene/gltf_accessors.h"

namespace pf::gltf {
namespace {

[[noreturn]] void fail(const std::string& why) {
    throw SceneError("GltfLoader::readAnimations(): " + why);
}

// The key interval [k, k + 1] holding t (input[0] < t < input.back()) and the fraction.
size_t intervalOf(const std::vector<double>& input, double t, double* s) {
    const size_t k = size_t(std::upper_bound(input.begin(), input.end(), t) - input.begin()) - 1;
    *s = (t - input[k]) / (input[k + 1] - input[k]);
    return k;
}

void normalizeQuaternion(std::vector<double>& v) {
    const double length = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2] + v[3] * v[3]);
    if (length > 1e-12)
        for (double& x : v) x /= length;
    else
        v = {0.0, 0.0, 0.0, 1.0};  // a zero quaternion: no rotation rather than NaN
}

// Spherical interpolation along the shorter arc (q and -q are one rotation).
std::vector<double> slerp(const double* a, const double* b, double s) {
    double d = a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + a[3] * b[3];
    double sign = 1.0;
    if (d < 0.0) {
        d = -d;
        sign = -1.0;
    }
    double wa = 1.0 - s, wb = s;
    if (d < 1.0 - 1e-9) {  // else nearly equal: linear is exact enough and avoids 0/0
        const double angle = std::acos(std::min(d, 1.0));
        wa = std::sin((1.0 - s) * angle) / std::sin(angle);
        wb = std::sin(s * angle) / std::sin(angle);
    }
    std::vector<double> out(4);
    for (int c = 0; c < 4; ++c) out[size_t(c)] = wa * a[c] + sign * wb * b[c];
    return out;
}

Interpolation interpolationOf(const std::string& name, const std::string& where) {
    if (name.empty() || name == "LINEAR") return Interpolation::kLinear;
    if (name == "STEP") return Interpolation::kStep;
    if (name == "CUBICSPLINE") return Interpolation::kCubicSpline;
    fail(where + ": interpolation '" + name + "' is not LINEAR, STEP or CUBICSPLINE");
}

bool finite(const std::vector<double>& v) {
    return std::all_of(v.begin(), v.end(), [](double x) { return std::isfinite(x); });
}

AnimationSampler readSampler(const Context& ctx, const tinygltf::AnimationSampler& in, int width, bool rotation,
                             const std::string& where) {
    AnimationSampler out;
    out.width = width;
    out.interpolation = interpolationOf(in.interpolation, where);
    out.input = readComponents(ctx, in.input, where + " input", TINYGLTF_TYPE_SCALAR, {TINYGLTF_COMPONENT_TYPE_FLOAT});
    if (out.input.empty()) fail(where + ": input accessor " + std::to_string(in.input) + " has no keyframes");
    if (!finite(out.input)) fail(where + ": a keyframe time is not finite");
    for (size_t i = 1; i < out.input.size(); ++i) {
        if (!(out.input[i] > out.input[i - 1]))
            fail(where + ": keyframe times must increase strictly, but time " + std::to_string(i) + " (" +
                 std::to_string(out.input[i]) + ") follows " + std::to_string(out.input[i - 1]));
    }
    const int type = width == 4 ? TINYGLTF_TYPE_VEC4 : TINYGLTF_TYPE_VEC3;
    out.output = rotation ? readComponents(ctx, in.output, where + " output", type,
                                           {TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_COMPONENT_TYPE_BYTE,
                                            TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE, TINYGLTF_COMPONENT_TYPE_SHORT,
                                            TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT})
                          : readComponents(ctx, in.output, where + " output", type, {TINYGLTF_COMPONENT_TYPE_FLOAT});
    if (!finite(out.output)) fail(where + ": an output value is not finite");
    const bool cubic = out.interpolation == Interpolation::kCubicSpline;
    const size_t expected = out.input.size() * (cubic ? 3 : 1);
    const size_t elements = out.output.size() / size_t(width);
    if (elements != expected) {
        fail(where + ": output accessor " + std::to_string(in.output) + " has " + std::to_string(elements) +
             " elements for " + std::to_string(out.input.size()) + " keyframes, expected " + std::to_string(expected) +
             (cubic ? " (CUBICSPLINE: in-tangent, value, out-tangent per keyframe)" : ""));
    }
    if (cubic && out.input.size() < 2) fail(where + ": CUBICSPLINE needs at least two keyframes");
    return out;
}

}  // namespace

std::vector<double> sampleAt(const AnimationSampler& sampler, double t, bool rotation) {
    const size_t w = size_t(sampler.width);
    const bool cubic = sampler.interpolation == Interpolation::kCubicSpline;
    // The value element of key k (the middle of the three of a cubic key).
    auto value = [&](size_t k) { return sampler.output.data() + (cubic ? 3 * k + 1 : k) * w; };
    const std::vector<double>& input = sampler.input;
    std::vector<double> out(w);
    if (input.size() == 1 || t <= input.front()) {
        out.assign(value(0), value(0) + w);
    } else if (t >= input.back()) {
        out.assign(value(input.size() - 1), value(input.size() - 1) + w);
    } else {
        double s = 0.0;
        const size_t k = intervalOf(input, t, &s);
        switch (sampler.interpolation) {
            case Interpolation::kStep:
                out.assign(value(k), value(k) + w);
                break;
            case Interpolation::kLinear:
                if (rotation) {
                    out = slerp(value(k), value(k + 1), s);
                } else {
                    for (size_t c = 0; c < w; ++c) out[c] = (1.0 - s) * value(k)[c] + s * value(k + 1)[c];
                }
                break;
            case Interpolation::kCubicSpline: {
                // Hermite: p(s) = h00 v_k + h10 td b_k + h01 v_k+1 + h11 td a_k+1, b_k the
                // out-tangent of key k, a_k+1 the in-tangent of key k + 1 (glTF Appendix C).
                const double td = input[k + 1] - input[k];
                const double s2 = s * s, s3 = s2 * s;
                const double h00 = 2 * s3 - 3 * s2 + 1, h10 = s3 - 2 * s2 + s;
                const double h01 = -2 * s3 + 3 * s2, h11 = s3 - s2;
                const double* outTangent = sampler.output.data() + (3 * k + 2) * w;
                const double* inTangent = sampler.output.data() + (3 * (k + 1)) * w;
                for (size_t c = 0; c < w; ++c)
                    out[c] = h00 * value(k)[c] + h10 * td * outTangent[c] + h01 * value(k + 1)[c] +
                             h11 * td * inTangent[c];
                break;
            }
        }
    }
    if (rotation) normalizeQuaternion(out);
    return out;
}

std::vector<Animation> readAnimations(Context& ctx) {
    const tinygltf::Model& model = ctx.model;
    std::vector<Animation> animations;
    for (size_t a = 0; a < model.animations.size(); ++a) {
        const tinygltf::Animation& in = model.animations[a];
        const std::string who = named("animation", int(a), in.name);
        Animation out;
        out.name = in.name.empty() ? "animation " + std::to_string(a) : in.name;
        out.channelCount = in.channels.size();
        // What each sampler is read as follows from the channels that use it.
        std::vector<int> samplerPath(in.samplers.size(), -1);
        for (size_t c = 0; c < in.channels.size(); ++c) {
            const tinygltf::AnimationChannel& channel = in.channels[c];
            const std::string where = who + " channel " + std::to_string(c);
            if (channel.sampler < 0 || size_t(channel.sampler) >= in.samplers.size())
                fail(where + ": sampler " + std::to_string(channel.sampler) + " out of range (the animation has " +
                     std::to_string(in.samplers.size()) + " samplers)");
            if (channel.target_node < 0) {
                ctx.warn(where + " targets no node (" +
                         (channel.target_path.empty() ? std::string("no path") : channel.target_path) +
                         "): not modelled, ignored");
                continue;
            }
            if (size_t(channel.target_node) >= model.nodes.size())
                fail(where + ": target node " + std::to_string(channel.target_node) +
                     " out of range (the file has " + std::to_string(model.nodes.size()) + " nodes)");
            ChannelPath path;
            if (channel.target_path == "translation") path = ChannelPath::kTranslation;
            else if (channel.target_path == "rotation") path = ChannelPath::kRotation;
            else if (channel.target_path == "scale") path = ChannelPath::kScale;
            else if (channel.target_path == "weights") {
                ctx.warn(where + " animates morph target weights of " +
                         named("node", channel.target_node, model.nodes[size_t(channel.target_node)].name) +
                         ": morph targets are not modelled, ignored");
                continue;
            } else {
                // glTF names four paths; extensions (KHR_animation_pointer) add others.
                ctx.warn(where + " animates '" + channel.target_path +
                         "', not translation, rotation, scale or weights: not modelled, ignored");
                continue;
            }
            int& used = samplerPath[size_t(channel.sampler)];
            const int width = path == ChannelPath::kRotation ? 4 : 3;
            if (used >= 0 && (used == 4) != (width == 4))
                fail(where + ": sampler " + std::to_string(channel.sampler) +
                     " feeds both a rotation and a translation or scale");
            used = width;
            if (!model.nodes[size_t(channel.target_node)].matrix.empty())
                fail(where + ": " + named("node", channel.target_node, model.nodes[size_t(channel.target_node)].name) +
                     " has a matrix; glTF allows only TRS properties on animated nodes");
            out.channels.push_back({channel.target_node, path, channel.sampler});
        }
        out.samplers.resize(in.samplers.size());
        bool any = false;
        for (size_t s = 0; s < in.samplers.size(); ++s) {
            const std::string where = who + " sampler " + std::to_string(s);
            if (samplerPath[s] < 0) {
                // Unused or for weights: its keyframe times still count for the duration.
                const std::vector<double> input = readComponents(ctx, in.samplers[s].input, where + " input",
                                                                 TINYGLTF_TYPE_SCALAR, {TINYGLTF_COMPONENT_TYPE_FLOAT});
                if (!input.empty() && finite(input)) {
                    out.start = any ? std::min(out.start, input.front()) : input.front();
                    out.end = any ? std::max(out.end, input.back()) : input.back();
                    any = true;
                }
                continue;
            }
            out.samplers[s] = readSampler(ctx, in.samplers[s], samplerPath[s], samplerPath[s] == 4, where);
            out.start = any ? std::min(out.start, out.samplers[s].input.front()) : out.samplers[s].input.front();
            out.end = any ? std::max(out.end, out.samplers[s].input.back()) : out.samplers[s].input.back();
            any = true;
        }
        animations.push_back(std::move(out));
    }
    return animations;
}

glm::dmat4 NodeTrs::matrix() const {
    return glm::translate(glm::dmat4(1.0), translation) * glm::mat4_cast(rotation) *
           glm::scale(glm::dmat4(1.0), scale);
}

std::vector<std::optional<glm::dmat4>> poseNodes(const Context& ctx, const std::vector<Animation>& animations,
                                                 int which, double t) {
    const tinygltf::Model& model = ctx.model;
    std::vector<std::optional<NodeTrs>> trs(model.nodes.size());
    for (size_t a = 0; a < animations.size(); ++a) {
        if (which >= 0 && size_t(which) != a) continue;
        for (const AnimationChannel& channel : animations[a].channels) {
            std::optional<NodeTrs>& pose = trs[size_t(channel.node)];
            if (!pose) {
                // Start from the node's own TRS (its static pose) so unanimated paths keep it.
                const tinygltf::Node& node = model.nodes[size_t(channel.node)];
                pose = NodeTrs{};
                if (node.translation.size() == 3)
                    pose->translation = {node.translation[0], node.translation[1], node.translation[2]};
                if (node.rotation.size() == 4)
                    pose->rotation = glm::normalize(
                        glm::dquat(node.rotation[3], node.rotation[0], node.rotation[1], node.rotation[2]));
                if (node.scale.size() == 3) pose->scale = {node.scale[0], node.scale[1], node.scale[2]};
            }
            const AnimationSampler& sampler = animations[a].samplers[size_t(channel.sampler)];
            const bool rotation = channel.path == ChannelPath::kRotation;
            const std::vector<double> v = sampleAt(sampler, t, rotation);
            if (channel.path == ChannelPath::kTranslation) pose->translation = {v[0], v[1], v[2]};
            else if (rotation) pose->rotation = glm::dquat(v[3], v[0], v[1], v[2]);
            else pose->scale = {v[0], v[1], v[2]};
        }
    }
    std::vector<std::optional<glm::dmat4>> out(trs.size());
    for (size_t i = 0; i < trs.size(); ++i)
        if (trs[i]) out[i] = trs[i]->matrix();
    return out;
}

}  // namespace pf::gltf
