"""Moments of Mitsuba 3's `roughdielectric` (GGX, visible-normal sampling): for each
case (eta, cos of the outgoing direction, alpha), the share of the weight each way
(T refracted, R reflected) and the weight-averaged x and z of the sampled direction
each way. tests/gpu/render/rough_dielectric_test.cpp holds these numbers as an
independent reference for shaders/lib/rough_dielectric.glsl (the test's
`kMitsubaMoments`). Mitsuba's refraction weight carries radiance's 1/eta^2, which is
taken out here (photonfarm's sampler returns the flux weight, the factor cancelling
along a path that enters and leaves).

    build/peer-venv/bin/python bench/peer/rough_dielectric_moments.py
"""
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import render_mitsuba as rm  # noqa: E402

CASES = [(eta, c, a) for eta in (1 / 1.5, 1.5) for c in (1.0, 0.7, 0.5) for a in (0.04, 0.16)]


def main():
    variant = rm.choose_variant("auto")
    import drjit as dr
    import mitsuba as mi
    import numpy as np
    mi.set_variant(variant)
    n = 1 << 22
    print(f"// Mitsuba {mi.__version__} {variant}, {n} samples a case")
    for eta, c, alpha in CASES:
        # eta = n on wo's side / n on the other: entering 1/1.5 (ext 1, int 1.5).
        ext, intr = (1.0, 1.5) if eta < 1 else (1.5, 1.0)
        bsdf = mi.load_dict({"type": "roughdielectric", "distribution": "ggx", "alpha": alpha,
                             "int_ior": intr, "ext_ior": ext})
        si = dr.zeros(mi.SurfaceInteraction3f, n)
        si.wi = mi.Vector3f(float(np.sqrt(max(0.0, 1 - c * c))), 0.0, c)
        si.sh_frame = mi.Frame3f(mi.Vector3f(0, 0, 1))
        sampler = mi.load_dict({"type": "independent"})
        sampler.seed(5, n)
        bs, w = bsdf.sample(mi.BSDFContext(), si, sampler.next_1d(), sampler.next_2d())
        w = np.array(w.x, dtype=np.float64)
        wo = np.array(bs.wo, dtype=np.float64)
        down = wo[2] < 0
        wt = np.where(down, w * (intr / ext) ** 2, 0.0)
        wr = np.where(down, 0.0, w)
        out = [eta, c, alpha, wt.mean(), wr.mean()]
        for ww in (wt, wr):
            s = ww.sum()
            out += [(ww * wo[0]).sum() / s if s > 0 else 0.0, (ww * wo[2]).sum() / s if s > 0 else 0.0]
        print("    {" + ", ".join(f"{v:.5f}f" for v in out) + "},")


if __name__ == "__main__":
    main()
