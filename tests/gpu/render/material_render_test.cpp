// Materials end to end (docs/materials.md).
// Glossy: direct light on a GGX surface by
// light sampling and BRDF sampling combined by MIS must add up to the closed form.
// Inside a closed cube whose walls all emit L and are white rough conductors
// (roughness 1, alpha 1), a wall seen head-on has radiance L (its emission) plus
// L x E, E its directional albedo at normal incidence: with D = 1/pi and
// G2 = 2 cos / (1 + cos), E = (1/4pi) * 2pi * integral 2c/(1+c) dc = 1 - ln 2.
// Wrong MIS weights (both strategies counted whole, or either one dropped) or a wrong
// light pdf move it by tens of per cent.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <optional>
#include <vector>

#include "support/render_image.h"
#include "support/scene_builder.h"

namespace pf {
namespace {

using test::meanOf;

Scene glowingGlossyCube(float emission) {
    test::SceneBuilder b;
    Material wall;
    wall.baseColor = glm::vec3(1.0f);
    wall.metallic = 1.0f;
    wall.roughness = 1.0f;
    wall.emission = glm::vec3(emission);
    b.box(glm::vec3(-1), glm::vec3(1), b.material(wall), test::SceneBuilder::Facing::kInward);
    b.camera({0, 0, 0}, {0, 0, -1}, {0, 1, 0}, 0.05f);  // the -z wall, nearly head-on
    return b.build();
}

// A glowing wall seen through a glass block 1 m thick, head-on.
Scene wallBehindGlass(glm::vec3 sigma) {
    test::SceneBuilder b;
    Material glow;
    glow.emission = glm::vec3(1.0f);
    glow.baseColor = glm::vec3(0.0f);
    b.quad({-4, -4, -2}, {4, -4, -2}, {4, 4, -2}, {-4, 4, -2}, b.material(glow));
    Material glass;
    glass.baseColor = glm::vec3(1.0f);
    glass.transmission = 1.0f;
    glass.ior = 1.5f;
    glass.thinWalled = false;
    glass.attenuation = sigma;
    b.box({-1, -1, -1.5f}, {1, 1, -0.5f}, b.material(glass), test::SceneBuilder::Facing::kOutward);
    b.camera({0, 0, 1}, {0, 0, -1}, {0, 1, 0}, 0.05f);
    return b.build();
}

// Normal maps: a Lambertian plane y = 0 (albedo 0.8) under a point light at height
// h = 1, seen straight down from y = 3 with +x to the right and -z up the image, its
// normal texture one texel (tangent-space normal `tn`) and every vertex's tangent
// `tangent` (xyz, handedness w). The light's direction from (x, 0, z) is (-x, h, -z),
// so the shading normal n gives radiance rho/pi I n.(-x, h, -z) / r^3: against the
// flat plane the ratio n.(-x, h, -z) / h, linear in x and z.
constexpr float kLightHeight = 1.0f;
constexpr float kCameraHeight = 3.0f;
constexpr float kPlaneFov = 0.8f;

Scene normalMappedPlane(std::optional<glm::vec3> tn, glm::vec4 tangent) {
    test::SceneBuilder b;
    Material plane = test::diffuse(0.8f);
    if (tn) plane.normalTexture = 0;
    b.quad({-10, 0, 10}, {10, 0, 10}, {10, 0, -10}, {-10, 0, -10}, b.material(plane));
    PunctualLight bulb;
    bulb.position = glm::vec3(0, kLightHeight, 0);
    bulb.intensity = glm::vec3(1.0f);
    b.light(bulb);
    b.camera({0, kCameraHeight, 0}, {0, 0, 0}, {0, 0, -1}, kPlaneFov);
    Scene scene = b.build();
    if (tn) {
        Texture t;
        t.width = t.height = 1;
        const glm::vec3 encoded = 0.5f * glm::normalize(*tn) + 0.5f;
        t.rgba = {encoded.x, encoded.y, encoded.z, 1.0f};
        t.nearest = true;
        scene.textures.push_back(t);
        scene.tangents.assign(scene.positions.size(), tangent);
    }
    return scene;
}

// The plane point pixel (x, y)'s centre sees.
glm::vec2 planePoint(const Image& img, int x, int y) {
    const float t = kCameraHeight * std::tan(0.5f * kPlaneFov);
    return {t * ((x + 0.5f) / img.width * 2 - 1), -t * (1 - (y + 0.5f) / img.height * 2)};  // (world x, world z)
}

// Every pixel's ratio to the flat plane against n.(-x, h, -z) / h, n the unit normal,
// at the pixel's centre: a pixel averages jittered samples over its square, where the
// ratio varies by its gradient |(n.x, n.z)| / h, so any average lies within half the
// pixel's diagonal times that of the centre's value.
void expectTilt(const Image& tilted, const Image& flat, glm::vec3 n, const char* what) {
    n = glm::normalize(n);
    const float pixel = 2 * kCameraHeight * std::tan(0.5f * kPlaneFov) / flat.width;
    const double tolerance = std::hypot(n.x, n.z) / kLightHeight * pixel * std::sqrt(0.5) + 0.002;
    double worst = 0;
    int worstX = 0, worstY = 0;
    for (int y = 0; y < flat.height; ++y)
        for (int x = 0; x < flat.width; ++x) {
            const glm::vec2 p = planePoint(flat, x, y);
            const double expected = (-p.x * n.x + kLightHeight * n.y - p.y * n.z) / kLightHeight;
            const double error = std::abs(tilted.at(x, y, 1) / flat.at(x, y, 1) - expected);
            if (error > worst) {
                worst = error;
                worstX = x;
                worstY = y;
            }
        }
    EXPECT_LT(worst, tolerance) << what << ": worst at pixel (" << worstX << ", " << worstY << ")";
}

// The column (or row) of the brightest pixel of the middle row (column).
int brightestColumn(const Image& img) {
    int best = 0;
    for (int x = 1; x < img.width; ++x)
        if (img.at(x, img.height / 2, 1) > img.at(best, img.height / 2, 1)) best = x;
    return best;
}

RenderSettings planeSettings() {
    RenderSettings s;
    s.width = 48;
    s.height = 48;
    s.passes = 4;
    s.photons = 0;  // direct light only: one plane has no indirect light
    return s;
}

// Alpha: a 2 x 2 m card at y = 1 over a white floor (albedo 0.8), a point light at
// y = 2 above it. The card's texture is two NEAREST texels along u (= x): alpha 1 for
// x < 0, 0.2 for x > 0. A shadow ray from the floor point (x, 0, z) crosses the card
// at x / 2, so the floor is shadowed for x < 0 and, where the card's alpha fails the
// test, lit as if there were no card.
enum class Card { kNone, kMask, kBlend };

Scene cardOverFloor(Card card, float cutoff, glm::vec3 eye) {
    test::SceneBuilder b;
    b.quad({-10, 0, 10}, {10, 0, 10}, {10, 0, -10}, {-10, 0, -10}, b.material(test::diffuse(0.8f)));
    if (card != Card::kNone) {
        Material m = test::diffuse(0.5f);
        m.baseColorTexture = 0;
        m.alphaMode = card == Card::kMask ? Material::AlphaMode::kMask : Material::AlphaMode::kBlend;
        m.alphaCutoff = cutoff;
        b.quad({-1, 1, 1}, {1, 1, 1}, {1, 1, -1}, {-1, 1, -1}, b.material(m));
    }
    PunctualLight bulb;
    bulb.position = glm::vec3(0, 2, 0);
    bulb.intensity = glm::vec3(1.0f);
    b.light(bulb);
    b.camera(eye, {eye.x, 0, eye.z}, {0, 0, -1}, kPlaneFov);
    Scene scene = b.build();
    if (card != Card::kNone) {
        for (size_t v = 6; v < 12; ++v)  // the card's uv: u = (x + 1) / 2, v = (z + 1) / 2
            scene.uvs[v] = 0.5f * (glm::vec2(scene.positions[v].x, scene.positions[v].z) + 1.0f);
        Texture t;
        t.width = 2;
        t.height = 1;
        t.rgba = {1, 1, 1, 1, 1, 1, 1, 0.2f};
        t.nearest = true;
        t.wrapS = t.wrapT = Texture::Wrap::kClamp;
        scene.textures.push_back(t);
    }
    return scene;
}

// Mean over the pixels whose centre's ray meets the plane `depth` below the camera at
// x beyond one pixel on `side` (+1 or -1) of x = 0, of the ratio with `reference`.
double meanRatio(const Image& img, const Image& reference, int side) {
    double sum = 0;
    int count = 0;
    for (int y = 0; y < img.height; ++y)
        for (int x = 0; x < img.width; ++x) {
            const float ndc = (x + 0.5f) / img.width * 2 - 1;
            if (side * ndc <= 2.0f / img.width) continue;
            sum += img.at(x, y, 1) / reference.at(x, y, 1);
            ++count;
        }
    return sum / count;
}

// The largest |ratio - 1| on that side.
double worstRatio(const Image& img, const Image& reference, int side) {
    double worst = 0;
    for (int y = 0; y < img.height; ++y)
        for (int x = 0; x < img.width; ++x) {
            const float ndc = (x + 0.5f) / img.width * 2 - 1;
            if (side * ndc > 2.0f / img.width)
                worst = std::max(worst, std::abs(double(img.at(x, y, 1) / reference.at(x, y, 1)) - 1.0));
        }
    return worst;
}

// A 1 m square emitter (emissiveFactor 2) facing down at y = 1 over a white floor: its
// texture along u = x + 1/2 is `texels` (linear rgba, NEAREST) when given, used as
// `panel` says (emissiveTexture, or baseColorTexture for its alpha).
Scene panelOverFloor(Material panel, std::vector<glm::vec4> texels, glm::vec3 eye, glm::vec3 target) {
    test::SceneBuilder b;
    b.quad({-10, 0, 10}, {10, 0, 10}, {10, 0, -10}, {-10, 0, -10}, b.material(test::diffuse(0.8f)));
    panel.baseColor = glm::vec3(0.0f);
    panel.emission = glm::vec3(2.0f);
    b.quad({-0.5f, 1, -0.5f}, {0.5f, 1, -0.5f}, {0.5f, 1, 0.5f}, {-0.5f, 1, 0.5f}, b.material(panel));
    b.camera(eye, target, {0, 0, -1}, kPlaneFov);
    Scene scene = b.build();
    if (!texels.empty()) {
        for (size_t v = 6; v < 12; ++v) scene.uvs[v] = glm::vec2(scene.positions[v].x + 0.5f, 0.5f);
        Texture t;
        t.width = int(texels.size());
        t.height = 1;
        for (glm::vec4 c : texels) t.rgba.insert(t.rgba.end(), {c.x, c.y, c.z, c.w});
        t.nearest = true;
        t.wrapS = t.wrapT = Texture::Wrap::kClamp;
        scene.textures.push_back(t);
    }
    return scene;
}

// The emissive panel, its emissive texture of grey `texels` (none when empty).
Scene emissivePanelOverFloor(std::vector<float> texels, glm::vec3 eye, glm::vec3 target) {
    Material panel;
    std::vector<glm::vec4> rgba;
    for (float c : texels) rgba.emplace_back(c, c, c, 1.0f);
    if (!rgba.empty()) panel.emissiveTexture = 0;
    return panelOverFloor(panel, rgba, eye, target);
}

// The panel alpha-tested (`mode`, cutoff 0.5), its alpha `alphas` along u times `alpha`.
Scene alphaPanelOverFloor(Material::AlphaMode mode, std::vector<float> alphas, float alpha, glm::vec3 eye,
                          glm::vec3 target) {
    Material panel;
    panel.alphaMode = mode;
    panel.alpha = alpha;
    panel.alphaCutoff = 0.5f;
    panel.baseColorTexture = 0;
    std::vector<glm::vec4> rgba;
    for (float a : alphas) rgba.emplace_back(0.0f, 0.0f, 0.0f, a);
    return panelOverFloor(panel, rgba, eye, target);
}

// A texture of linear grey `values`, `width` x `height`, row 0 at the top, NEAREST,
// clamped: each texel a block of uv space.
Texture greyTexture(int width, int height, std::vector<float> values, bool alpha, bool secondUvSet) {
    Texture t;
    t.width = width;
    t.height = height;
    for (float v : values)
        t.rgba.insert(t.rgba.end(), {alpha ? 0.0f : v, alpha ? 0.0f : v, alpha ? 0.0f : v, alpha ? v : 1.0f});
    t.nearest = true;
    t.wrapS = t.wrapT = Texture::Wrap::kClamp;
    t.secondUvSet = secondUvSet;
    return t;
}

// The emissive panel cut out (MASK) where x < 0 and emitting 0.25 where z < 0, 1
// elsewhere, written three ways: `kOneSet` with uv = (x + 1/2, z + 1/2) and a 2 x 1
// alpha and a 1 x 2 emissive texture; `kAlphaOnFirst` with uv = (x + 1/2, 0) for the
// alpha texture and a second set uv1 = (z + 1/2, 0) for a 2 x 1 emissive one;
// `kAlphaOnSecond` the other way round.
enum class UvSets { kOneSet, kAlphaOnFirst, kAlphaOnSecond };
Scene twoTexturedPanelOverFloor(UvSets sets, glm::vec3 eye, glm::vec3 target) {
    Material panel;
    panel.alphaMode = Material::AlphaMode::kMask;
    panel.alphaCutoff = 0.5f;
    panel.baseColorTexture = 0;
    panel.emissiveTexture = 1;
    Scene scene = panelOverFloor(panel, {}, eye, target);
    const bool one = sets == UvSets::kOneSet, alphaSecond = sets == UvSets::kAlphaOnSecond;
    scene.textures = {greyTexture(2, 1, {0, 1}, true, alphaSecond),
                      one ? greyTexture(1, 2, {0.25f, 1}, false, false)
                          : greyTexture(2, 1, {0.25f, 1}, false, sets == UvSets::kAlphaOnFirst)};
    if (!one) scene.uvs1.assign(scene.uvs.size(), glm::vec2(0.0f));
    for (size_t v = 6; v < 12; ++v) {
        const float u = scene.positions[v].x + 0.5f, w = scene.positions[v].z + 0.5f;
        if (one) scene.uvs[v] = glm::vec2(u, w);
        else if (alphaSecond) scene.uvs[v] = glm::vec2(w, 0), scene.uvs1[v] = glm::vec2(u, 0);
        else scene.uvs[v] = glm::vec2(u, 0), scene.uvs1[v] = glm::vec2(w, 0);
    }
    return scene;
}

// The panel tests' settings: 24 x 24, 4 passes of 20 000 photons (the floor's indirect
// light counts, so photons and light samples are both checked).
RenderSettings panelSettings() {
    RenderSettings s = planeSettings();
    s.width = s.height = 24;
    s.photons = 20000;
    return s;
}

// Every pixel of `got` within `tolerance` (relative) of `want`, and not all black.
void expectSameImage(const Image& got, const Image& want, double tolerance, const char* what) {
    double worst = 0, sum = 0;
    for (size_t i = 0; i < want.rgb.size(); ++i) {
        worst = std::max(worst, std::abs(double(got.rgb[i]) - want.rgb[i]) / std::max(1e-6, double(want.rgb[i])));
        sum += got.rgb[i];
    }
    EXPECT_GT(sum, 0.0) << what;
    EXPECT_LT(worst, tolerance) << what;
}

// A 2 x 2 m card at y = 1 over the white floor under a point light at y = 2, seen from
// above (camera at y = 3): `card`'s textures, if any, are one-texel (uniform) ones made
// from `texels` (linear rgba), in the order of its texture indices.
Scene texturedCardOverFloor(Material card, std::vector<glm::vec4> texels) {
    test::SceneBuilder b;
    b.quad({-10, 0, 10}, {10, 0, 10}, {10, 0, -10}, {-10, 0, -10}, b.material(test::diffuse(0.8f)));
    b.quad({-1, 1, 1}, {1, 1, 1}, {1, 1, -1}, {-1, 1, -1}, b.material(card));
    PunctualLight bulb;
    bulb.position = glm::vec3(0.3f, 2, 0.2f);
    bulb.intensity = glm::vec3(1.0f);
    b.light(bulb);
    b.camera({0, kCameraHeight, 0}, {0, 0, 0}, {0, 0, -1}, kPlaneFov);
    Scene scene = b.build();
    for (size_t v = 6; v < 12; ++v)
        scene.uvs[v] = 0.5f * (glm::vec2(scene.positions[v].x, scene.positions[v].z) + 1.0f);
    for (glm::vec4 t : texels) {
        Texture tex;
        tex.width = tex.height = 1;
        tex.rgba = {t.x, t.y, t.z, t.w};
        tex.nearest = true;
        scene.textures.push_back(tex);
    }
    return scene;
}

}  // namespace

// KHR_materials_transmission's transmissionTexture (R) and KHR_materials_specular's
// specularTexture (A) and specularColorTexture (RGB) scale their factors at the hit: a
// uniform texture renders what the product factor renders, to the last random number,
// camera and shadow rays and photons alike.
TEST(TextureRender, TransmissionAndSpecularTexturesScaleTheirFactors) {
    RenderSettings s = planeSettings();
    s.width = s.height = 32;
    s.photons = 20000;
    Material glass = test::diffuse(0.9f);
    glass.transmission = 0.5f;  // thin wall: half the events pass, half reflect diffusely
    const Image factor = test::renderImage(texturedCardOverFloor(glass, {}), s);
    glass.transmission = 1.0f;
    glass.transmissionTexture = 0;
    const Image textured = test::renderImage(texturedCardOverFloor(glass, {{0.5f, 0.9f, 0.1f, 0.3f}}), s);
    expectSameImage(textured, factor, 1e-4, "transmissionTexture R 0.5 x factor 1 = factor 0.5");
    glass.transmissionTexture = -1;
    const Image clear = test::renderImage(texturedCardOverFloor(glass, {}), s);
    EXPECT_GT(std::abs(meanOf(clear) - meanOf(factor)), 0.01 * meanOf(factor)) << "the factor shows";

    Material plastic = test::diffuse(0.5f);
    plastic.roughness = 0.4f;
    plastic.specular = 0.5f;
    plastic.specularColor = glm::vec3(0.5f, 0.25f, 1.0f);
    const Image layer = test::renderImage(texturedCardOverFloor(plastic, {}), s);
    plastic.specular = 1.0f;
    plastic.specularColor = glm::vec3(1.0f);
    plastic.specularTexture = 0;
    plastic.specularColorTexture = 1;
    const Image texturedLayer =
        test::renderImage(texturedCardOverFloor(plastic, {{0.2f, 0.3f, 0.4f, 0.5f}, {0.5f, 0.25f, 1.0f, 1.0f}}), s);
    expectSameImage(texturedLayer, layer, 1e-4,
                    "specular A 0.5 and specularColor (0.5, 0.25, 1) textures = those factors");
}

// An alpha-tested emitter emits where it exists: light samples and photons on a MASK
// cut-out carry nothing, on BLEND alpha of the emission. So the floor under a panel
// whose left half is cut out renders as under a panel whose left half has an emissive
// texel of 0, and under a BLEND panel of alpha 0.25 as under an emissive texel of 0.25:
// direct light and photons alike, with the same random numbers.
TEST(AlphaRender, AnEmitterEmitsOnlyWhereItExists) {
    const RenderSettings s = panelSettings();
    const glm::vec3 eye(0, 0.5f, 0), down(0, 0, 0);
    const Image plain = test::renderImage(emissivePanelOverFloor({}, eye, down), s);
    const Image halfTexel = test::renderImage(emissivePanelOverFloor({0.0f, 1.0f}, eye, down), s);
    const Image halfMask =
        test::renderImage(alphaPanelOverFloor(Material::AlphaMode::kMask, {0.0f, 1.0f}, 1.0f, eye, down), s);
    expectSameImage(halfMask, halfTexel, 2e-3, "MASK: the cut-out half emits nothing");
    EXPECT_LT(meanOf(halfMask), 0.75 * meanOf(plain)) << "the half panel is darker than the whole";
    const Image quarterTexel = test::renderImage(emissivePanelOverFloor({0.25f}, eye, down), s);
    const Image quarterBlend =
        test::renderImage(alphaPanelOverFloor(Material::AlphaMode::kBlend, {1.0f}, 0.25f, eye, down), s);
    expectSameImage(quarterBlend, quarterTexel, 2e-3, "BLEND alpha 0.25 emits a quarter");
}

// A material's textures read two uv sets: the panel cut out along x by one texture
// and shaded along z by another renders the same with the two coordinates in one set
// (2D textures) as in two sets either way round — floor (light samples, photons, the
// alpha test of shadow and photon rays) and panel seen directly (camera rays) alike,
// with the same random numbers. Read through the first set, the emissive texture
// would follow x, and the panel's lit half would be all 1.
TEST(SecondUvSetRender, EachTextureReadsItsOwnSet) {
    const RenderSettings s = panelSettings();
    const glm::vec3 eye(0, 0.5f, 0);
    for (glm::vec3 target : {glm::vec3(0, 0, 0), glm::vec3(0, 1, 0)}) {
        const char* view = target.y > 0 ? "panel seen from below" : "floor under the panel";
        const Image oneSet = test::renderImage(twoTexturedPanelOverFloor(UvSets::kOneSet, eye, target), s);
        const Image alphaFirst = test::renderImage(twoTexturedPanelOverFloor(UvSets::kAlphaOnFirst, eye, target), s);
        const Image alphaSecond = test::renderImage(twoTexturedPanelOverFloor(UvSets::kAlphaOnSecond, eye, target), s);
        expectSameImage(alphaFirst, oneSet, 1e-4, view);
        expectSameImage(alphaSecond, oneSet, 1e-4, view);
        Scene wrong = twoTexturedPanelOverFloor(UvSets::kAlphaOnFirst, eye, target);
        wrong.textures[1].secondUvSet = false;
        EXPECT_GT(meanOf(test::renderImage(wrong, s)), 1.2 * meanOf(oneSet)) << view << ": the second set is read";
    }
}

// The texel scales what the camera sees of the emitter, what light sampling brings
// to the floor and what its photons carry: a texel of 0.25 renders the floor, direct
// and indirect, at exactly 0.25 of the untextured emitter's (the same random numbers).
TEST(EmissiveTextureRender, TheTexelScalesEveryPathFromTheEmitter) {
    const RenderSettings s = panelSettings();
    const glm::vec3 eye(0, 0.5f, 0), down(0, 0, 0);
    const Image plain = test::renderImage(emissivePanelOverFloor({}, eye, down), s);
    const Image quarter = test::renderImage(emissivePanelOverFloor({0.25f}, eye, down), s);
    double worst = 0;
    for (size_t i = 0; i < plain.rgb.size(); ++i)
        worst = std::max(worst, std::abs(double(quarter.rgb[i]) / plain.rgb[i] - 0.25));
    EXPECT_LT(worst, 1e-3);
    // Seen directly (looking up from below): 2 x 0.25 where u < 1/2 (x < 0, the
    // image's right: the camera looks up with -z up the image), 2 x 1 where u > 1/2.
    const Image seen =
        test::renderImage(emissivePanelOverFloor({0.25f, 1.0f}, eye, glm::vec3(0, 1, 0)), planeSettings());
    for (int x = 0; x < seen.width; ++x) {
        const float ndc = (x + 0.5f) / seen.width * 2 - 1;
        if (std::abs(ndc) < 2.0f / seen.width) continue;
        EXPECT_NEAR(seen.at(x, seen.height / 2, 1), ndc > 0 ? 0.5f : 2.0f, 1e-4f) << "column " << x;
    }
}

// alphaMode MASK on shadow rays: below the card (camera between card and floor), the
// floor is black where the card is opaque and lit as without the card where alpha
// 0.2 is below alphaCutoff 0.5; with cutoff 0.1 the whole card casts its shadow.
TEST(AlphaRender, MaskedCardCastsTheShadowOfItsOpaqueTexelsOnly) {
    RenderSettings s = planeSettings();
    const glm::vec3 below(0, 0.9f, 0);
    const Image open = test::renderImage(cardOverFloor(Card::kNone, 0, below), s);
    const Image masked = test::renderImage(cardOverFloor(Card::kMask, 0.5f, below), s);
    EXPECT_LT(worstRatio(masked, open, +1), 1e-3) << "cut-out: lit as without the card";
    EXPECT_LT(meanRatio(masked, open, -1), 1e-6) << "opaque: shadowed";
    const Image solid = test::renderImage(cardOverFloor(Card::kMask, 0.1f, below), s);
    EXPECT_LT(meanRatio(solid, open, +1), 1e-6) << "alpha 0.2 >= cutoff 0.1: opaque";
}

// MASK on camera rays: seen from above, the floor shows through the cut-out half of
// the card as it does without the card; the opaque half shows the card.
TEST(AlphaRender, CameraRaysSeeThroughTheCutOut) {
    RenderSettings s = planeSettings();
    const glm::vec3 above(0, kCameraHeight, 0);
    const Image open = test::renderImage(cardOverFloor(Card::kNone, 0, above), s);
    const Image masked = test::renderImage(cardOverFloor(Card::kMask, 0.5f, above), s);
    EXPECT_LT(worstRatio(masked, open, +1), 1e-3);
    EXPECT_GT(meanRatio(masked, open, -1), 1.5) << "the card (0.5/pi at 1 m) outshines the floor (0.8/pi/4 at 2 m)";
}

// BLEND is stochastic transparency: through alpha 0.2 a shadow ray passes with
// probability 0.8, so the floor there averages 0.8 of its unshadowed radiance.
TEST(AlphaRender, BlendLetsOneMinusAlphaThrough) {
    RenderSettings s = planeSettings();
    s.passes = 16;
    const glm::vec3 below(0, 0.9f, 0);
    const Image open = test::renderImage(cardOverFloor(Card::kNone, 0, below), s);
    const Image blend = test::renderImage(cardOverFloor(Card::kBlend, 0.5f, below), s);
    EXPECT_NEAR(meanRatio(blend, open, +1), 0.8, 0.02);
    EXPECT_LT(meanRatio(blend, open, -1), 1e-6) << "alpha 1: opaque";
}

// A known tilt moves the highlight the known way: tilted by theta towards +T (+x),
// the irradiance I (h cos - x sin) / r^3 peaks at x* = h (3 cos - sqrt(9 cos^2 + 8 sin^2))
// / (4 sin) < 0, and every pixel is (h cos - x sin) / h of the flat plane's.
TEST(NormalMapRender, ATiltTowardsTheTangentMovesTheHighlightTheKnownWay) {
    const RenderSettings s = planeSettings();
    const float theta = 0.5f, c = std::cos(theta), sn = std::sin(theta);
    const Image flat = test::renderImage(normalMappedPlane(std::nullopt, {}), s);
    const Image tilted = test::renderImage(normalMappedPlane(glm::vec3(sn, 0, c), {1, 0, 0, 1}), s);
    expectTilt(tilted, flat, glm::vec3(sn, c, 0), "tilted towards +x");
    const float peak = kLightHeight * (3 * c - std::sqrt(9 * c * c + 8 * sn * sn)) / (4 * sn);
    const float pixel = 2 * kCameraHeight * std::tan(0.5f * kPlaneFov) / s.width;
    EXPECT_NEAR(planePoint(flat, brightestColumn(flat), 0).x, 0.0f, pixel);
    EXPECT_NEAR(planePoint(tilted, brightestColumn(tilted), 0).x, peak, 1.01f * pixel);
    EXPECT_LT(peak, -3 * pixel);  // a shift the test can see
    // The same texel with the tangent along -x tilts the other way.
    const Image mirrored = test::renderImage(normalMappedPlane(glm::vec3(sn, 0, c), {-1, 0, 0, 1}), s);
    expectTilt(mirrored, flat, glm::vec3(-sn, c, 0), "tangent along -x");
}

// The texel's y runs along the bitangent w cross(N, T): cross(+y, +x) = -z for w = +1
// (the image's up), +z for w = -1; the texture's scale shrinks the tilt.
TEST(NormalMapRender, TheBitangentFollowsTheHandednessAndTheScaleTheTilt) {
    const RenderSettings s = planeSettings();
    const float theta = 0.5f, c = std::cos(theta), sn = std::sin(theta);
    const Image flat = test::renderImage(normalMappedPlane(std::nullopt, {}), s);
    const glm::vec3 tn(0, sn, c);
    expectTilt(test::renderImage(normalMappedPlane(tn, {1, 0, 0, 1}), s), flat, glm::vec3(0, c, -sn), "w = +1");
    expectTilt(test::renderImage(normalMappedPlane(tn, {1, 0, 0, -1}), s), flat, glm::vec3(0, c, sn), "w = -1");
    Scene halved = normalMappedPlane(tn, {1, 0, 0, 1});
    halved.materials[0].normalScale = 0.5f;
    expectTilt(test::renderImage(halved, s), flat, glm::vec3(0, c, -0.5f * sn), "scale 0.5");
}

// Beer-Lambert (KHR_materials_volume): through a slab of thickness d the light is
// exp(-sigma d) of what clear glass lets through, less for the internal reflections,
// which run 3d, 5d...: ratio = e^-sd (1 - R^2) / (1 - R^2 e^-2sd), R = 0.04.
TEST(VolumeRender, SolidGlassAttenuatesByBeerLambert) {
    RenderSettings s;
    s.width = 8;
    s.height = 8;
    s.passes = 32;
    s.photons = 0;
    const glm::vec3 sigma(std::log(2.0f), std::log(4.0f), 0.0f);
    const Image clear = test::renderImage(wallBehindGlass(glm::vec3(0.0f)), s);
    const Image tinted = test::renderImage(wallBehindGlass(sigma), s);
    double sums[2][3] = {};
    for (size_t i = 0; i < clear.rgb.size(); ++i) {
        sums[0][i % 3] += clear.rgb[i];
        sums[1][i % 3] += tinted.rgb[i];
    }
    const double r2 = 0.04 * 0.04;
    for (int c = 0; c < 3; ++c) {
        const double t = std::exp(-double(sigma[c]));
        const double expected = t * (1 - r2) / (1 - r2 * t * t);
        EXPECT_NEAR(sums[1][c] / sums[0][c], expected, 0.015) << "channel " << c;
    }
    EXPECT_GT(sums[0][0] / clear.rgb.size() * 3, 0.85);  // clear glass passes (1 - R)^2 / (1 - R^2)
}

// Rough glass against an independent renderer in a closed box whose inner walls glow
// with radiance 1 and reflect nothing: lossless glass shows 1 everywhere, so what the
// image falls short of 1 is what the single-scattering GGX dielectric loses over every
// bounce through and inside the sphere. Mitsuba 3's roughdielectric, same setup
// (bench/peer/rough_glass_furnace.py: 3.9.1, 4096 spp, its analytic sphere against our
// 48 x 24 facets): 1, 0.99427 and 0.91559 at roughness 0, 0.2 and 0.4.
TEST(RoughGlassRender, ASphereInAGlowingBoxLosesWhatMitsubasLoses) {
    RenderSettings s;
    s.width = s.height = 16;
    s.passes = 64;
    s.photons = 0;
    s.maxDepth = 64;
    const struct {
        float roughness, mitsuba, tolerance;
    } cases[] = {{0.0f, 1.0f, 1e-3f}, {0.2f, 0.99427f, 6e-4f}, {0.4f, 0.91559f, 6e-3f}};
    for (const auto& c : cases) {
        test::SceneBuilder b;
        Material glow = test::diffuse(0.0f);
        glow.emission = glm::vec3(1.0f);
        b.box(glm::vec3(-3), glm::vec3(3), b.material(glow), test::SceneBuilder::Facing::kInward);
        Material glass;
        glass.baseColor = glm::vec3(1.0f);  // untinted
        glass.thinWalled = false;           // a solid sphere (KHR_materials_volume)
        glass.transmission = 1.0f;
        glass.ior = 1.5f;
        glass.roughness = c.roughness;
        const uint32_t g = b.material(glass);
        const int nu = 48, nv = 24;
        auto at = [&](int i, int j) {
            const float theta = std::numbers::pi_v<float> * float(j) / nv,
                        phi = 2.0f * std::numbers::pi_v<float> * float(i) / nu;
            return glm::vec3(std::sin(theta) * std::cos(phi), std::cos(theta), std::sin(theta) * std::sin(phi));
        };
        for (int j = 0; j < nv; ++j)
            for (int i = 0; i < nu; ++i) {  // wound outwards
                if (j > 0) b.triangle(at(i, j), at(i + 1, j), at(i + 1, j + 1), g);
                if (j < nv - 1) b.triangle(at(i, j), at(i + 1, j + 1), at(i, j + 1), g);
            }
        b.camera({0, 0, 2.5f}, {0, 0, 0}, {0, 1, 0}, 0.6f);
        const double mean = meanOf(test::renderImage(b.build(), s));
        std::printf("roughness %.1f: mean %.5f (Mitsuba %.5f)\n", c.roughness, mean, c.mitsuba);
        EXPECT_NEAR(mean, c.mitsuba, c.tolerance) << "roughness " << c.roughness;
    }
}

TEST(GlossyRender, DirectLightByMisMatchesTheClosedForm) {
    RenderSettings s;
    s.width = 8;
    s.height = 8;
    s.passes = 96;
    s.photons = 0;  // direct light only: emission plus one reflection of it
    const float L = 2.0f;
    const Image img = test::renderImage(glowingGlossyCube(L), s);
    const double albedo = 1.0 - std::log(2.0);
    EXPECT_NEAR(meanOf(img), L * (1.0 + albedo), 0.02 * L * (1.0 + albedo));
}

}  // namespace pf
