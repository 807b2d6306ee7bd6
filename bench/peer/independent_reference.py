"""An independent reference for a scene with caustics, made by Mitsuba 3, not photonfarm.

- `--integrator ptracer` (point-lit caustics): Mitsuba's particle tracer (light paths
  connected to the camera, which renders caustics from point lights that a path tracer
  cannot), with the pixels it cannot render completely — those whose first hit, at the
  pixel's centre or a corner, is a mirror or glass — set to NaN. Every metric of
  photonfarm_bench and render_mitsuba.py skips NaN pixels: that is the mask.
- `--integrator path` (area-lit scenes): Mitsuba's unidirectional path tracer with
  unbounded depth, which renders every pixel of a scene lit by area lights, caustics
  included (slowly: they are the noisy part); no mask.

Writes OUT.exr and OUT.json (method, samples, time, noise estimate, mask).

  build-bench/peer-venv/bin/python bench/peer/independent_reference.py \
      --scene caustic_ring --width 256 --height 256 --spp 32768 --out bench/references/256/caustic_ring
  build-bench/peer-venv/bin/python bench/peer/independent_reference.py --integrator path \
      --scene glass_mirror_box --width 96 --height 72 --spp 65536 --out bench/references/glass_mirror_box

Noise estimate: photonfarm's reference-free relMSE from two independent halves
(render_mitsuba.error_estimate), over the unmasked pixels: the floor below which an
error measured against this reference means nothing.
"""

import argparse
import json
import os
import sys
import time

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)

import render_mitsuba as rm  # noqa: E402


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--scene", default="caustic_ring")
    p.add_argument("--scene-dir", default=os.path.join(rm.ROOT, "scenes"))
    p.add_argument("--width", type=int, default=256)
    p.add_argument("--height", type=int, default=256)
    p.add_argument("--spp", type=int, default=32768)
    p.add_argument("--variant", default="auto")
    p.add_argument("--integrator", choices=["ptracer", "path"], default="ptracer")
    p.add_argument("--out", required=True, help="output path without extension")
    args = p.parse_args()
    variant = rm.choose_variant(args.variant)
    import mitsuba as mi
    mi.set_variant(variant)
    from gltf_to_mitsuba import convert
    path = rm.scene_path(args.scene_dir, args.scene)
    d, info = convert(path, args.width, args.height, integrator={"type": args.integrator, "max_depth": -1})
    if args.integrator == "path" and info["delta_lights_only"] and info["has_specular"]:
        sys.exit(f"independent_reference: {args.scene} is lit by point lights only and has mirrors or glass: "
                 "a path tracer cannot render its caustics; use --integrator ptracer")
    scene = mi.load_dict(d)
    if args.integrator == "ptracer":
        mask = rm.diffuse_mask(mi, scene, args.width, args.height) > 0.5
    else:
        mask = np.ones((args.height, args.width), dtype=bool)
    # Chunks alternate into two halves (as render_mitsuba.render_halves), so that the
    # noise estimate covers exactly the pixels that count.
    chunk = min(args.spp, 1024)
    halves = [np.zeros((args.height, args.width, 3)), np.zeros((args.height, args.width, 3))]
    counts = [0, 0]
    done = 0
    t0 = time.perf_counter()
    while done < args.spp:
        k = (done // chunk) % 2
        halves[k] += rm.render_once(mi, scene, chunk, 9000 + done)
        counts[k] += 1
        done += chunk
    seconds = time.perf_counter() - t0
    img = (halves[0] + halves[1]) / (counts[0] + counts[1])
    noise = float("nan")
    if counts[1]:
        even, odd = halves[0] / counts[0], halves[1] / counts[1]
        noise = rm.error_estimate(even[mask], odd[mask])
    masked = img.copy()
    masked[~mask] = np.nan
    os.makedirs(os.path.dirname(os.path.abspath(args.out)), exist_ok=True)
    rm.write_exr(args.out + ".exr", masked)
    about = {
        "independent": True,
        "scene": args.scene,
        "method": (f"Mitsuba {mi.__version__} ptracer ({variant}), {done} spp, box filter; NaN where the first hit "
                   "of the pixel's centre or a corner is a mirror or glass (the particle tracer cannot render "
                   "diffuse surfaces seen through them)") if args.integrator == "ptracer" else
                  (f"Mitsuba {mi.__version__} path ({variant}), unbounded depth, {done} spp, box filter; every "
                   "pixel"),
        "renderer": "mitsuba-" + args.integrator,
        "variant": variant,
        "spp": done,
        "seconds": seconds,
        "width": args.width,
        "height": args.height,
        "maskedPixels": int((~mask).sum()),
        "maskFraction": float(mask.mean()),
    }
    about["noiseEstimate"] = noise
    with open(args.out + ".json", "w") as f:
        json.dump(about, f, indent=1)
    print(f"independent_reference: {args.scene} {args.width}x{args.height}: {done} spp in {seconds:.3g} s, "
          f"{100 * mask.mean():.1f}% of pixels kept, noise estimate {about['noiseEstimate']:.3g} -> {args.out}.exr",
          flush=True)


if __name__ == "__main__":
    main()
