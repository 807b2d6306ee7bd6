#!/usr/bin/env python3
"""Side-by-side crop of renders against a reference, with signed error maps.

  error_crop.py OUT.png REFERENCE.exr RENDER.exr [RENDER.exr ...] [--box X0 Y0 X1 Y1] [--zoom N]

Writes, left to right: each render, the reference (clamped to [0, 1], gamma 2.2), then
each render's signed error (render - reference) / (reference + 0.1), averaged over the
channels: red where the render is brighter, blue where darker, full at |0.3|.
Reads and writes images through Mitsuba's Bitmap (the bench's peer venv).
"""
import argparse

import mitsuba as mi
import numpy as np


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("out")
    ap.add_argument("reference")
    ap.add_argument("renders", nargs="+")
    ap.add_argument("--box", type=int, nargs=4, metavar=("X0", "Y0", "X1", "Y1"))
    ap.add_argument("--zoom", type=int, default=3)
    a = ap.parse_args()
    mi.set_variant("scalar_rgb")
    read = lambda p: np.array(mi.Bitmap(p))[..., :3].astype(np.float32)
    ref = read(a.reference)
    renders = [read(p) for p in a.renders]
    x0, y0, x1, y1 = a.box or (0, 0, ref.shape[1], ref.shape[0])
    crop = lambda im: im[y0:y1, x0:x1]
    tone = lambda im: np.clip(im, 0, 1) ** (1 / 2.2)

    def error(im):
        s = ((im - ref) / (ref + 0.1)).mean(axis=2)
        v = np.clip(np.abs(s) / 0.3, 0, 1)
        e = np.zeros(s.shape + (3,), np.float32)
        e[..., 0] = np.where(s > 0, v, 0)
        e[..., 2] = np.where(s < 0, v, 0)
        return e

    row = np.concatenate([crop(tone(r)) for r in renders] + [crop(tone(ref))] + [crop(error(r)) for r in renders],
                         axis=1)
    row = np.repeat(np.repeat(row, a.zoom, 0), a.zoom, 1)
    mi.Bitmap(np.ascontiguousarray(row)).convert(mi.Bitmap.PixelFormat.RGB, mi.Struct.Type.UInt8,
                                                 srgb_gamma=False).write(a.out)


if __name__ == "__main__":
    main()
