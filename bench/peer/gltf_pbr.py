"""glTF 2.0's metallic-roughness BRDF (the specification's Appendix B, with
KHR_materials_ior and KHR_materials_specular) as a Mitsuba 3 BSDF (`gltf_pbr`), so
that the independent reference solves photonfarm's problem (docs/materials.md):

  f = mix(dielectric, metal, metallic)
  metal      = GGX * (baseColor + (1 - baseColor)(1 - |VdotH|)^5)
  dielectric = (1 - specular max(Fr)) baseColor / pi + specular Fr GGX
  GGX        = D(h) G2(wi, wo) / (4 |cos wi| |cos wo|),  G2 height-correlated Smith

D is Mitsuba's own (mi.MicrofacetDistribution, GGX, alpha = roughness^2);
G2 = 1 / (1 + Lambda_i + Lambda_o) with Smith's Lambda written out. Sampling is
Mitsuba's visible-normal sampling mixed with a cosine lobe. Mitsuba's `roughconductor`
(F = specular_reflectance, separable G) and `principled` (Disney diffuse) are each a
neighbour of this model, not it; gltf_to_mitsuba.convert(native=True) uses them.
One-sided (front, cos > 0); the converter wraps it in `twosided`. Call register()
once a variant is set; gltf_to_mitsuba.convert() does.
"""

import drjit as dr
import mitsuba as mi

_registered = set()


def _plugin_class():
    class GltfPbr(mi.BSDF):
        def __init__(self, props):
            mi.BSDF.__init__(self, props)
            self.base = mi.Color3f(float(props.get("base_r", 0.8)), float(props.get("base_g", 0.8)),
                                   float(props.get("base_b", 0.8)))
            self.metallic = float(props.get("metallic", 0.0))
            self.alpha = max(1e-4, float(props.get("alpha", 0.25)))
            self.f0 = mi.Color3f(float(props.get("f0_r", 0.04)), float(props.get("f0_g", 0.04)),
                                 float(props.get("f0_b", 0.04)))
            self.specular = float(props.get("specular", 1.0))
            self.ps = 1.0 if self.metallic >= 1.0 else (0.5 + 0.5 * self.metallic)
            self.m_components = [mi.BSDFFlags.GlossyReflection | mi.BSDFFlags.FrontSide,
                                 mi.BSDFFlags.DiffuseReflection | mi.BSDFFlags.FrontSide]
            self.m_flags = self.m_components[0] | self.m_components[1]

        def _distribution(self):
            return mi.MicrofacetDistribution(mi.MicrofacetType.GGX, self.alpha, True)

        def _lambda(self, w):
            # Smith's Lambda for GGX (Heitz 2014, eq. 72), the G1 = 1 / (1 + Lambda) that
            # mi.MicrofacetDistribution.smith_g1 evaluates, written out so a direction at
            # the horizon gives a large Lambda instead of a division by zero.
            cos2 = dr.maximum(mi.Frame3f.cos_theta_2(w), 1e-12)
            tan2 = dr.maximum(1.0 - cos2, 0.0) / cos2
            return 0.5 * (dr.sqrt(1.0 + self.alpha * self.alpha * tan2) - 1.0)

        def _value(self, wi, wo):
            d = self._distribution()
            h = dr.normalize(wi + wo)
            cos_i, cos_o = mi.Frame3f.cos_theta(wi), mi.Frame3f.cos_theta(wo)
            g2 = 1.0 / (1.0 + self._lambda(wi) + self._lambda(wo))
            ggx = d.eval(h) * g2 / (4.0 * cos_i * cos_o)
            w = 1.0 - dr.clip(dr.dot(wi, h), 0.0, 1.0)
            w5 = w * w * w * w * w
            metal = ggx * (self.base + (1.0 - self.base) * w5)
            fr = self.f0 + (1.0 - self.f0) * w5
            fr_max = dr.maximum(fr.x, dr.maximum(fr.y, fr.z))
            dielectric = (1.0 - self.specular * fr_max) * self.base * dr.inv_pi + self.specular * fr * ggx
            value = dielectric * (1.0 - self.metallic) + metal * self.metallic
            return dr.select((cos_i > 0) & (cos_o > 0), value, 0.0)

        def _pdf(self, wi, wo):
            d = self._distribution()
            h = dr.normalize(wi + wo)
            cos_i, cos_o = mi.Frame3f.cos_theta(wi), mi.Frame3f.cos_theta(wo)
            spec = d.pdf(wi, h) / (4.0 * dr.abs(dr.dot(wi, h)))
            diffuse = mi.warp.square_to_cosine_hemisphere_pdf(wo)
            pdf = self.ps * spec + (1.0 - self.ps) * diffuse
            return dr.select((cos_i > 0) & (cos_o > 0), pdf, 0.0)

        def sample(self, ctx, si, sample1, sample2, active=True):
            wi = si.wi
            d = self._distribution()
            m, _ = d.sample(wi, sample2)
            specular = sample1 < self.ps
            wo = dr.select(specular, mi.reflect(wi, m), mi.warp.square_to_cosine_hemisphere(sample2))
            bs = mi.BSDFSample3f()
            bs.wo = wo
            bs.pdf = self._pdf(wi, wo)
            bs.eta = mi.Float(1.0)
            bs.sampled_component = dr.select(specular, mi.UInt32(0), mi.UInt32(1))
            bs.sampled_type = dr.select(specular, mi.UInt32(+mi.BSDFFlags.GlossyReflection),
                                        mi.UInt32(+mi.BSDFFlags.DiffuseReflection))
            value = self._value(wi, wo) * mi.Frame3f.cos_theta(wo) / dr.maximum(bs.pdf, 1e-20)
            ok = active & (bs.pdf > 0) & (mi.Frame3f.cos_theta(wi) > 0)
            return bs, dr.select(ok, value, 0.0)

        def eval(self, ctx, si, wo, active=True):
            return self._value(si.wi, wo) * dr.maximum(mi.Frame3f.cos_theta(wo), 0.0)

        def pdf(self, ctx, si, wo, active=True):
            return self._pdf(si.wi, wo)

        def eval_pdf(self, ctx, si, wo, active=True):
            return self.eval(ctx, si, wo, active), self.pdf(ctx, si, wo, active)

        def to_string(self):
            return f"GltfPbr[metallic={self.metallic}, alpha={self.alpha}]"

    return GltfPbr


def register():
    """Registers `gltf_pbr` for the current variant (once per variant)."""
    variant = mi.variant()
    if variant in _registered:
        return
    cls = _plugin_class()
    mi.register_bsdf("gltf_pbr", lambda props: cls(props))
    _registered.add(variant)
