// The scene as the engine sees it after loading: world-space triangles with their
// shading data, materials reduced to what the photon mapper models exactly, lights in
// radiometric units, cameras, and the warnings for everything that was not modelled.
// Produced by loadScene() (gltf_loader.h); consumed by the BVH build and GPU upload.
// "World" is the render frame: the file's coordinates less Scene::origin, which the
// loader chooses near the camera (scene_origin.h) so that float32 keeps its precision
// for a scene placed far from the file's origin. What users read (`info`, camera
// transforms they pass) is in the file's coordinates.
#pragma once

#include <array>
#include <cmath>
#include <limits>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <glm/glm.hpp>

namespace pf {

// Material: glTF's metallic-roughness BRDF (see GpuMaterial in shaders/shared/types.h
// and docs/materials.md): metal with weight `metallic`, else glass with probability
// `transmission`, else the dielectric — a GGX specular layer of weight `specular`
// over a Lambertian base of albedo baseColor (times the texture, when present).
// specular = 0 is the plain Lambertian surface.
struct Material {
    std::string name;
    glm::vec3 baseColor{0.8f};   // linear
    int baseColorTexture = -1;   // index into Scene::textures, -1 for none
    // glTF metallicRoughnessTexture (linear): B scales metallic, G roughness; -1 for none.
    int metallicRoughnessTexture = -1;
    // glTF normalTexture (linear, tangent space): the shading normal is
    // normalize(T x' + B y' + N z') with (x', y', z') = (2 texel - 1) x (scale, scale, 1);
    // -1 for none. Its triangles carry Scene::tangents.
    int normalTexture = -1;
    float normalScale = 1.0f;
    float metallic = 0.0f;       // weight of the metal lobe (continuous, glTF's mix)
    float transmission = 0.0f;   // probability of the glass lobe among non-metal events
    float ior = 1.5f;            // glass, and the dielectric layer's F0 ((ior-1)/(ior+1))^2
    float roughness = 0.0f;      // glTF roughness; GGX alpha = roughness^2
    float specular = 0.0f;       // dielectric layer weight (KHR_materials_specular); 0: Lambertian
    glm::vec3 specularColor{1.0f};  // KHR_materials_specular specularColorFactor (scales F0)
    // KHR_materials_volume Beer-Lambert coefficient sigma in 1/m inside a solid (not thin)
    // glass: -ln(attenuationColor) / attenuationDistance; 0 is clear.
    glm::vec3 attenuation{0.0f};
    bool thinWalled = true;      // glTF: transmission without KHR_materials_volume is thin
    bool doubleSided = false;
    // glTF alphaMode: the surface exists where alpha = baseColorFactor.a x the baseColor
    // texture's alpha is at least alphaCutoff (MASK), with probability alpha (BLEND,
    // stochastic transparency), everywhere (OPAQUE). Every ray honours it (lib/alpha_mask.glsl).
    enum class AlphaMode { kOpaque, kMask, kBlend };
    AlphaMode alphaMode = AlphaMode::kOpaque;
    float alpha = 1.0f;          // baseColorFactor.a
    float alphaCutoff = 0.5f;    // MASK only
    glm::vec3 emission{0.0f};    // radiance W/(m^2 sr): emissiveFactor x emissive_strength
    // glTF emissiveTexture (sRGB decoded), multiplying emission; -1 for none.
    int emissiveTexture = -1;
    // KHR_materials_transmission's transmissionTexture (linear, R scales transmission) and
    // KHR_materials_specular's specularTexture (linear, A scales specular) and
    // specularColorTexture (sRGB decoded, RGB scales specularColor); -1 for none.
    int transmissionTexture = -1;
    int specularTexture = -1;
    int specularColorTexture = -1;

    bool alphaTested() const { return alphaMode != AlphaMode::kOpaque; }
    bool isEmissive() const { return emission.x > 0 || emission.y > 0 || emission.z > 0; }
    // Lobes below kSmoothRoughness are followed as perfect specular ones (docs/materials.md).
    static constexpr float kSmoothRoughness = 0.1f;
    bool rough() const { return roughness >= kSmoothRoughness; }
    // Some texel may be smooth where the factor is rough (the texture scales it).
    bool maybeSmooth() const { return !rough() || metallicRoughnessTexture >= 0; }
    // Has a GGX lobe, a specular layer or rough solid glass: the scene needs the
    // microfacet code.
    bool hasMicrofacet() const {
        const bool dielectricLayer = metallic < 1 && transmission < 1 && specular > 0;
        const bool roughGlass = metallic < 1 && transmission > 0 && rough();
        return dielectricLayer || (metallic > 0 && rough()) || roughGlass;
    }
};

// A decoded texture in linear RGBA float (baseColor textures are sRGB-decoded on load).
struct Texture {
    std::string name;
    int width = 0;
    int height = 0;
    std::vector<float> rgba;  // width * height * 4, row 0 at the top (glTF uv origin)
    enum class Wrap { kRepeat, kClamp, kMirror };
    Wrap wrapS = Wrap::kRepeat;
    Wrap wrapT = Wrap::kRepeat;
    // glTF magFilter NEAREST: the nearest texel, not a bilinear blend. Without mipmaps
    // one filter serves magnification and minification alike.
    bool nearest = false;
    // KHR_texture_transform of the textureInfo that uses it: uv' = (uvTransform * (uv, 1)).xy,
    // offset * rotation * scale; identity without the extension.
    glm::mat3 uvTransform{1.0f};
    // Read through Scene::uvs1, its material's second uv set, instead of Scene::uvs.
    bool secondUvSet = false;
    // An earlier Scene texture with the same texels (one image used under another
    // KHR_texture_transform or uv set): the device keeps them once; -1: its own.
    int texelsOf = -1;
};

struct PunctualLight {
    enum class Type { kPoint, kSpot, kDirectional };
    Type type = Type::kPoint;
    std::string name;
    glm::vec3 position{0.0f};
    glm::vec3 direction{0.0f, 0.0f, -1.0f};  // unit, the way the light travels
    // Radiometric: W/sr for point and spot, W/m^2 for directional. glTF's candela and
    // lux are divided by 683 lm/W on load, as Blender's importer does.
    glm::vec3 intensity{0.0f};
    float innerConeAngle = 0.0f;       // radians, spot only
    float outerConeAngle = 0.785398f;  // radians, spot only (glTF default pi/4)
    int gltfLight = -1;  // its KHR_lights_punctual index; -1 for lights made in code
};

// Light from infinity (PHOTONFARM_lights_environment, docs/environment_light.md, or
// --environment): radiance color x strength x the image's texel in each direction, a
// constant color where there is no image. The image is equirectangular, its top row
// straight up (+y, glTF's up), its middle column towards +x; `rotation` turns the
// environment about +y, as Blender's Mapping node's Z rotation does (the texel seen in
// direction w is the one the unrotated image shows at R_y(rotation) w). The loader
// fills the description; the image's file is read outside the scene library, by the
// engine's side (image/environment_image.h), into `rgb` before the scene is rendered.
struct EnvironmentLight {
    glm::vec3 color{1.0f};  // W/(m^2 sr), linear; multiplies the image's texels
    float strength = 1.0f;
    float rotation = 0.0f;  // radians about +y
    std::string image;      // the image file (resolved against the glTF's folder); empty: constant
    uint32_t width = 0, height = 0;
    std::vector<float> rgb;  // width x height linear RGB texels, row by row from the top
    bool hasImage() const { return !image.empty(); }
    glm::vec3 radiance() const { return color * strength; }
};

// An opening through which distant (directional) lights shine into what the camera
// sees (PHOTONFARM_light_portals, docs/light_portals.md): a parallelogram, corner +
// s edgeU + t edgeV for s, t in [0, 1], in the render frame. Not geometry: nothing
// hits it. A directional light with portals emits its photons only along the lines
// that cross them (render/light_table.h), so the file promises that light reaching
// the camera's part of the scene passes through one.
struct LightPortal {
    std::string name;
    glm::vec3 corner{0.0f}, edgeU{0.0f}, edgeV{0.0f};
    // Scene::lights entries (directional) that shine through it; nullopt: every
    // directional light of the scene.
    std::optional<std::vector<uint32_t>> lights;
    float area() const { return glm::length(glm::cross(edgeU, edgeV)); }
    // The area it shows a light travelling along unit `direction`.
    float projectedArea(const glm::vec3& direction) const {
        return std::abs(glm::dot(glm::cross(edgeU, edgeV), direction));
    }
    bool passes(uint32_t light) const;
};

struct Camera {
    std::string name;
    glm::mat4 worldFromCamera{1.0f};  // camera looks down -z with +y up
    float yfov = 0.8f;                // radians
    float aspectRatio = 0.0f;         // 0: not given, use the image's
    bool isDefault = false;           // framing camera made because the file has none
};

// The pose a scene is loaded in (LoadOptions::pose): the glTF animations evaluated at
// `time` seconds, or the scene at rest when there is no time. animation -1 plays
// every animation together, else only that one.
struct ScenePose {
    std::optional<double> time;
    int animation = -1;
    bool operator==(const ScenePose&) const = default;
};

// What the scene summary says of an animation.
struct AnimationInfo {
    std::string name;
    double start = 0.0;  // first keyframe time, seconds
    double end = 0.0;    // last keyframe time: the duration, as animations start at 0
    size_t channels = 0; // every channel, modelled or not
};

struct Bounds {
    glm::vec3 min{std::numeric_limits<float>::infinity()};
    glm::vec3 max{-std::numeric_limits<float>::infinity()};
    void extend(const glm::vec3& p) {
        min = glm::min(min, p);
        max = glm::max(max, p);
    }
    bool empty() const { return min.x > max.x; }
    glm::vec3 center() const { return 0.5f * (min + max); }
    glm::vec3 extent() const { return max - min; }
};

// Bounds in the file's coordinates, in double: what `info` reports, exact however far
// from the origin the file places the scene.
struct FileBounds {
    glm::dvec3 min{std::numeric_limits<double>::infinity()};
    glm::dvec3 max{-std::numeric_limits<double>::infinity()};
    void extend(const glm::dvec3& p) {
        min = glm::min(min, p);
        max = glm::max(max, p);
    }
    bool empty() const { return min.x > max.x; }
};

struct Scene {
    std::string sourcePath;
    std::string contentHash;  // hex SHA-256 of the main file's bytes

    // Triangles, flattened to world space. Triangle i has positions[3i..3i+2] and the
    // same indices into normals and uvs; materialIndex[i] indexes materials.
    std::vector<glm::vec3> positions;
    std::vector<glm::vec3> normals;  // unit; geometric normal when the mesh had none
    std::vector<glm::vec2> uvs;      // the uv set the material's first texture reads (baseColor's)
    // Empty, or one per vertex like normals: the set a material's other textures read
    // where they name a second one (Texture::secondUvSet); zero elsewhere.
    std::vector<glm::vec2> uvs1;
    // Empty, or one per vertex like normals: xyz the unit tangent (the direction of +u),
    // w the handedness, the bitangent being w cross(normal, tangent) (glTF TANGENT, in
    // world space; generated where the file has none: gltf_tangents.h). Zero on
    // triangles whose material has no normal texture.
    std::vector<glm::vec4> tangents;
    std::vector<uint32_t> materialIndex;
    // The glTF node each triangle came from (the object index pass, IndexOB); empty for
    // scenes made in code.
    std::vector<uint32_t> nodeIndex;
    std::vector<uint8_t> hasVertexNormals;  // per triangle

    std::vector<Material> materials;  // never empty after load: a default is appended
    std::vector<Texture> textures;
    std::vector<PunctualLight> lights;
    std::vector<LightPortal> portals;  // in node traversal order
    std::optional<EnvironmentLight> environment;
    std::vector<Camera> cameras;  // as in the file, in glTF node traversal order
    std::vector<AnimationInfo> animations;
    ScenePose pose;  // what the triangles, lights and cameras were placed in

    std::vector<std::string> warnings;  // everything not modelled or repaired
    Bounds bounds;  // render frame
    // The file's coordinates of the render frame's origin: file = origin + world.
    glm::dvec3 origin{0.0};
    FileBounds fileBounds;  // of the same triangles; empty for scenes made in code
    // The rendered glTF scene object's "extras" as JSON text ("{}" when none); test
    // scenes keep their analytic parameters there (scenes/README.md).
    std::string extrasJson = "{}";
    // glTF instancing, flattened: a mesh under several nodes is copied once a node.
    // What the copies cost is reported (photonfarm info), as the traversal has no
    // second BVH level that could instance them.
    struct Instancing {
        size_t meshesUnderSeveralNodes = 0;
        size_t copiedTriangles = 0;  // triangles of every instance after a mesh's first
    } instancing;

    size_t triangleCount() const { return materialIndex.size(); }
    size_t emissiveTriangleCount() const;
    // Whether a used material has a glass or a mirror lobe (MaterialLobes, the rule the
    // renderer's shader variant follows).
    bool hasGlass() const;
    bool hasMirror() const;
    glm::dvec3 inFile(const glm::vec3& world) const { return origin + glm::dvec3(world); }
};

}  // namespace pf
