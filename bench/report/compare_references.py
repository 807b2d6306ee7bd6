"""Writes bench/references/README.md (to stdout): how the references were made and how
the photonfarm and Mitsuba references compare, scene by scene. Called by
bench/make-references; reads EXR through mitsuba's Bitmap (the peer's Python).

"Beyond noise" means: relMSE(photonfarm ref, Mitsuba ref) above 3x the sum of the two
references' own noise estimates (both measured as photonfarm does it, from two
independent halves), or a mean ratio more than 1% from 1. Comparison images (the
two references and their relative difference) go to compare/<scene>.png.
"""

import argparse
import json
import os
import platform
import subprocess
import sys

import numpy as np


def read_exr(path):
    """RGB as float64, through mitsuba's Bitmap where the peer's Python has it, else
    OpenImageIO's Python module (Debian: python3-openimageio)."""
    try:
        import mitsuba as mi
    except ImportError:
        import OpenImageIO as oiio
        image = oiio.ImageInput.open(path)
        if image is None:
            raise SystemExit(f"cannot read {path}: {oiio.geterror()}")
        pixels = np.asarray(image.read_image("float"), dtype=np.float64)[..., :3]
        image.close()
        return pixels
    if not mi.variant():
        mi.set_variant("scalar_rgb")
    return np.array(mi.Bitmap(path).convert(mi.Bitmap.PixelFormat.RGB, mi.Struct.Type.Float32, False),
                    dtype=np.float64)


def load_json(path):
    return json.load(open(path)) if os.path.exists(path) else None


def compare(a, ref):
    """relMSE, mean ratio and per-channel mean ratios (images or masked pixel arrays),
    over the pixels both have (an independent reference is NaN where it is masked)."""
    keep = np.isfinite(a).all(axis=-1) & np.isfinite(ref).all(axis=-1)
    a, ref = a[keep], ref[keep]
    d = a - ref
    rel = float(np.mean(d * d / (ref * ref + 0.01)))
    ratio = float(a.sum() / ref.sum())
    channels = [float(a[..., c].sum() / ref[..., c].sum()) for c in range(3)]
    return rel, ratio, channels


def machine():
    cpu = ""
    try:
        for line in open("/proc/cpuinfo"):
            if line.startswith("model name"):
                cpu = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    osname = ""
    try:
        osname = [l.split("=", 1)[1].strip().strip('"') for l in open("/etc/os-release")
                  if l.startswith("PRETTY_NAME")][0]
    except (OSError, IndexError):
        pass
    return f"{osname}, {os.cpu_count()} cores ({cpu}), kernel {platform.release()}"


def picture(path, images, titles):
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        return False
    fig, axes = plt.subplots(1, len(images), figsize=(3.2 * len(images), 2.8))
    for ax, img, title in zip(axes, images, titles):
        if img.ndim == 3:
            ax.imshow(np.clip(img / max(np.percentile(img, 99), 1e-6), 0, 1) ** (1 / 2.2))
        else:
            im = ax.imshow(img, cmap="coolwarm", vmin=-0.5, vmax=0.5)
            fig.colorbar(im, ax=ax, fraction=0.04)
        ax.set_title(title, fontsize=8)
        ax.axis("off")
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)
    return True


def main():
    p = argparse.ArgumentParser()
    p.add_argument("--dir", required=True, help="bench/references: the references and their sidecars")
    p.add_argument("--pf-dir", help="photonfarm's long renders (default: --dir, the layout before issue 11)")
    p.add_argument("--analytic", required=True)
    p.add_argument("--scenes", required=True)
    p.add_argument("--command", default="bench/make-references")
    p.add_argument("--started", default="")
    p.add_argument("--settings", default="")
    p.add_argument("--commit", default="unknown")
    a = p.parse_args()
    scenes = [s for s in a.scenes.split(",") if s]
    os.makedirs(os.path.join(a.dir, "compare"), exist_ok=True)
    pf_dir = a.pf_dir or a.dir
    out = ["# photonfarm against the references", "",
           f"Made by `{a.command.strip()}` (started {a.started}); regenerate with the same command.",
           f"Settings: {a.settings}. photonfarm commit: {a.commit}.", f"Machine: {machine()}.", "",
           "- `furnace`, `point_over_plane`: analytic, computed by `photonfarm_bench` itself "
           "(bench/references.cpp); compared with Mitsuba path renders (`mitsuba/`).",
           "- every other scene: its independent reference (`<scene>.exr`, a Mitsuba render; "
           "bench/references/README.md) against a long progressive photonfarm render "
           f"(`{os.path.relpath(pf_dir, a.dir)}/<scene>.exr`, PPPM estimator, counting builder, a seed the "
           "benchmark never uses; gitignored).", "",
           "Noise estimates are photonfarm's reference-free relMSE (two independent halves). "
           "\"Beyond noise\": relMSE between the two above 3x the sum of their noise estimates, or a mean ratio "
           "more than 1% from 1.", "",
           "| scene | photonfarm (long PPPM render, or analytic) | independent reference (Mitsuba) | relMSE between | "
           "noise (both) | mean ratio photonfarm/reference (r, g, b) | verdict |",
           "|---|---|---|---|---|---|---|"]
    for s in scenes:
        analytic = os.path.join(a.analytic, s + ".exr")
        pf_file = os.path.join(pf_dir, s + ".exr")
        pj = load_json(os.path.join(pf_dir, s + ".json"))
        # The scene's independent reference where it has one, else the Mitsuba path render.
        ij = load_json(os.path.join(a.dir, s + ".json"))
        if ij and ij.get("independent") and os.path.exists(os.path.join(a.dir, s + ".exr")):
            mi_file, mj = os.path.join(a.dir, s + ".exr"), dict(ij)
            mj.setdefault("errorEstimate", ij.get("noiseEstimate", float("nan")))
        else:
            mi_file = os.path.join(a.dir, "mitsuba", s + ".exr")
            mj = load_json(os.path.join(a.dir, "mitsuba", s + ".json"))
        if s in ("furnace", "point_over_plane") and os.path.exists(analytic):
            pf_img, pf_desc, pf_noise = read_exr(analytic), "analytic", 0.0
        elif os.path.exists(pf_file):
            pf_img = read_exr(pf_file)
            pf_noise = pj.get("errorEstimate") if pj else None
            pf_desc = (f"{pj['passes']} passes × {pj['settings']['photons']} photons, {pj['seconds']['render']:.0f} s, "
                       f"noise {pf_noise:.2g}" if pj else "photonfarm")
        else:
            out.append(f"| {s} | missing | | | | | |")
            continue
        if not os.path.exists(mi_file):
            out.append(f"| {s} | {pf_desc} | not rendered | | | | |")
            continue
        mi_img = read_exr(mi_file)
        mi_noise = mj.get("errorEstimate", float("nan")) if mj else float("nan")
        mi_desc = (f"{mj.get('renderer', 'mitsuba-path').replace('mitsuba-', '')} {mj['spp']} spp, "
                   f"{mj['seconds']:.0f} s, noise {mi_noise:.2g}" if mj else "Mitsuba")
        rel, ratio, ch = compare(pf_img, mi_img)
        noise = (pf_noise or 0.0) + (mi_noise if mi_noise == mi_noise else 0.0)
        beyond = rel > 3 * noise or abs(ratio - 1) > 0.01
        verdict = "DISAGREE beyond noise" if beyond else "agree within noise"
        if mj and mj.get("cannot"):
            verdict += f" (Mitsuba path cannot render {mj['cannot']})"
        out.append(f"| {s} | {pf_desc} | {mi_desc} | {rel:.3g} | {noise:.2g} | {ratio:.4f} "
                   f"({ch[0]:.3f}, {ch[1]:.3f}, {ch[2]:.3f}) | {verdict} |")
        pt_file = os.path.join(a.dir, "mitsuba", s + ".ptracer.exr")
        mask_file = os.path.join(a.dir, "mitsuba", s + ".diffuse_mask.exr")
        if os.path.exists(pt_file) and os.path.exists(mask_file):
            # The particle tracer renders every pixel that sees a diffuse surface
            # directly, caustics from point lights included: an independent check there.
            pt = read_exr(pt_file)
            mask = read_exr(mask_file)[..., 0] > 0.5
            pj2 = load_json(os.path.join(a.dir, "mitsuba", s + ".ptracer.json")) or {}
            rel_m, ratio_m, ch_m = compare(pf_img[mask], pt[mask])
            noise_m = (pf_noise or 0.0) + pj2.get("errorEstimate", 0.0)
            beyond_m = rel_m > 3 * noise_m or abs(ratio_m - 1) > 0.01
            per_pixel = np.mean((pf_img - pt) ** 2 / (pt * pt + 0.01), axis=2)[mask]
            worst = np.sort(per_pixel)[::-1][: max(1, per_pixel.size // 20)].sum() / max(per_pixel.sum(), 1e-30)
            out.append(f"| {s}, the {100 * mask.mean():.0f}% of pixels that see a diffuse surface directly | "
                       f"{pf_desc} | ptracer {pj2.get('spp', '?')} spp, {pj2.get('seconds', 0):.0f} s, noise "
                       f"{pj2.get('errorEstimate', float('nan')):.2g} | {rel_m:.3g} | {noise_m:.2g} | {ratio_m:.4f} "
                       f"({ch_m[0]:.3f}, {ch_m[1]:.3f}, {ch_m[2]:.3f}) | "
                       f"{'DISAGREE beyond noise' if beyond_m else 'agree within noise'}; "
                       f"{100 * worst:.0f}% of the relMSE in the worst 5% of these pixels |")
        diff = np.mean((pf_img - mi_img) / (np.abs(mi_img) + 0.1), axis=2)
        picture(os.path.join(a.dir, "compare", s + ".png"), [pf_img, mi_img, diff],
                [f"{s}: photonfarm (long PPPM)" if pf_desc != "analytic" else f"{s}: analytic", "reference",
                 "(pf - Mitsuba) / (Mitsuba + 0.1)"])
    out += ["", "Pictures: `compare/<scene>.png` (photonfarm, reference, relative difference). "
            "What the disagreements mean is discussed in bench/README.md."]
    print("\n".join(out))


if __name__ == "__main__":
    main()
