"""Mitsuba 3's rough glass sphere in a glowing box: a unit sphere of glass (ior 1.5,
GGX `roughdielectric`, alpha = roughness^2) at the centre of a closed box of half-size
3 whose inner walls emit radiance 1 and reflect nothing, seen from (0, 0, 2.5) with a
0.6 rad vertical field of view, 16 x 16 pixels, box filter. Lossless glass would show 1
everywhere; what a single-scattering microfacet model loses shows as the shortfall.
tests/gpu/render/material_render_test.cpp (`RoughGlassRender`) holds these means.
Mitsuba's sphere is its analytic one, photonfarm's test a 48 x 24 faceted mesh.

    build/peer-venv/bin/python bench/peer/rough_glass_furnace.py
"""
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import render_mitsuba as rm  # noqa: E402


def main():
    variant = rm.choose_variant("auto")
    import mitsuba as mi
    import numpy as np
    mi.set_variant(variant)
    T = mi.ScalarTransform4f
    print(f"Mitsuba {mi.__version__} {variant}, 4096 spp")
    for roughness in (0.0, 0.2, 0.4):
        alpha = roughness * roughness
        glass = ({"type": "dielectric", "int_ior": 1.5} if roughness == 0 else
                 {"type": "roughdielectric", "distribution": "ggx", "alpha": alpha, "int_ior": 1.5})
        scene = {
            "type": "scene", "integrator": {"type": "path", "max_depth": -1},
            "box": {"type": "cube", "flip_normals": True, "to_world": T().scale(3),
                    "bsdf": {"type": "diffuse", "reflectance": {"type": "rgb", "value": 0.0}},
                    "emitter": {"type": "area", "radiance": {"type": "rgb", "value": 1.0}}},
            "ball": {"type": "sphere", "radius": 1.0, "bsdf": glass},
            "sensor": {"type": "perspective", "fov": float(np.degrees(0.6)), "fov_axis": "y",
                       "to_world": T().look_at(origin=[0, 0, 2.5], target=[0, 0, 0], up=[0, 1, 0]),
                       "film": {"type": "hdrfilm", "width": 16, "height": 16, "rfilter": {"type": "box"}},
                       "sampler": {"type": "independent", "sample_count": 4096}},
        }
        img = np.array(mi.render(mi.load_dict(scene)))
        print(f"roughness {roughness}: mean {img.mean():.5f}")


if __name__ == "__main__":
    main()
