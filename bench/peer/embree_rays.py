#!/usr/bin/env python3
"""Embree's rays/s on the scenes and rays photonfarm traced in the sweep (issue 4, item 5).

For each <sweep>/embree/<scene>.json + .f32 that photonfarm_sweep wrote (the triangle
axis: the sphere room at 1e2 .. 1e6 sphere triangles), this builds an Embree scene of
the same world-space triangles and traces, on the same cores:
  - primary rays: the renderer's camera rays, one a pixel, jittered uniformly in the
    pixel as shaders/render/camera_rays.comp does (the same camera matrix, tan(fov/2)
    and aspect; numpy's random numbers, not the shader's);
  - shadow rays: from each primary hit, offset along the geometric normal by 1e-4 of
    the scene's size, toward the point light, tfar short of the light (the renderer's
    one shadow ray per diffuse hit; none where the light is below the surface, as in
    photonfarm, whose counts are in the .json).
The room is diffuse and closed, so photonfarm's eye rays in a pass are exactly its
camera rays (no specular bounce) and every camera ray hits.

embreex's run() calls rtcIntersect1 / rtcOccluded1 once a ray in a loop on one
thread, so the rays are split over one process per core (the scene built in each
before the clock starts); the time is the slowest process's, from a common start.
Single-ray calls, no packets or streams: a lower bound on what Embree can do.
Embree's time is its best repeat, photonfarm's its best pass (photonfarm_sweep), so
that other work on a shared machine disturbs the fraction as little as it can.
Writes <sweep>/embree.csv; bench/report/growth.py puts photonfarm's rays/s beside it.

  embree_rays.py SWEEP_DIR [--processes N] [--repeats R]
"""
import argparse
import csv
import json
import multiprocessing as mp
import os
import sys
import time

import numpy as np


def camera_rays(cam, seed=1):
    w, h = cam["width"], cam["height"]
    m = np.array(cam["worldFromCameraColumns"], dtype=np.float64).T  # columns -> matrix
    rng = np.random.default_rng(seed)
    ys, xs = np.mgrid[0:h, 0:w]
    jitter = rng.random((h, w, 2))
    nx = (xs + jitter[..., 0]) / w * 2.0 - 1.0
    ny = 1.0 - (ys + jitter[..., 1]) / h * 2.0
    t, a = cam["tanHalfFov"], cam["aspect"]
    d = np.stack([nx * t * a, ny * t, -np.ones_like(nx)], axis=-1).reshape(-1, 3)
    d = d @ m[:3, :3].T
    d /= np.linalg.norm(d, axis=1, keepdims=True)
    o = np.broadcast_to(m[:3, 3], d.shape)
    return np.ascontiguousarray(o, dtype=np.float32), np.ascontiguousarray(d, dtype=np.float32)


def worker(triangles_path, chunks, start, results, index, repeats):
    from embreex import rtcore_scene as rtcs
    from embreex.mesh_construction import TriangleMesh
    tri = np.fromfile(triangles_path, dtype=np.float32).reshape(-1, 3, 3)
    scene = rtcs.EmbreeScene()
    TriangleMesh(scene, tri)
    o, d = chunks["primary"][index]
    scene.run(o[:1], d[:1])  # commit (the BVH build) before the clock
    so, sd, sfar = chunks["shadow"][index]
    times = {"primary": [], "shadow": []}
    for _ in range(repeats):
        start.wait()
        t0 = time.perf_counter()
        scene.run(o, d)
        times["primary"].append(time.perf_counter() - t0)
        start.wait()
        t0 = time.perf_counter()
        scene.run(so, sd, dists=sfar, query="OCCLUDED")
        times["shadow"].append(time.perf_counter() - t0)
    results[index] = times


def shadow_rays(tri_path, cam, o, d):
    from embreex import rtcore_scene as rtcs
    from embreex.mesh_construction import TriangleMesh
    tri = np.fromfile(tri_path, dtype=np.float32).reshape(-1, 3, 3)
    scene = rtcs.EmbreeScene()
    TriangleMesh(scene, tri)
    hit = scene.run(o, d, output=1)
    ok = hit["primID"] >= 0
    p = o.astype(np.float64) + d.astype(np.float64) * hit["tfar"][:, None].astype(np.float64)
    n = hit["Ng"].astype(np.float64)
    n /= np.maximum(np.linalg.norm(n, axis=1, keepdims=True), 1e-30)
    n *= np.where(np.sum(n * d, axis=1, keepdims=True) > 0, -1.0, 1.0)  # face the camera
    light = np.array(cam["light"], dtype=np.float64)
    p = p + n * (1e-4 * cam["sceneScale"])
    to_light = light - p
    dist = np.linalg.norm(to_light, axis=1)
    l = to_light / dist[:, None]
    ok &= np.sum(l * n, axis=1) > 0  # light above the surface
    return (np.ascontiguousarray(p[ok], np.float32), np.ascontiguousarray(l[ok], np.float32),
            np.ascontiguousarray(dist[ok] * (1 - 1e-4), np.float32), int(ok.sum()), int((hit["primID"] >= 0).sum()))


def measure(tri_path, cam, processes, repeats):
    o, d = camera_rays(cam)
    so, sd, sfar, n_shadow, n_hits = shadow_rays(tri_path, cam, o, d)
    split = lambda a: np.array_split(a, processes)
    chunks = {"primary": list(zip(split(o), split(d))), "shadow": list(zip(split(so), split(sd), split(sfar)))}
    ctx = mp.get_context("fork")
    start = ctx.Barrier(processes)
    with ctx.Manager() as manager:
        results = manager.dict()
        procs = [ctx.Process(target=worker, args=(tri_path, chunks, start, results, i, repeats))
                 for i in range(processes)]
        for p in procs:
            p.start()
        for p in procs:
            p.join()
        if any(p.exitcode != 0 for p in procs):
            raise RuntimeError("an Embree worker process failed")
        res = dict(results)
    # Per repeat, the slowest process; then the best repeat (least disturbed by load).
    primary = min(max(res[i]["primary"][r] for i in range(processes)) for r in range(repeats))
    shadow = min(max(res[i]["shadow"][r] for i in range(processes)) for r in range(repeats))
    return {"primaryRays": len(o), "primaryHits": n_hits, "primarySeconds": primary,
            "primaryRaysPerS": len(o) / primary, "shadowRays": n_shadow, "shadowSeconds": shadow,
            "shadowRaysPerS": n_shadow / shadow if shadow > 0 else float("nan")}


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("sweep_dir")
    ap.add_argument("--processes", type=int, default=os.cpu_count() or 1)
    ap.add_argument("--repeats", type=int, default=10)
    args = ap.parse_args()
    try:
        import embreex  # noqa: F401
    except ImportError as e:
        print(f"embree_rays.py: cannot import embreex ({e}); bench/run --install-peer installs it", file=sys.stderr)
        return 3
    edir = os.path.join(args.sweep_dir, "embree")
    names = sorted(f[:-5] for f in os.listdir(edir) if f.endswith(".json")) if os.path.isdir(edir) else []
    if not names:
        print(f"embree_rays.py: nothing in {edir} (run photonfarm_sweep with the triangles axis)", file=sys.stderr)
        return 2
    load = os.getloadavg()
    rows = []
    for name in sorted(names, key=lambda n: json.load(open(os.path.join(edir, n + ".json")))["triangles"]):
        cam = json.load(open(os.path.join(edir, name + ".json")))
        r = measure(os.path.join(edir, name + ".f32"), cam, args.processes, args.repeats)
        pf = cam["photonfarm"]
        row = {"scene": name, "triangles": cam["triangles"], "width": cam["width"], "height": cam["height"],
               "processes": args.processes, **r,
               "photonfarmEyeRaysPerPass": pf["eyeRaysPerPass"], "photonfarmShadowRaysPerPass": pf["shadowRaysPerPass"],
               "photonfarmEyeRaysPerS": pf["eyeRaysPerS"], "photonfarmShadowRaysPerS": pf["shadowRaysPerS"],
               "photonfarmBestEyeRaysPerS": pf["bestEyeRaysPerS"],
               "photonfarmBestShadowRaysPerS": pf["bestShadowRaysPerS"],
               # Best pass over best repeat: both the least disturbed by other work.
               "eyeFraction": pf["bestEyeRaysPerS"] / r["primaryRaysPerS"],
               "shadowFraction": pf["bestShadowRaysPerS"] / r["shadowRaysPerS"],
               "loadAverage": os.getloadavg()[0]}
        rows.append(row)
        print(f"  {name}: Embree {r['primaryRaysPerS']:.3g} primary, {r['shadowRaysPerS']:.3g} shadow rays/s; "
              f"photonfarm (best pass) {pf['bestEyeRaysPerS']:.3g} / {pf['bestShadowRaysPerS']:.3g} "
              f"({row['eyeFraction']:.3g} / {row['shadowFraction']:.3g} of Embree)")
    with open(os.path.join(args.sweep_dir, "embree.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0].keys()))
        w.writeheader()
        w.writerows(rows)
    with open(os.path.join(args.sweep_dir, "embree.json"), "w") as f:
        import embreex
        json.dump({"embreex": getattr(embreex, "__version__", "4.4.0.post1"), "processes": args.processes,
                   "repeats": args.repeats, "loadAverageStart": load[0], "loadAverageEnd": os.getloadavg()[0]}, f,
                  indent=2)
    return 0


if __name__ == "__main__":
    sys.exit(main())
