"""The peer: Mitsuba 3 renders of the same scenes (converted by gltf_to_mitsuba.py) on
a ladder of samples per pixel, timed and measured against the same references as
photonfarm_bench, written as peer.csv beside photonfarm's progress.csv.

Progressive like photonfarm: the ladder 1, 2, 4, ... spp is built by rendering
increments (1, 1, 2, 4, ... 64, then 64 at a time) with fresh seeds and averaging, so
the time at each rung is the cumulative render time. Kernels are compiled before
timing starts (a warm-up render of each increment's size), as photonfarm_bench compiles
its shaders in an untimed warm-up pass (llvmpipe compiles at the first dispatch), which
its timings leave out too.

Integrators: `path` (unidirectional path tracer, next-event estimation) on every scene;
`ptracer` (particle tracer, light paths connected to the camera) where the path tracer
cannot render an effect: caustics from point lights through mirrors and glass. Each row
says what its integrator cannot render in `cannot`.

  python3 bench/peer/render_mitsuba.py --reference-dir bench/results/references \
      --out bench/results --width 96 --height 72 --max-spp 1024 [--scenes a,b]
  python3 bench/peer/render_mitsuba.py --write-reference bench/references/mitsuba \
      --spp 16384 --width 96 --height 72           # long Mitsuba renders, EXR

Variant: llvm_ad_rgb (needs LLVM >= 16: DRJIT_LIBLLVM_PATH, found automatically for
Debian's libllvm19) else scalar_rgb; --variant chooses.
"""

import argparse
import csv
import glob
import json
import math
import os
import sys
import time

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
sys.path.insert(0, HERE)

ALL_SCENES = ["furnace", "point_over_plane", "cornell_box", "textured_plane", "thin_glass", "glass_mirror_box",
              "caustic_ring"]
COLUMNS = ["scene", "renderer", "variant", "width", "height", "spp", "seconds", "relMse", "rmse", "meanRatio",
           "nonFinitePixels", "reference", "cannot"]


def find_libllvm():
    if os.environ.get("DRJIT_LIBLLVM_PATH"):
        return os.environ["DRJIT_LIBLLVM_PATH"]
    for pattern in ["/usr/lib/llvm-1[6-9]/lib/libLLVM.so*", "/usr/lib/x86_64-linux-gnu/libLLVM.so.1[6-9]*",
                    "/usr/lib/x86_64-linux-gnu/libLLVM-1[6-9].so*", "/usr/lib/llvm-2*/lib/libLLVM.so*"]:
        hits = sorted(glob.glob(pattern))
        if hits:
            return hits[-1]
    return None


def choose_variant(requested):
    """Sets DRJIT_LIBLLVM_PATH when needed and returns the variant to use."""
    if requested != "auto":
        if requested.startswith("llvm") and find_libllvm():
            os.environ["DRJIT_LIBLLVM_PATH"] = find_libllvm()
        return requested
    lib = find_libllvm()
    if lib:
        os.environ["DRJIT_LIBLLVM_PATH"] = lib
        return "llvm_ad_rgb"
    return "scalar_rgb"


def read_exr(path):
    import mitsuba as mi
    return np.array(mi.Bitmap(path).convert(mi.Bitmap.PixelFormat.RGB, mi.Struct.Type.Float32, False),
                    dtype=np.float64)


def write_exr(path, img):
    import mitsuba as mi
    os.makedirs(os.path.dirname(path), exist_ok=True)
    mi.Bitmap(img.astype(np.float32), mi.Bitmap.PixelFormat.RGB).write(path)


def compare(img, ref):
    """relMSE, RMSE, mean ratio and non-finite pixels, as bench/error_metrics.cpp."""
    finite = np.isfinite(img) & np.isfinite(ref)
    bad = int((~np.isfinite(img)).any(axis=2).sum())
    x, r = img[finite], ref[finite]
    d = x - r
    rel = float(np.mean(d * d / (r * r + 0.01)))
    rmse = float(math.sqrt(np.mean(d * d)))
    ratio = float(x.sum() / r.sum()) if r.sum() != 0 else float("nan")
    return rel, rmse, ratio, bad


def cannot_render(info, integrator):
    """What `integrator` cannot render in a scene with these features ('' if nothing)."""
    if integrator == "path" and info["delta_lights_only"] and info["has_specular"]:
        return "caustics from point lights (light -> mirror/glass -> diffuse)"
    if integrator == "ptracer" and info["has_specular"]:
        return "diffuse surfaces seen through mirrors/glass (diffuse -> mirror/glass -> camera)"
    return ""


def integrators_for(info):
    out = ["path"]
    if info["delta_lights_only"] and info["has_specular"]:
        out.append("ptracer")
    return out


def mitsuba_integrator(info, integ):
    """The plugin for `integ`: 'path' is Mitsuba's volpath where the scene has an alpha
    mask (path's shadow rays stop at a mask's null side, volpath's pass it)."""
    return {"type": "volpath" if integ == "path" and info.get("has_mask") else integ, "max_depth": -1}


def render_once(mi, scene, spp, seed):
    img = mi.render(scene, spp=spp, seed=seed)
    return np.array(img, dtype=np.float64)  # forces evaluation


def ladder(mi, scene_dict, max_spp, time_limit, chunk=64):
    """Yields (spp, seconds, image) at spp 1, 2, 4, ... (cumulative, progressive).

    The increments are 1, 1, 2, 4, ... up to `chunk`, then `chunk` at a time: Dr.Jit
    compiles one kernel per sample count, so each distinct increment is rendered once
    untimed first (as photonfarm compiles its shaders before its passes are timed)."""
    scene = mi.load_dict(scene_dict)
    increments = [1]
    while sum(increments) < max_spp:
        increments.append(min(sum(increments), chunk))
    for n in sorted(set(increments)):
        render_once(mi, scene, n, 100000 + n)
    total = None
    spp = 0
    seconds = 0.0
    for i, n in enumerate(increments):
        t0 = time.perf_counter()
        img = render_once(mi, scene, n, i)
        seconds += time.perf_counter() - t0
        total = img * n if total is None else total + img * n
        spp += n
        if spp & (spp - 1) == 0 or spp >= max_spp or seconds > time_limit:
            yield spp, seconds, total / spp
        if seconds > time_limit:
            break


def unit_check(path, img, ref):
    """For a scene whose extras give the analytic radiance at the image centre (the
    point light over a plane): Mitsuba's and the reference's centre 2x2 pixels against
    it. This checks the conversion's units (candela / 683, W/(m^2 sr))."""
    extras = json.load(open(path))["scenes"][0].get("extras", {})
    if "intensityWattsPerSr" not in extras or "expectedRadiance" not in extras:
        return None
    h, w = img.shape[:2]
    centre = (slice(h // 2 - 1, h // 2 + 1), slice(w // 2 - 1, w // 2 + 1))
    out = {"expectedRadiance": extras["expectedRadiance"], "mitsubaCentre": float(img[centre].mean())}
    if ref is not None:
        out["referenceCentre"] = float(ref[centre].mean())
    out["mitsubaOverExpected"] = out["mitsubaCentre"] / extras["expectedRadiance"]
    return out


def scene_path(scene_dir, name):
    return os.path.join(scene_dir, name + ".gltf")


def run_ladders(args, variant):
    import mitsuba as mi
    from gltf_to_mitsuba import convert
    os.makedirs(args.out, exist_ok=True)
    out_csv = os.path.join(args.out, "peer.csv")
    notes = {}
    load_start = os.getloadavg()[0]
    with open(out_csv, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(COLUMNS)
        for name in args.scenes:
            ref_file = os.path.join(args.reference_dir, name + ".exr")
            ref = read_exr(ref_file) if os.path.exists(ref_file) else None
            if ref is not None and ref.shape[:2] != (args.height, args.width):
                print(f"render_mitsuba: {ref_file} is {ref.shape[1]}x{ref.shape[0]}, not "
                      f"{args.width}x{args.height}: no error measured", file=sys.stderr)
                ref = None
            _, info = convert(scene_path(args.scene_dir, name), args.width, args.height)
            notes[name] = info
            for integ in integrators_for(info):
                d, _ = convert(scene_path(args.scene_dir, name), args.width, args.height,
                               integrator=mitsuba_integrator(info, integ), texture_filter=args.texture_filter)
                cannot = cannot_render(info, integ)
                last = None
                for spp, seconds, img in ladder(mi, d, args.max_spp, args.time_limit):
                    rel, rmse, ratio, bad = compare(img, ref) if ref is not None else (float("nan"),) * 3 + (
                        int((~np.isfinite(img)).any(axis=2).sum()),)
                    w.writerow([name, "mitsuba-" + integ, variant, args.width, args.height, spp, f"{seconds:.6g}",
                                f"{rel:.6g}", f"{rmse:.6g}", f"{ratio:.6g}", bad, "yes" if ref is not None else "no",
                                cannot])
                    f.flush()
                    last = (spp, seconds, rel, ratio)
                check = unit_check(scene_path(args.scene_dir, name), img, ref)
                if check and integ == "path":
                    info["unitCheck"] = check
                    print(f"  {name}: unit check: Mitsuba centre {check['mitsubaCentre']:.5f}, analytic value "
                          f"{check['expectedRadiance']} at the spot" + (f", reference centre pixels "
                          f"{check['referenceCentre']:.5f}" if ref is not None else ""), flush=True)
                print(f"  {name} mitsuba-{integ}: {last[0]} spp in {last[1]:.3g} s, relMSE {last[2]:.3g}, "
                      f"mean ratio {last[3]:.4g}" + (f"  [cannot: {cannot}]" if cannot else ""), flush=True)
                write_exr(os.path.join(args.out, "images", f"{name}__mitsuba-{integ}.exr"), img)
    with open(os.path.join(args.out, "peer.json"), "w") as f:
        json.dump({"variant": variant, "mitsuba": mi.__version__, "width": args.width, "height": args.height,
                   "maxSpp": args.max_spp, "timeLimit": args.time_limit,
                   "libllvm": os.environ.get("DRJIT_LIBLLVM_PATH"),
                   "loadAverage": {"start": load_start, "end": os.getloadavg()[0]}, "scenes": notes}, f, indent=1)


def error_estimate(even, odd):
    """photonfarm's reference-free relMSE (shaders/render/error_estimate.comp) from two
    independent halves: variance of their mean, relative to it."""
    m = 0.5 * (even + odd)
    return float(np.mean((even - odd) ** 2 / (4.0 * (m * m + 0.01))))


def render_halves(mi, scene, spp, seed):
    """A long render in 1024-spp chunks alternating into two halves: (image, seconds,
    spp, noise estimate)."""
    chunk = min(spp, 1024)
    halves = [None, None]
    done = 0
    t0 = time.perf_counter()
    while done < spp:
        img = render_once(mi, scene, chunk, seed + done)
        k = (done // chunk) % 2
        halves[k] = img if halves[k] is None else halves[k] + img
        done += chunk
    seconds = time.perf_counter() - t0
    n = done // chunk
    img = (halves[0] + (halves[1] if halves[1] is not None else 0)) / n
    est = error_estimate(halves[0] / ((n + 1) // 2), halves[1] / (n // 2)) if halves[1] is not None else float("nan")
    return img, seconds, done, est


def diffuse_mask(mi, scene, width, height):
    """1 where the camera sees a non-specular surface (or nothing) over the whole pixel
    (its centre and four corners), 0 where it sees a mirror or glass: the pixels a
    particle tracer renders completely. One vectorised ray cast."""
    sensor = scene.sensors()[0]
    offsets = np.array([(0.5, 0.5), (0.01, 0.01), (0.99, 0.01), (0.01, 0.99), (0.99, 0.99)])
    ys, xs, k = np.meshgrid(np.arange(height), np.arange(width), np.arange(len(offsets)), indexing="ij")
    u = ((xs + offsets[k, 0]) / width).ravel()
    v = ((ys + offsets[k, 1]) / height).ravel()
    n = u.size
    ray, _ = sensor.sample_ray(mi.Float(np.zeros(n)), mi.Float(np.full(n, 0.5)), mi.Point2f(mi.Float(u), mi.Float(v)),
                               mi.Point2f(mi.Float(np.full(n, 0.5)), mi.Float(np.full(n, 0.5))))
    si = scene.ray_intersect(ray)
    delta = mi.has_flag(si.bsdf().flags(), mi.BSDFFlags.Delta) & si.is_valid()
    specular = np.array(delta, dtype=bool).reshape(height, width, len(offsets)).any(axis=2)
    return (~specular).astype(np.float64)


def write_references(args, variant):
    """Long path-traced renders with their noise estimates (<scene>.json beside each);
    where the path tracer cannot render an effect, also a particle-traced render
    (<scene>.ptracer.exr) and the mask of pixels it renders completely
    (<scene>.diffuse_mask.exr), so that compare_references.py can check those pixels."""
    import mitsuba as mi
    from gltf_to_mitsuba import convert
    os.makedirs(args.write_reference, exist_ok=True)
    for name in args.scenes:
        _, info = convert(scene_path(args.scene_dir, name), args.width, args.height)
        for integ in integrators_for(info):
            d, _ = convert(scene_path(args.scene_dir, name), args.width, args.height,
                           integrator=mitsuba_integrator(info, integ), texture_filter=args.texture_filter)
            scene = mi.load_dict(d)
            img, seconds, done, est = render_halves(mi, scene, args.spp, 7000)
            stem = name if integ == "path" else f"{name}.{integ}"
            path = os.path.join(args.write_reference, stem + ".exr")
            write_exr(path, img)
            cannot = cannot_render(info, integ)
            with open(os.path.join(args.write_reference, stem + ".json"), "w") as f:
                json.dump({"scene": name, "integrator": integ, "variant": variant, "mitsuba": mi.__version__,
                           "spp": done, "seconds": seconds, "errorEstimate": est, "cannot": cannot,
                           "warnings": info["warnings"], "width": args.width, "height": args.height,
                           "textureFilter": args.texture_filter or "from the file"}, f, indent=1)
            print(f"  {name}: mitsuba-{integ} {done} spp in {seconds:.3g} s, error estimate {est:.3g} -> {path}"
                  + (f"  [cannot: {cannot}]" if cannot else ""), flush=True)
            if integ == "ptracer":
                mask = diffuse_mask(mi, scene, args.width, args.height)
                write_exr(os.path.join(args.write_reference, name + ".diffuse_mask.exr"),
                          np.repeat(mask[:, :, None], 3, axis=2))


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--scenes", default=",".join(ALL_SCENES))
    p.add_argument("--scene-dir", default=os.path.join(ROOT, "scenes"))
    p.add_argument("--reference-dir", default=os.path.join(ROOT, "bench", "results", "references"))
    p.add_argument("--out", default=os.path.join(ROOT, "bench", "results"))
    p.add_argument("--width", type=int, default=96)
    p.add_argument("--height", type=int, default=72)
    p.add_argument("--max-spp", type=int, default=1024)
    p.add_argument("--time-limit", type=float, default=60.0, help="stop a ladder after this many seconds")
    p.add_argument("--variant", default="auto")
    p.add_argument("--write-reference", metavar="DIR", help="write long path-traced renders here instead")
    p.add_argument("--spp", type=int, default=16384, help="samples per pixel of --write-reference")
    p.add_argument("--texture-filter", choices=["nearest", "bilinear"],
                   help="override the glTF samplers' filter (diagnosis: photonfarm filters bilinearly)")
    args = p.parse_args()
    args.scenes = [s for s in args.scenes.split(",") if s]
    variant = choose_variant(args.variant)
    import mitsuba as mi
    mi.set_variant(variant)
    print(f"render_mitsuba: Mitsuba {mi.__version__}, variant {variant}"
          + (f" (DRJIT_LIBLLVM_PATH={os.environ['DRJIT_LIBLLVM_PATH']})" if variant.startswith("llvm") else ""),
          flush=True)
    if args.write_reference:
        write_references(args, variant)
    else:
        run_ladders(args, variant)


if __name__ == "__main__":
    main()
