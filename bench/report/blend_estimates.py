"""What a fixed blend of two renders of the same scene would score: relMSE and the 4x4-
and 16x16-block errors of w A + (1 - w) B against a reference, for w from 1 to 0 (the
reference's NaN pixels masked, blocks with a masked pixel left out). With A the default
render (the global map read at the eye's first hit) and B `--final-gather 1` (one
gather ray reads the map at the next hit), it bounds what weighting the two estimators
against each other can buy (bench/README.md, "Stratified photons"). Needs numpy and
OpenImageIO's Python module (Debian: python3-numpy, python3-openimageio).

  /usr/bin/python3 bench/report/blend_estimates.py REF.exr A.exr B.exr
"""

import sys

import numpy as np
import OpenImageIO as oiio


def read(path):
    image = oiio.ImageInput.open(path)
    if image is None:
        raise SystemExit(f"cannot read {path}: {oiio.geterror()}")
    pixels = np.asarray(image.read_image("float"))[..., :3]
    image.close()
    return pixels


def block_means(x, b):
    h, w = x.shape[0] // b * b, x.shape[1] // b * b
    return x[:h, :w].reshape(h // b, b, w // b, b, -1).mean(axis=(1, 3))


def rel_mse(image, ref, block=1):
    masked = ~np.isfinite(ref).all(-1)
    a = np.where(masked[..., None], 0.0, image)
    r = np.where(masked[..., None], 0.0, ref)
    keep = block_means((~masked)[..., None].astype(float), block)[..., 0] > 0.999
    ab, rb = block_means(a, block)[keep], block_means(r, block)[keep]
    return float(np.mean((ab - rb) ** 2 / (rb * rb + 0.01)))


def main():
    if len(sys.argv) != 4:
        raise SystemExit(__doc__)
    ref, a, b = (read(p) for p in sys.argv[1:])
    print("| w (share of A) | relMSE | 4x4 blocks | 16x16 blocks |")
    print("| --- | --- | --- | --- |")
    for w in (1.0, 0.9, 0.8, 0.7, 0.5, 0.0):
        x = w * a + (1 - w) * b
        print(f"| {w:.1f} | {rel_mse(x, ref):.2e} | {rel_mse(x, ref, 4):.2e} | {rel_mse(x, ref, 16):.2e} |")


if __name__ == "__main__":
    main()
