// Scenes the cost-growth sweep and the stability report build in code, filled into
// pf::Scene the way the glTF loader fills it (world-space triangles, one material
// index each), so that their size and their analytic answers are parameters:
//  - sphereRoom: a UV sphere of about N triangles in a closed white box with a point
//    light under the ceiling (the triangle axis of the sweep; the photon and pixel
//    axes use it at a fixed N). Closed, so every photon is stored until roulette.
//  - integratingSphere: a closed inward sphere lit by a narrow spot at its centre
//    (the photon-cluster case; radiance analytic, see stability.cpp).
//  - floorUnderDirectionalLight: one Lambertian floor, a directional light at a
//    given elevation (grazing light; radiance rho E sin(elevation) / pi).
//  - scaledScene: every length times s (positions, bounds, camera, lights).
#pragma once

#include "scene/scene.h"

namespace pf::bench {

// A UV sphere (radius, centre) of `segments` x `rings` appended to `scene` with the
// given material, facing out (or in); returns the triangles added: 2 segments (rings - 1).
size_t appendUvSphere(Scene& scene, glm::vec3 centre, float radius, int segments, int rings, uint32_t material,
                      bool inward);
// segments for a UV sphere (rings = segments / 2) of about `triangles` triangles.
int sphereSegmentsFor(size_t triangles);

Scene sphereRoom(size_t sphereTriangles);
Scene integratingSphere(float radius, float albedo, int segments, float spotOuterAngle, float spotInnerAngle,
                        float intensityWattsPerSr);
Scene floorUnderDirectionalLight(float elevationRadians, float irradiance, float albedo);
Scene scaledScene(const Scene& scene, float s);

}  // namespace pf::bench
