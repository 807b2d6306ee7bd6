// The environment light (Scene::environment; lib/environment_light.glsl, render/light_table.h):
// radiance from infinity seen by escaping eye rays, sampled by next-event estimation and
// emitting photons over a disc that covers the scene. Analytic cases: a convex diffuse
// object of albedo a under a constant sky L has radiance a L (it sees only the sky); an
// albedo-1 scene of any shape under it has radiance L everywhere (the white furnace),
// its inner faces lit mostly by photons; and the first-hit photon flux on a closed convex
// object is pi L times its area.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include <OpenImageIO/imageio.h>

#include "bvh/bvh_builder.h"
#include "gl/buffer_texture.h"
#include "gl/compute_program.h"
#include "gl/dispatch.h"
#include "image/environment_image.h"
#include "image/image_io.h"
#include "render/environment_map.h"
#include "photons/photon_tracer.h"
#include "render/frame_constants.h"
#include "render/gpu_scene.h"
#include "render/renderer.h"
#include "scene/camera_selection.h"
#include "scene/gltf_loader.h"
#include "support/gpu_context.h"
#include "support/render_image.h"
#include "support/scene_builder.h"
#include "support/test_paths.h"

namespace pf {
namespace {

const glm::vec3 kSky(1.0f, 0.5f, 0.25f);  // W/(m^2 sr)

EnvironmentLight constantSky(glm::vec3 radiance, float strength = 1.0f) {
    EnvironmentLight e;
    e.color = radiance;
    e.strength = strength;
    return e;
}

RenderSettings small(int w, int h, int passes, int photons) {
    RenderSettings s;
    s.width = w;
    s.height = h;
    s.passes = passes;
    s.photons = photons;
    return s;
}

double channelMean(const Image& img, int c) {
    double sum = 0;
    for (size_t i = 0; i < img.rgb.size() / 3; ++i) sum += img.rgb[3 * i + c];
    return sum / double(img.rgb.size() / 3);
}

// A solid unit cube of albedo `albedo` at the origin, under a constant sky, seen from
// `eye` with a field of view of `yfov`.
Scene cubeUnderSky(float albedo, glm::vec3 eye, glm::vec3 target, float yfov) {
    test::SceneBuilder b;
    b.box(glm::vec3(-0.5f), glm::vec3(0.5f), b.material(test::diffuse(albedo)), test::SceneBuilder::Facing::kOutward);
    b.camera(eye, target, {0, 1, 0}, yfov);
    Scene scene = b.build();
    scene.environment = constantSky(kSky);
    return scene;
}

// An open box (floor and four walls of zero thickness, no lid), white, under the sky;
// the camera looks in from above, seeing the inside, the outside and the sky.
Scene openBox(float albedo) {
    test::SceneBuilder b;
    const uint32_t white = b.material(test::diffuse(albedo));
    auto face = [&](glm::vec3 c, glm::vec3 e1, glm::vec3 e2) { b.quad(c, c + e1, c + e1 + e2, c + e2, white); };
    face({-1, 0, -1}, {0, 0, 2}, {2, 0, 0});  // floor, facing up
    face({-1, 0, -1}, {2, 0, 0}, {0, 1, 0});  // z = -1
    face({-1, 0, 1}, {0, 1, 0}, {2, 0, 0});   // z = 1
    face({-1, 0, -1}, {0, 1, 0}, {0, 0, 2});  // x = -1
    face({1, 0, -1}, {0, 0, 2}, {0, 1, 0});   // x = 1
    b.camera({0.3f, 3.0f, 2.2f}, {0, 0.2f, 0}, {0, 1, 0}, 0.9f);
    Scene scene = b.build();
    scene.environment = constantSky(kSky);
    return scene;
}

// A w x h image, black but for one texel (i, j) of radiance `bright`.
EnvironmentLight oneBrightTexel(uint32_t w, uint32_t h, uint32_t i, uint32_t j, float bright, float rotation) {
    EnvironmentLight e;
    e.image = "one_texel.hdr";
    e.width = w;
    e.height = h;
    e.rotation = rotation;
    e.rgb.assign(3 * size_t(w) * h, 0.0f);
    for (int c = 0; c < 3; ++c) e.rgb[3 * (size_t(j) * w + i) + c] = bright;
    return e;
}

// A varied 16 x 8 image: a gradient with a bright spot and a black row.
EnvironmentLight variedImage(float rotation) {
    EnvironmentLight e;
    e.image = "varied.hdr";
    e.width = 16;
    e.height = 8;
    e.rotation = rotation;
    for (uint32_t j = 0; j < 8; ++j)
        for (uint32_t i = 0; i < 16; ++i) {
            const float v = j == 6 ? 0.0f : (i == 5 && j == 2 ? 30.0f : 0.1f + 0.05f * float(i + j));
            e.rgb.insert(e.rgb.end(), {v, 0.5f * v, v});
        }
    return e;
}

// A floor with a cube on it, seen from above at an angle; the cube of rough metal
// where `glossyCube` (its direct light by MIS of light and BRDF sampling).
Scene floorAndCube(bool glossyCube = false) {
    test::SceneBuilder b;
    const uint32_t grey = b.material(test::diffuse(0.6f));
    Material metal = test::diffuse(0.9f);
    metal.metallic = 1.0f;
    metal.roughness = 0.45f;
    b.quad({-3, 0, -3}, {-3, 0, 3}, {3, 0, 3}, {3, 0, -3}, grey);
    b.box({-0.6f, 0, -0.6f}, {0.6f, 1.2f, 0.6f}, glossyCube ? b.material(metal) : grey,
          test::SceneBuilder::Facing::kOutward);
    b.camera({0.5f, 4.5f, 4.0f}, {0, 0.3f, 0}, {0, 1, 0}, 0.9f);
    return b.build();
}

}  // namespace

// Escaping camera rays see the sky's radiance, and a convex diffuse object filling the
// view has a L (next-event estimation alone: its photons never come back to it).
TEST(EnvironmentLight, TheSkyAndAConvexObjectUnderItAreAnalytic) {
    const float albedo = 0.5f;
    // Looking away from the cube: only the sky.
    const Image sky = test::renderImage(cubeUnderSky(albedo, {0, 0, 3}, {0, 0, 6}, 0.8f), small(8, 8, 1, 0));
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(channelMean(sky, c), kSky[c], 1e-5 * kSky[c]);
    // Close to a face, which fills the view; with photons and without.
    for (int photons : {0, 20000}) {
        SCOPED_TRACE(photons);
        const Image face = test::renderImage(cubeUnderSky(albedo, {0.1f, 0.05f, 1.2f}, {0, 0, 0}, 0.5f),
                                             small(16, 16, 16, photons));
        for (int c = 0; c < 3; ++c) EXPECT_NEAR(channelMean(face, c), albedo * kSky[c], 0.005 * albedo * kSky[c]);
    }
}

// The white furnace: every surface of albedo 1 under a constant sky L has radiance L,
// however it is shaped. Inside the open box most of it is indirect light, from photons
// the sky emitted, so the environment's photons must carry the right flux. (Seeds 1-7
// give 0.9963 .. 1.0007 on llvmpipe: the tolerance is about three standard deviations.)
TEST(EnvironmentLight, WhiteFurnaceIsTheSkyEverywhere) {
    const Scene scene = openBox(1.0f);
    RenderSettings s = small(32, 32, 64, 40000);
    s.photonBounces = 64;
    const Image img = test::renderImage(scene, s);
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(channelMean(img, c), kSky[c], 0.005 * kSky[c]) << "channel " << c;
    // Without photons only direct light is left: the inside is darker (a check that
    // the photons carried what they should, not that the box is lit directly).
    s.photons = 0;
    EXPECT_LT(channelMean(test::renderImage(scene, s), 0), 0.9 * kSky[0]);
}

// A rough metal of reflectance 1 under a constant sky, seen along its normal, has
// radiance L times its directional albedo there: Mitsuba 3's roughconductor gives
// 0.9157 at GGX alpha 0.25 (tests/gpu/render/brdf_test.cpp). Its direct light is MIS
// of the sky's samples and the BRDF's rays that escape (lib/lights.glsl
// environmentEscape): an unweighted escape would count the BRDF's share twice, none
// would lose it.
TEST(EnvironmentLight, RoughMetalUnderTheSkyIsItsAlbedoByMis) {
    test::SceneBuilder b;
    Material metal = test::diffuse(1.0f);
    metal.metallic = 1.0f;
    metal.roughness = 0.5f;  // alpha 0.25
    b.quad({-2, -2, 0}, {2, -2, 0}, {2, 2, 0}, {-2, 2, 0}, b.material(metal));
    b.camera({0, 0, 3}, {0, 0, 0}, {0, 1, 0}, 0.1f);
    Scene scene = b.build();
    scene.environment = constantSky(glm::vec3(2.0f));
    const Image img = test::renderImage(scene, small(16, 16, 64, 0));
    EXPECT_NEAR(channelMean(img, 0), 2.0 * 0.9157, 0.015 * 2.0 * 0.9157);
}

// Photons from the sky: the flux of their first hits on a closed convex object is the
// irradiance pi L over its whole surface.
TEST(EnvironmentLight, FirstHitPhotonFluxIsPiLTimesTheArea) {
    test::gpuContext();
    const Scene scene = cubeUnderSky(0.5f, {0, 0, 3}, {0, 0, 0}, 0.8f);
    const Bvh bvh = buildBvh(scene.positions);
    const PackedScene packed = packScene(scene, bvh);
    ASSERT_EQ(packed.lights.environment, 0);
    GpuScene gpuScene(packed);
    RenderSettings settings = small(8, 8, 1, 1);
    gl::Buffer frame(sizeof(gpu::GpuFrame));
    frame.uploadValue(makeFrame(selectCamera(scene, -1, 1.0f), settings, packed, 0));
    frame.bindUniform(BINDING_FRAME);
    gpuScene.bind();
    const uint32_t photons = 400'000;
    PhotonTracer tracer(1 << 16, 1024, 4 * photons, packed.features.defines());
    PhotonTraceOptions options;
    options.photons = photons;
    options.maxBounces = 4;
    options.storeDirect = true;
    const PhotonTraceResult r = tracer.trace(options);
    EXPECT_EQ(r.globalDropped, 0u);
    glm::dvec3 direct(0.0);
    uint32_t count = 0;
    for (const gpu::GpuPhoton& p : tracer.globalPhotons().download<gpu::GpuPhoton>(r.global)) {
        if ((glm::floatBitsToUint(p.direction.w) & PHOTON_FLAG_DIRECT) == 0) continue;
        direct += glm::dvec3(p.power);
        ++count;
    }
    // The cube's shadow on the disc of the bounding radius sqrt(3)/2: a fraction of the
    // photons hits it, each carrying the same flux: binomial noise of about 0.2 %.
    ASSERT_GT(count, 100000u);
    const double area = 6.0;
    for (int c = 0; c < 3; ++c) {
        const double expected = 3.14159265358979 * kSky[c] * area;
        EXPECT_NEAR(direct[c], expected, 0.01 * expected) << "channel " << c;
    }
}

// The sky's caustics: photons aimed at the mirrors' bounding sphere (emitted across a
// disc of its radius, lib/light_emission.glsl emitFromEnvironment) carry the same caustic
// flux as the few regular photons that happen to reach the mirror first (on llvmpipe
// 0.7382 from 15390 aimed, 0.7331 from 2261 regular ones).
TEST(EnvironmentLight, AimedCausticPhotonsCarryTheSameFluxAsRegularOnes) {
    test::gpuContext();
    test::SceneBuilder b;
    Material mirror = test::diffuse(0.9f);
    mirror.metallic = 1.0f;
    mirror.roughness = 0.0f;
    b.quad({-3, 0, -3}, {-3, 0, 3}, {3, 0, 3}, {3, 0, -3}, b.material(test::diffuse(0.6f)));
    b.box({-0.3f, 0.4f, -0.3f}, {0.3f, 1.0f, 0.3f}, b.material(mirror), test::SceneBuilder::Facing::kOutward);
    b.camera({0, 4, 4}, {0, 0, 0}, {0, 1, 0}, 0.9f);
    Scene scene = b.build();
    scene.environment = constantSky(kSky);
    const PackedScene packed = packScene(scene, buildBvh(scene.positions));
    ASSERT_FALSE(packed.specularBounds.empty());
    GpuScene gpuScene(packed);
    gl::Buffer frame(sizeof(gpu::GpuFrame));
    frame.uploadValue(makeFrame(selectCamera(scene, -1, 1.0f), small(8, 8, 1, 1), packed, 0));
    frame.bindUniform(BINDING_FRAME);
    gpuScene.bind();
    PhotonTracer tracer(1 << 18, 400000, 4000000, packed.features.defines());
    auto causticFlux = [&](const PhotonTraceOptions& o, uint32_t* count) {
        const PhotonTraceResult r = tracer.trace(o);
        EXPECT_EQ(r.causticDropped, 0u);
        *count = r.caustic;
        double sum = 0;
        for (const auto& p : tracer.causticPhotons().download<gpu::GpuPhoton>(r.caustic)) sum += p.power.y;
        return sum;
    };
    PhotonTraceOptions regular;
    regular.photons = 1'000'000;
    PhotonTraceOptions aimed;
    aimed.photons = 1000;
    aimed.causticPhotons = 100'000;
    aimed.target = glm::vec4(packed.specularBounds.center(), 0.5f * glm::length(packed.specularBounds.extent()));
    uint32_t regularCount = 0, aimedCount = 0;
    const double regularFlux = causticFlux(regular, &regularCount);
    const double aimedFlux = causticFlux(aimed, &aimedCount);
    ASSERT_GT(regularCount, 2000u);
    EXPECT_GT(aimedCount, regularCount / 10);
    EXPECT_GT(regularFlux, 0.0);
    EXPECT_NEAR(aimedFlux, regularFlux, 0.07 * regularFlux)  // 2261 regular ones: 2 % of noise
        << regularCount << " regular vs " << aimedCount << " aimed caustic photons";
}

// The GLSL sampler draws by the pdf it reports, which is the C++ tables' (chi-square over
// the texels against the C++ cell probabilities), and its pdf and radiance at a
// direction are the C++ twin's.
TEST(EnvironmentLight, GpuSamplerMatchesItsPdfAndTheCpuTables) {
    test::gpuContext();
    const float rotation = 0.6f;
    const EnvironmentLight image = variedImage(rotation);
    const EnvironmentMap map = buildEnvironmentMap(image);
    const gl::Buffer texels = gl::Buffer::of(map.texels), cdf = gl::Buffer::of(map.cdf);
    const gl::BufferTexture texelUnit(texels, GL_RGBA32F), cdfUnit(cdf, GL_R32F);
    texelUnit.bindUnit(TEXUNIT_ENVIRONMENT);
    cdfUnit.bindUnit(TEXUNIT_ENVIRONMENT_CDF);
    const uint32_t n = 200000;
    gl::Buffer out(2 * n * sizeof(glm::vec4));
    out.bindStorage(BINDING_TEST_OUT);
    gl::ComputeProgram program("tests/environment_query.comp");
    program.set("u_count", n);
    program.set("u_width", map.width);
    program.set("u_height", map.height);
    program.set("u_rotation", glm::vec4(std::cos(rotation), std::sin(rotation), 0, 0));
    gl::dispatch("test: environment sampler", program, n);
    const auto result = out.download<glm::vec4>(2 * n);
    std::vector<double> counts(16 * 8, 0.0);
    int pdfMismatches = 0, radianceMismatches = 0;
    for (uint32_t k = 0; k < n; ++k) {
        const glm::vec3 w(result[2 * k]);
        const float pdf = result[2 * k].w;
        ASSERT_GT(pdf, 0.0f);
        ASSERT_NEAR(glm::length(w), 1.0f, 1e-4f);
        const double cpuPdf = environmentPdf(map, w);
        // Float round trips at texel borders and near the poles: a few land in the next texel.
        if (std::abs(result[2 * k + 1].w - cpuPdf) > 2e-3 * cpuPdf || std::abs(pdf - cpuPdf) > 2e-2 * cpuPdf)
            ++pdfMismatches;
        const glm::vec2 uv = environmentUv(rotation, w);
        const int i = std::min(int(uv.x * 16), 15), j = std::min(int(uv.y * 8), 7);
        counts[j * 16 + i] += 1;
        if (std::abs(result[2 * k + 1].x - image.rgb[3 * (j * 16 + i)]) > 1e-4f + 1e-3f * image.rgb[3 * (j * 16 + i)])
            ++radianceMismatches;
    }
    EXPECT_LT(pdfMismatches, int(n / 1000));
    EXPECT_LT(radianceMismatches, int(n / 1000));
    double chi2 = 0;
    for (int j = 0; j < 8; ++j)
        for (int i = 0; i < 16; ++i) {
            // The cell's probability: its cdf masses (render/environment_map.h).
            const size_t row = 9 + size_t(j) * 17;
            const double p = double(map.cdf[j + 1] - map.cdf[j]) * double(map.cdf[row + i + 1] - map.cdf[row + i]);
            if (p == 0) {
                EXPECT_EQ(counts[j * 16 + i], 0.0);
                continue;
            }
            chi2 += (counts[j * 16 + i] - n * p) * (counts[j * 16 + i] - n * p) / (n * p);
        }
    EXPECT_LT(chi2, 157.0);  // 0.1 % critical value for 111 degrees of freedom
}

// An environment black but for one small bright texel lights the scene as a sun would
// from the texel's direction with irradiance L x its solid angle: the same image (mean
// and 8 x 8 blocks) within noise, direct light, shadows and photons' indirect light.
// (On llvmpipe: means 0.1335 and 0.1338, blocks within 0.7 %.)
// With the cube of rough metal, its direct light weighs light sampling against the
// BRDF's rays that escape to the texel (lib/lights.glsl environmentEscape): the sun's is
// a delta, light sampling alone; the same image says the weights sum to one.
TEST(EnvironmentLight, OneBrightTexelIsTheEquivalentSun) {
  for (const bool glossy : {false, true}) {
    SCOPED_TRACE(glossy ? "rough metal cube" : "diffuse cube");
    const uint32_t w = 64, h = 32, i = 41, j = 9;
    const float rotation = 0.5f, bright = 200.0f;
    const double pi = 3.14159265358979;
    const double solidAngle = 2 * pi * (std::cos(pi * j / h) - std::cos(pi * (j + 1) / h)) / w;
    const glm::vec3 toTexel = environmentDirection(rotation, {(i + 0.5f) / w, (j + 0.5f) / h});
    ASSERT_GT(toTexel.y, 0.5f);  // high in the sky
    Scene sky = floorAndCube(glossy);
    sky.environment = oneBrightTexel(w, h, i, j, bright, rotation);
    Scene sun = floorAndCube(glossy);
    PunctualLight l;
    l.type = PunctualLight::Type::kDirectional;
    l.name = "sun";
    l.direction = -toTexel;
    l.intensity = glm::vec3(float(bright * solidAngle));
    sun.lights.push_back(l);
    RenderSettings s = small(32, 32, 32, 20000);
    const Image a = test::renderImage(sky, s), b = test::renderImage(sun, s);
    const double ma = channelMean(a, 1), mb = channelMean(b, 1);
    EXPECT_NEAR(ma, mb, 0.01 * mb);
    for (int by = 0; by < 4; ++by)
        for (int bx = 0; bx < 4; ++bx) {
            double sa = 0, sb = 0;
            for (int y = 8 * by; y < 8 * by + 8; ++y)
                for (int x = 8 * bx; x < 8 * bx + 8; ++x) {
                    sa += a.rgb[3 * (y * 32 + x) + 1];
                    sb += b.rgb[3 * (y * 32 + x) + 1];
                }
            EXPECT_NEAR(sa, sb, 0.03 * sb + 0.005 * 64 * mb) << "block " << bx << ", " << by;
        }
  }
}

// The image file through OpenImageIO (image/environment_image.h): a Radiance .hdr and
// an EXR read as linear RGB, bad texels repaired with a warning, and what cannot be used
// refused with a message naming the file.
TEST(EnvironmentImage, ReadsHdrAndExrAndRepairsBadTexels) {
    const auto dir = test::scratchDir("environment_image");
    {
        auto out = OIIO::ImageOutput::create((dir / "sky.hdr").string());
        ASSERT_TRUE(out);
        const OIIO::ImageSpec spec(4, 2, 3, OIIO::TypeDesc::FLOAT);
        std::vector<float> px(4 * 2 * 3, 0.25f);
        px[3 * 5 + 1] = 3.0f;
        ASSERT_TRUE(out->open((dir / "sky.hdr").string(), spec));
        ASSERT_TRUE(out->write_image(OIIO::TypeDesc::FLOAT, px.data()));
        out->close();
    }
    Scene hdr = cubeUnderSky(0.5f, {0, 0, 3}, {0, 0, 0}, 0.8f);
    hdr.environment->image = (dir / "sky.hdr").string();
    readEnvironmentImage(hdr);
    ASSERT_EQ(hdr.environment->width, 4u);
    ASSERT_EQ(hdr.environment->height, 2u);
    EXPECT_NEAR(hdr.environment->rgb[0], 0.25f, 0.01f);  // RGBE keeps about 1 %
    EXPECT_NEAR(hdr.environment->rgb[3 * 5 + 1], 3.0f, 0.03f);
    EXPECT_TRUE(hdr.warnings.empty());

    Image bad;
    bad.width = 3;
    bad.height = 1;
    bad.rgb = {1, 2, 3, std::nanf(""), -1, 0.5f, INFINITY, 1, 1};
    writeExr(dir / "bad.exr", bad);
    Scene exr = cubeUnderSky(0.5f, {0, 0, 3}, {0, 0, 0}, 0.8f);
    exr.environment->image = (dir / "bad.exr").string();
    readEnvironmentImage(exr);
    EXPECT_EQ(exr.environment->rgb, std::vector<float>({1, 2, 3, 0, 0, 0.5f, 0, 1, 1}));
    ASSERT_EQ(exr.warnings.size(), 2u);
    EXPECT_NE(exr.warnings[0].find("3 NaN, infinite or negative texel values set to 0"), std::string::npos);
    EXPECT_NE(exr.warnings[1].find("is 3 x 1, not 2:1"), std::string::npos);
}

TEST(EnvironmentImage, RefusesMissingEmptyAndHugeImages) {
    const auto dir = test::scratchDir("environment_image");
    auto refusal = [&](const std::string& file) {
        Scene s = cubeUnderSky(0.5f, {0, 0, 3}, {0, 0, 0}, 0.8f);
        s.environment->image = (dir / file).string();
        try {
            readEnvironmentImage(s);
        } catch (const SceneError& e) {
            return std::string(e.what());
        }
        return std::string("no error");
    };
    EXPECT_NE(refusal("missing.hdr").find("the environment image '" + (dir / "missing.hdr").string() +
                                          "' cannot be read"),
              std::string::npos);
    // A Radiance header saying 0 x 0, and one saying 40000 x 20000 with no pixels
    // behind it: refused from the header, before anything is read.
    std::ofstream(dir / "empty.hdr") << "#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n-Y 0 +X 0\n";
    std::ofstream(dir / "huge.hdr") << "#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n-Y 20000 +X 40000\n";
    const std::string empty = refusal("empty.hdr"), huge = refusal("huge.hdr");
    EXPECT_TRUE(empty.find("is empty") != std::string::npos || empty.find("cannot be read") != std::string::npos)
        << empty;
    EXPECT_NE(huge.find("has 40000 x 20000 texels, more than the"), std::string::npos) << huge;
}

// A glTF naming an .exr beside it, loaded and read as the CLI does, renders as the
// analytic case: a convex cube of albedo a under a uniform image L x strength is a L x
// strength, and the sky behind it L x strength.
TEST(EnvironmentImage, GltfWithAnImageBesideItRendersTheAnalyticCube) {
    const auto dir = test::scratchDir("environment_gltf");
    {
        auto out = OIIO::ImageOutput::create((dir / "grey.exr").string());
        const OIIO::ImageSpec spec(8, 4, 3, OIIO::TypeDesc::FLOAT);
        const std::vector<float> px(8 * 4 * 3, 0.5f);
        ASSERT_TRUE(out->open((dir / "grey.exr").string(), spec));
        ASSERT_TRUE(out->write_image(OIIO::TypeDesc::FLOAT, px.data()));
        out->close();
    }
    // A face of albedo 0.5 as a glTF, the camera close to it.
    const nlohmann::json environment = {{"uri", "grey.exr"}, {"strength", 3.0}, {"rotation", 1.0}};
    const nlohmann::json perspective = {{"yfov", 0.5}, {"znear", 0.01}, {"aspectRatio", 1.0}};
    const nlohmann::json grey = {{"baseColorFactor", {0.5, 0.5, 0.5, 1}}, {"metallicFactor", 0.0}};
    nlohmann::json doc = {
        {"asset", {{"version", "2.0"}}},
        {"extensionsUsed", {"PHOTONFARM_lights_environment"}},
        {"extensions", {{"PHOTONFARM_lights_environment", environment}}},
        {"scene", 0},
        {"scenes", {{{"nodes", {0, 1}}}}},
        {"nodes", {{{"mesh", 0}}, {{"camera", 0}, {"translation", {0.1, 0.05, 1.2}}}}},
        {"cameras", {{{"type", "perspective"}, {"perspective", perspective}}}},
        {"materials", {{{"pbrMetallicRoughness", grey}}}}};
    // Two triangles of the +z face, large enough to fill the view (a box's face is all
    // a camera this close sees; the face alone is convex too).
    const std::vector<float> positions = {-2, -2, 0.5f, 2, -2, 0.5f, 2, 2, 0.5f, -2, -2, 0.5f, 2, 2, 0.5f, -2, 2, 0.5f};
    std::ofstream(dir / "face.bin", std::ios::binary)
        .write(reinterpret_cast<const char*>(positions.data()), std::streamsize(positions.size() * sizeof(float)));
    doc["buffers"] = {{{"uri", "face.bin"}, {"byteLength", positions.size() * sizeof(float)}}};
    doc["bufferViews"] = {{{"buffer", 0}, {"byteLength", positions.size() * sizeof(float)}}};
    doc["accessors"] = {{{"bufferView", 0}, {"componentType", 5126}, {"count", 6}, {"type", "VEC3"},
                         {"min", {-2, -2, 0.5}}, {"max", {2, 2, 0.5}}}};
    nlohmann::json mesh;
    mesh["primitives"] = nlohmann::json::array({{{"attributes", {{"POSITION", 0}}}, {"material", 0}}});
    doc["meshes"] = nlohmann::json::array({mesh});
    std::ofstream(dir / "face.gltf") << doc.dump();
    Scene scene = loadScene(dir / "face.gltf");
    readEnvironmentImage(scene);
    ASSERT_TRUE(scene.environment && scene.environment->width == 8);
    // The image's sampler is about uniform here: 1.3 / sqrt(samples) of noise, 0.7 %.
    const Image img = test::renderImage(scene, small(32, 32, 32, 0));
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(channelMean(img, c), 0.5 * 1.5, 0.025 * 0.75) << "channel " << c;
}

// The render settings' environment (--environment, --environment-strength,
// --environment-rotation) over the scene's: a colour replaces it, strength multiplies,
// rotation (degrees) adds; a farm worker takes no file; with no environment at all the
// strength is a warning.
TEST(EnvironmentImage, SettingsReplaceScaleAndTurnTheEnvironment) {
    Scene scene = cubeUnderSky(0.5f, {0, 0, 3}, {0, 0, 6}, 0.8f);  // looking away: the sky
    scene.environment->rotation = 0.25f;
    RenderSettings s = small(8, 8, 1, 0);
    s.environment = "0.5,1,2";
    s.environmentStrength = 2.0;
    s.environmentRotation = 90.0;
    applyEnvironmentSettings(scene, s, EnvironmentFiles::kRefused);
    ASSERT_TRUE(scene.environment.has_value());
    EXPECT_EQ(scene.environment->radiance(), glm::vec3(1.0f, 2.0f, 4.0f));
    EXPECT_NEAR(scene.environment->rotation, 3.14159265f / 2, 1e-6f);  // replaced, then turned
    const Image sky = test::renderImage(scene, s);
    EXPECT_NEAR(channelMean(sky, 2), 4.0, 1e-4);
    // The scene's own, scaled and turned.
    Scene own = cubeUnderSky(0.5f, {0, 0, 3}, {0, 0, 6}, 0.8f);
    own.environment->rotation = 0.25f;
    RenderSettings scaled = small(8, 8, 1, 0);
    scaled.environmentStrength = 3.0;
    scaled.environmentRotation = -90.0;
    applyEnvironmentSettings(own, scaled, EnvironmentFiles::kAllowed);
    EXPECT_EQ(own.environment->radiance(), 3.0f * kSky);
    EXPECT_NEAR(own.environment->rotation, 0.25f - 3.14159265f / 2, 1e-6f);
    // A file on a farm worker: refused, saying what to do.
    RenderSettings file = small(8, 8, 1, 0);
    file.environment = "sky.hdr";
    try {
        applyEnvironmentSettings(own, file, EnvironmentFiles::kRefused);
        ADD_FAILURE() << "no SettingsError";
    } catch (const SettingsError& e) {
        EXPECT_NE(std::string(e.what()).find("give a colour r,g,b"), std::string::npos) << e.what();
    }
    // Strength for a scene without an environment: a warning, nothing else.
    test::SceneBuilder b;
    b.box(glm::vec3(-0.5f), glm::vec3(0.5f), b.material(test::diffuse(0.5f)), test::SceneBuilder::Facing::kOutward);
    Scene dark = b.build();
    applyEnvironmentSettings(dark, scaled, EnvironmentFiles::kAllowed);
    EXPECT_FALSE(dark.environment.has_value());
    ASSERT_EQ(dark.warnings.size(), 1u);
    EXPECT_NE(dark.warnings[0].find("there is no environment light"), std::string::npos);
}

}  // namespace pf
