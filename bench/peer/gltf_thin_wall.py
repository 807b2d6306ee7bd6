"""glTF's thin-walled transmission as a Mitsuba 3 BSDF (`gltf_thin_wall`), so that an
independent reference of a thin pane solves photonfarm's problem, not a neighbour's.

glTF (KHR_materials_transmission without KHR_materials_volume) makes a thin wall one
interface: Fresnel reflectance R once, reflection untinted, transmission (1 - R) tinted
by the base colour and not bent (shaders/lib/specular.glsl). Mitsuba's own
`thindielectric` is a physical slab instead, summing its internal reflections,
R' = 2R / (1 + R): 7.7% reflected at normal incidence instead of 4%, which made
photonfarm 3.6% brighter behind the pane than any Mitsuba render (bench/README.md).

Two delta lobes, chosen by R as photonfarm chooses them: component 0 reflection (weight
1), component 1 straight transmission (weight = tint). Call register() once a variant
is set; gltf_to_mitsuba.convert() does.
"""

import drjit as dr
import mitsuba as mi

_registered = set()


def _plugin_class():
    """The BSDF class of the current variant (mi.BSDF differs per variant)."""

    class GltfThinWall(mi.BSDF):
        def __init__(self, props):
            mi.BSDF.__init__(self, props)
            self.eta = float(props.get("eta", 1.5))
            self.tint = mi.Color3f(float(props.get("tint_r", 1.0)), float(props.get("tint_g", 1.0)),
                                   float(props.get("tint_b", 1.0)))
            sides = mi.BSDFFlags.FrontSide | mi.BSDFFlags.BackSide
            reflection = mi.BSDFFlags.DeltaReflection | sides
            transmission = mi.BSDFFlags.DeltaTransmission | sides
            self.m_components = [reflection, transmission]
            self.m_flags = reflection | transmission

        def sample(self, ctx, si, sample1, sample2, active=True):
            cos_i = dr.abs(mi.Frame3f.cos_theta(si.wi))
            r = mi.fresnel(cos_i, mi.Float(self.eta))[0]  # entering glass from either side
            has_r = ctx.is_enabled(mi.BSDFFlags.DeltaReflection, 0)
            has_t = ctx.is_enabled(mi.BSDFFlags.DeltaTransmission, 1)
            bs = mi.BSDFSample3f()
            if has_r and has_t:
                reflect = sample1 <= r
                bs.pdf = dr.select(reflect, r, 1.0 - r)
                value = dr.select(reflect, mi.Color3f(1.0), self.tint)
            elif has_r or has_t:
                reflect = mi.Bool(has_r)
                bs.pdf = mi.Float(1.0)
                value = mi.Color3f(r) if has_r else self.tint * (1.0 - r)
            else:
                return bs, mi.Color3f(0.0)
            bs.wo = dr.select(reflect, mi.reflect(si.wi), -si.wi)
            bs.eta = mi.Float(1.0)
            bs.sampled_component = dr.select(reflect, mi.UInt32(0), mi.UInt32(1))
            bs.sampled_type = dr.select(reflect, mi.UInt32(+mi.BSDFFlags.DeltaReflection),
                                        mi.UInt32(+mi.BSDFFlags.DeltaTransmission))
            return bs, dr.select(active & (bs.pdf > 0), value, mi.Color3f(0.0))

        # Delta lobes: nothing to evaluate or to hit by chance.
        def eval(self, ctx, si, wo, active=True):
            return mi.Color3f(0.0)

        def pdf(self, ctx, si, wo, active=True):
            return mi.Float(0.0)

        def eval_pdf(self, ctx, si, wo, active=True):
            return mi.Color3f(0.0), mi.Float(0.0)

        def to_string(self):
            return f"GltfThinWall[eta={self.eta}]"

    return GltfThinWall


def register():
    """Registers `gltf_thin_wall` for the current variant (once per variant)."""
    variant = mi.variant()
    if variant in _registered:
        return
    cls = _plugin_class()
    mi.register_bsdf("gltf_thin_wall", lambda props: cls(props))
    _registered.add(variant)
