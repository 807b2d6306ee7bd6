// The reference each benchmark run is measured against, chosen per scene:
//  - analytic, when the scene's glTF extras describe a case with a closed form
//    (scenes/README.md): the furnace (radiance e / (1 - a) everywhere) and the point
//    light over a Lambertian plane (L = rho I d / (pi r^3) at distance r from the
//    light, box-filtered over each pixel like the renderer's jittered camera rays),
//    both from the numbers in the file's extras, not from the loaded scene;
//  - else `<referenceDir>/<scene>.exr`, a long progressive photonfarm render made by
//    bench/make-references at the benchmark's resolution, or, where its sidecar
//    `<scene>.json` says `"independent": true`, a render by another renderer (Mitsuba
//    3's particle tracer for point-lit caustics, bench/references/README.md) whose
//    pixels it cannot render completely are NaN: every metric skips them (the mask);
//  - else none: the scene is rendered and timed, but has no error and fails no check.
// Each kind has its own check bounds (see Reference::maxMeanDeviation/maxRelMse).
#pragma once

#include <cmath>
#include <filesystem>
#include <string>

#include "image/image.h"
#include "scene/scene.h"

namespace pf::bench {

struct Reference {
    enum class Kind { kNone, kAnalytic, kImage, kIndependent };
    Kind kind = Kind::kNone;
    std::string source;  // the formula or the file it came from
    Image image;
    // Checks of the final checkpoint of every configuration (a fast wrong result
    // fails): |mean(x)/mean(ref) - 1| and relMSE must stay below these.
    double maxMeanDeviation = 0;
    double maxRelMse = 0;
    // An independent reference's own noise: the relMSE between it and the truth,
    // estimated from two independent halves (its sidecar's "noiseEstimate"; NaN when
    // unknown; analytic answers have none). For independent errors a render measured
    // against it shows about its true relMSE plus this.
    double noiseFloor = std::nan("");

    const char* kindName() const;
};

// Chooses and builds the reference for `sceneName` at width x height.
// A reference file of another size is refused (kNone, with the reason in `source`).
Reference loadReference(const std::string& sceneName, const Scene& scene, int width, int height,
                        const std::filesystem::path& referenceDir);

// The analytic images themselves (exposed for tests and the peer's check).
Image furnaceReference(double radiance, int width, int height);
// I in W/sr, the light's height over the plane and the plane's albedo are the file's
// analytic parameters (scenes/README.md), the camera and light position the scene's.
Image pointOverPlaneReference(const Scene& scene, double intensityWattsPerSr, double lightHeight,
                              double albedo, int width, int height);

}  // namespace pf::bench
