#include "knn_harness.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <sstream>
#include <string>

#include "gl/compute_program.h"
#include "gl/dispatch.h"
#include "shared/bindings.h"
#include "support/gpu_context.h"

namespace pf::test {

namespace {

constexpr uint32_t kKnnStride = 8 + KNN_MAX_K;  // shaders/tests/knn_query.comp
constexpr uint32_t kRadiusStride = 12;          // shaders/tests/radius_query.comp

// Programs are compiled once per shader and defines (llvmpipe compiles slowly).
const gl::ComputeProgram& program(const std::string& path, const gl::Defines& defines) {
    static std::map<std::string, gl::ComputeProgram> cache;
    std::string key = path;
    for (const auto& [name, value] : defines) key += "|" + name + "=" + value;
    auto it = cache.find(key);
    if (it == cache.end())
        it = cache.emplace(key, gl::ComputeProgram(path, defines)).first;
    return it->second;
}

std::vector<uint32_t> dispatchQueries(const KnnPhotonMap& map,
                                      const std::vector<KnnQuery>& queries,
                                      const gl::ComputeProgram& p, uint32_t stride) {
    map.bind();
    gl::Buffer in = gl::Buffer::of(queries);
    gl::Buffer out(queries.size() * stride * sizeof(uint32_t));
    in.bindStorage(BINDING_TEST_IN);
    out.bindStorage(BINDING_TEST_OUT);
    p.set("u_count", uint32_t(queries.size()));
    gl::dispatch("test: knn queries", p, queries.size());
    return out.download<uint32_t>(queries.size() * stride);
}

void setCommon(const gl::ComputeProgram& p, const KnnOptions& o) {
    p.set("u_flagMask", o.flagMask);
    p.set("u_flagValue", o.flagValue);
    p.set("u_coneFilter", uint32_t(o.coneFilter));
    p.set("u_albedo", o.albedo);
}

glm::vec3 vec3At(const std::vector<uint32_t>& raw, size_t at) {
    return {gpu::bitsToFloat(raw[at]), gpu::bitsToFloat(raw[at + 1]),
            gpu::bitsToFloat(raw[at + 2])};
}

std::string describe(const KnnQuery& q) {
    std::ostringstream s;
    s.precision(9);
    s << "query (" << q.position.x << ", " << q.position.y << ", " << q.position.z
      << ") maxRadius " << q.position.w << ": ";
    return s.str();
}

}  // namespace

KnnPhotonMap::KnnPhotonMap(const std::vector<gpu::GpuPhoton>& photons,
                           const gpu::GpuPhotonGrid& grid)
    : m_grid(grid), m_reference(buildPhotonGridReference(photons, grid)) {
    gpuContext();
    m_grid.counts = glm::uvec4(photons.size(), photons.size(), 0, 0);
    m_gridBuffer = gl::Buffer(sizeof m_grid, &m_grid);
    m_cellStart = gl::Buffer::of(m_reference.cellStart);
    m_cellCount = gl::Buffer::of(m_reference.cellCount);
    m_photons = gl::Buffer::of(m_reference.photons);
    m_cellStartTexels = gl::BufferTexture(m_cellStart, GL_R32UI);
    m_cellCountTexels = gl::BufferTexture(m_cellCount, GL_R32UI);
    m_photonTexels = gl::BufferTexture(m_photons, GL_RGBA32UI);
}

void KnnPhotonMap::bind() const {
    m_gridBuffer.bindStorage(BINDING_PHOTON_GRID);
    m_cellStartTexels.bindUnit(TEXUNIT_CELL_START);
    m_cellCountTexels.bindUnit(TEXUNIT_CELL_COUNT);
    m_photonTexels.bindUnit(TEXUNIT_GRID_PHOTONS);
}

gpu::GpuPhotonGrid gridOver(const std::vector<gpu::GpuPhoton>& photons, float cellSize) {
    Bounds b;
    for (const auto& p : photons) b.extend(glm::vec3(p.position));
    PhotonGridOptions o;
    o.cellSize = cellSize;
    return choosePhotonGrid(b, 0.0, uint32_t(photons.size()), o);
}

gpu::GpuPhoton makePhoton(glm::vec3 position, glm::vec3 power, glm::vec3 direction,
                          uint32_t flags) {
    gpu::GpuPhoton p{};
    p.position = glm::vec4(position, 0);
    p.power = glm::vec4(power, 0);
    p.direction = glm::vec4(direction, gpu::bitsToFloat(flags));
    return p;
}

namespace {
gpu::GpuPhoton randomPhoton(glm::vec3 position, std::mt19937& rng, glm::vec3 direction) {
    std::uniform_real_distribution<float> u(0.0f, 1.0f);
    glm::vec3 power(0.5f + u(rng), 0.5f + u(rng), 0.5f + u(rng));
    return makePhoton(position, power * 1e-3f, direction,
                      u(rng) < 0.3f ? PHOTON_FLAG_CAUSTIC : 0u);
}
}  // namespace

std::vector<gpu::GpuPhoton> uniformPhotons(size_t n, glm::vec3 lo, glm::vec3 hi,
                                           uint32_t seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> u(0.0f, 1.0f);
    std::vector<gpu::GpuPhoton> out;
    out.reserve(n);
    for (size_t i = 0; i < n; ++i) {
        glm::vec3 p = lo + (hi - lo) * glm::vec3(u(rng), u(rng), u(rng));
        out.push_back(randomPhoton(p, rng, glm::vec3(0, 0, -1)));
    }
    return out;
}

std::vector<gpu::GpuPhoton> clusteredPhotons(size_t blobs, size_t perBlob, float sigma,
                                             size_t background, uint32_t seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> u(0.0f, 1.0f);
    std::normal_distribution<float> g(0.0f, sigma);
    std::vector<gpu::GpuPhoton> out =
        uniformPhotons(background, glm::vec3(0), glm::vec3(1), seed + 1);
    for (size_t b = 0; b < blobs; ++b) {
        glm::vec3 centre(0.2f + 0.6f * u(rng), 0.2f + 0.6f * u(rng),
                         0.2f + 0.6f * u(rng));
        for (size_t i = 0; i < perBlob; ++i) {
            glm::vec3 p =
                glm::clamp(centre + glm::vec3(g(rng), g(rng), g(rng)), 0.0f, 1.0f);
            out.push_back(randomPhoton(p, rng, glm::vec3(0, 0, -1)));
        }
    }
    return out;
}

std::vector<gpu::GpuPhoton> planePhotons(size_t n, float fromBelow, uint32_t seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> u(0.0f, 1.0f);
    std::vector<gpu::GpuPhoton> out;
    out.reserve(n);
    for (size_t i = 0; i < n; ++i) {
        glm::vec3 p(u(rng), u(rng), 0.5f);
        glm::vec3 d = glm::normalize(glm::vec3(u(rng) - 0.5f, u(rng) - 0.5f, -1.0f));
        if (u(rng) < fromBelow) d.z = -d.z;
        out.push_back(randomPhoton(p, rng, d));
    }
    return out;
}

std::vector<KnnQuery> uniformQueries(size_t n, glm::vec3 lo, glm::vec3 hi, float radius,
                                     uint32_t seed, glm::vec3 normal) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> u(0.0f, 1.0f);
    std::vector<KnnQuery> out(n);
    for (auto& q : out) {
        q.position =
            glm::vec4(lo + (hi - lo) * glm::vec3(u(rng), u(rng), u(rng)), radius);
        q.normal = glm::vec4(normal, 0);
    }
    return out;
}

std::vector<KnnGpuResult> runKnnQueries(const KnnPhotonMap& map,
                                        const std::vector<KnnQuery>& queries,
                                        const KnnOptions& options) {
    const auto& p = program("tests/knn_query.comp", options.defines);
    setCommon(p, options);
    p.set("u_k", options.k);
    p.set("u_estimateOnly", 0u);
    std::vector<uint32_t> raw = dispatchQueries(map, queries, p, kKnnStride);
    std::vector<KnnGpuResult> out(queries.size());
    for (size_t q = 0; q < queries.size(); ++q) {
        const size_t base = q * kKnnStride;
        KnnGpuResult& r = out[q];
        r.count = raw[base];
        r.truncated = raw[base + 1] != 0;
        r.radius2 = gpu::bitsToFloat(raw[base + 2]);
        r.radiance = vec3At(raw, base + 3);
        const uint32_t n = std::min<uint32_t>(r.count, KNN_MAX_K);
        r.indices.assign(raw.begin() + base + 8, raw.begin() + base + 8 + n);
    }
    return out;
}

std::vector<glm::vec3> runKnnEstimates(const KnnPhotonMap& map,
                                       const std::vector<KnnQuery>& queries,
                                       const KnnOptions& options) {
    const auto& p = program("tests/knn_query.comp", options.defines);
    setCommon(p, options);
    p.set("u_k", options.k);
    p.set("u_estimateOnly", 1u);
    std::vector<uint32_t> raw = dispatchQueries(map, queries, p, kKnnStride);
    std::vector<glm::vec3> out(queries.size());
    for (size_t q = 0; q < queries.size(); ++q) out[q] = vec3At(raw, q * kKnnStride + 3);
    return out;
}

std::vector<RadiusGpuResult> runRadiusQueries(const KnnPhotonMap& map,
                                              const std::vector<KnnQuery>& queries,
                                              const KnnOptions& options) {
    const auto& p = program("tests/radius_query.comp", options.defines);
    setCommon(p, options);
    std::vector<uint32_t> raw = dispatchQueries(map, queries, p, kRadiusStride);
    std::vector<RadiusGpuResult> out(queries.size());
    for (size_t q = 0; q < queries.size(); ++q) {
        const size_t base = q * kRadiusStride;
        out[q].count = raw[base];
        out[q].truncated = raw[base + 1] != 0;
        out[q].flux = vec3At(raw, base + 2);
        out[q].coneFlux = vec3At(raw, base + 5);
        out[q].radiance = vec3At(raw, base + 8);
    }
    return out;
}

PhotonFilter filterOf(const KnnQuery& query, const KnnOptions& options) {
    return PhotonFilter{glm::vec3(query.normal), options.flagMask, options.flagValue};
}

::testing::AssertionResult radianceNear(glm::dvec3 expected, glm::vec3 actual,
                                        double relative) {
    for (int c = 0; c < 3; ++c) {
        const double e = expected[c], a = actual[c];
        if (!(std::abs(a - e) <= relative * std::abs(e) + 1e-30)) {
            return ::testing::AssertionFailure()
                   << "radiance[" << c << "] " << a << " vs reference " << e
                   << " (relative " << (a - e) / e << ")";
        }
    }
    return ::testing::AssertionSuccess();
}

::testing::AssertionResult knnMatchesBruteForce(const KnnPhotonMap& map,
                                                const KnnQuery& query,
                                                const KnnOptions& options,
                                                const KnnGpuResult& gpu) {
    const auto& photons = map.photons();
    const glm::vec3 x(query.position);
    const PhotonFilter filter = filterOf(query, options);
    const KnnResult ref = knnBruteForce(photons, x, options.k, query.position.w, filter);
    auto fail = [&] { return ::testing::AssertionFailure() << describe(query); };
    if (gpu.truncated) return fail() << "truncated";
    if (gpu.count != ref.indices.size()) {
        return fail() << "count " << gpu.count << " vs brute force "
                      << ref.indices.size();
    }
    if (gpu.radius2 != ref.radius2) {
        return fail() << "radius² " << gpu.radius2 << " vs brute force " << ref.radius2;
    }
    const float kth = ref.dist2.empty() ? 0.0f : ref.dist2.back();
    std::set<uint32_t> seen;
    float previous = 0;
    for (uint32_t i : gpu.indices) {
        if (i >= photons.size()) return fail() << "index " << i << " out of range";
        if (!seen.insert(i).second) return fail() << "photon " << i << " listed twice";
        const float d2 = photonDistance2(glm::vec3(photons[i].position), x);
        if (d2 > kth)
            return fail() << "photon " << i << " at d² " << d2 << " beyond k-th " << kth;
        if (!photonAccepted(photons[i], filter))
            return fail() << "photon " << i << " not accepted";
        if (d2 < previous) return fail() << "photons not sorted by distance";
        previous = d2;
    }
    for (size_t j = 0; j < ref.indices.size(); ++j) {
        if (ref.dist2[j] < kth && !seen.count(ref.indices[j])) {
            return fail() << "missing photon " << ref.indices[j] << " at d² "
                          << ref.dist2[j];
        }
    }
    const glm::dvec3 expected =
        radianceEstimate(photons, knnCountedPhotons(ref, options.k), x, glm::dvec3(options.albedo), ref.radius2,
                         options.coneFilter);
    auto near = radianceNear(expected, gpu.radiance, 1e-4);
    if (!near) return fail() << near.message();
    return ::testing::AssertionSuccess();
}

::testing::AssertionResult radiusMatchesBruteForce(const KnnPhotonMap& map,
                                                   const KnnQuery& query,
                                                   const KnnOptions& options,
                                                   const RadiusGpuResult& gpu) {
    const auto& photons = map.photons();
    const glm::vec3 x(query.position);
    const float radius = query.position.w;
    const std::vector<uint32_t> found =
        radiusBruteForce(photons, x, radius, filterOf(query, options));
    auto fail = [&] { return ::testing::AssertionFailure() << describe(query); };
    if (gpu.truncated) return fail() << "truncated";
    if (gpu.count != found.size())
        return fail() << "count " << gpu.count << " vs " << found.size();
    glm::dvec3 flux(0);
    for (uint32_t i : found) flux += glm::dvec3(glm::vec3(photons[i].power));
    auto nearFlux = radianceNear(flux, gpu.flux, 1e-4);
    if (!nearFlux) return fail() << "flux: " << nearFlux.message();
    const glm::dvec3 expected =
        radianceRadiusReference(photons, x, glm::dvec3(options.albedo), radius,
                                options.coneFilter, filterOf(query, options));
    auto near = radianceNear(expected, gpu.radiance, 1e-4);
    if (!near) return fail() << near.message();
    return ::testing::AssertionSuccess();
}

std::vector<KnnGpuResult> expectKnnMatches(const KnnPhotonMap& map,
                                           const std::vector<KnnQuery>& queries,
                                           const KnnOptions& options) {
    std::vector<KnnGpuResult> results = runKnnQueries(map, queries, options);
    size_t failures = 0;
    for (size_t q = 0; q < queries.size() && failures < 5; ++q) {
        auto match = knnMatchesBruteForce(map, queries[q], options, results[q]);
        if (!match) ++failures;
        EXPECT_TRUE(match) << "k = " << options.k << ", query " << q;
    }
    return results;
}

std::vector<RadiusGpuResult> expectRadiusMatches(const KnnPhotonMap& map,
                                                 const std::vector<KnnQuery>& queries,
                                                 const KnnOptions& options) {
    std::vector<RadiusGpuResult> results = runRadiusQueries(map, queries, options);
    size_t failures = 0;
    for (size_t q = 0; q < queries.size() && failures < 5; ++q) {
        auto match = radiusMatchesBruteForce(map, queries[q], options, results[q]);
        if (!match) ++failures;
        EXPECT_TRUE(match) << "query " << q;
    }
    return results;
}

}  // namespace pf::test
