"""The project's glTF scenes as Mitsuba 3 scene dictionaries, modelled as photonfarm
models them (DESIGN.md, "Scene"; scene/gltf_materials.cpp), so that the two
renderers solve the same light-transport problem:

  geometry    every mesh primitive (triangles) flattened to world space through the
              node hierarchy (matrix or TRS); winding flipped under a mirroring
              transform, as glTF specifies; smooth normals where the file has them
  diffuse     Lambertian, baseColorFactor (x the sRGB-decoded baseColorTexture with
              the glTF sampler's filter and wrap), lit from both sides like
              photonfarm's shading (Mitsuba's `twosided`)
  mirror      metallic below roughness 0.1 (SMOOTH_ROUGHNESS): perfect mirror of
              reflectance baseColor (`conductor` with material "none", two-sided)
  rough       roughness >= 0.1 with metal or a dielectric specular layer: glTF's BRDF
              (`gltf_pbr`, bench/peer/gltf_pbr.py: Mitsuba's GGX with the spec's
              Fresnel and layering); native=True (`--native`) uses Mitsuba's
              `roughconductor` / `principled` instead, neighbours of that model
  glass       KHR_materials_transmission: dielectric of KHR_materials_ior (GGX
              `roughdielectric` when solid and roughness >= 0.1);
              with KHR_materials_volume thickness > 0 a refracting solid
              (`dielectric`), else glTF's thin wall (`thindielectric`, see below)
  mixtures    metal with probability metallic (continuous), else glass with
              probability transmission, else diffuse: nested `blendbsdf`, exactly
              photonfarm's mix; rough: glass with (1 - metallic) transmission, else the
              opaque glTF BRDF
  emission    emissiveFactor x KHR_materials_emissive_strength is radiance in
              W/(m^2 sr): an `area` emitter, on the front (winding) side
  lights      KHR_lights_punctual candela (point, spot) and lux (directional) divided
              by 683 lm/W: `point` intensity in W/sr, `spot`, `directional` irradiance
  camera      the first perspective camera in node order, same vertical fov; the
              image aspect comes from the film, as in photonfarm; box pixel filter
              (photonfarm jitters one ray uniformly over each pixel)

Thin glass is glTF's thin wall, one Fresnel interface with no bending, as photonfarm
models it: a BSDF of our own (bench/peer/gltf_thin_wall.py, registered by convert()),
since Mitsuba's thindielectric sums a slab's internal reflections, R' = R + T^2 R /
(1 - R^2): 7.7% instead of 4% at normal incidence (it was the converter's model until
issue 11, and the reason the two renderers disagreed on thin_glass).

Known differences of model, reported by `convert()` in its warnings:
  * double-sided emitters emit from their front face only (Mitsuba's area light is
    one-sided); spot cones fall off linearly in angle in Mitsuba, squared-linear in
    cosine in glTF/photonfarm.

Usage as a module: `scene_dict, info = convert(path, width, height, spp, integrator)`
with numpy and mitsuba imported and a variant set. Run as a script it prints what it
converted: python3 bench/peer/gltf_to_mitsuba.py scenes/cornell_box.gltf
"""

import base64
import json
import math
import os
import struct
import sys

import numpy as np

PHOTOMETRIC = 683.0  # lm/W: glTF candela and lux to W/sr and W/m^2 (DESIGN.md)
SMOOTH_ROUGHNESS = 0.1  # Material::kSmoothRoughness: smoother lobes are perfect mirrors

_COMPONENTS = {5120: ("b", 1), 5121: ("B", 1), 5122: ("h", 2), 5123: ("H", 2), 5125: ("I", 4), 5126: ("f", 4)}
_WIDTH = {"SCALAR": 1, "VEC2": 2, "VEC3": 3, "VEC4": 4, "MAT4": 16}


class Gltf:
    """The parts of a .gltf (JSON + external or data: buffers) the converter reads."""

    def __init__(self, path):
        self.path = path
        self.folder = os.path.dirname(os.path.abspath(path))
        with open(path, "rb") as f:
            data = f.read()
        if data[:4] == b"glTF":
            raise ValueError(f"{path}: .glb is not supported by the converter; use the .gltf")
        self.doc = json.loads(data)
        self.buffers = [self._load_buffer(b) for b in self.doc.get("buffers", [])]

    def _load_buffer(self, b):
        uri = b["uri"]
        if uri.startswith("data:"):
            return base64.b64decode(uri.split(",", 1)[1])
        with open(os.path.join(self.folder, uri), "rb") as f:
            return f.read()

    def accessor(self, index):
        a = self.doc["accessors"][index]
        fmt, size = _COMPONENTS[a["componentType"]]
        width = _WIDTH[a["type"]]
        view = self.doc["bufferViews"][a["bufferView"]]
        buf = self.buffers[view["buffer"]]
        start = view.get("byteOffset", 0) + a.get("byteOffset", 0)
        stride = view.get("byteStride", size * width)
        out = np.empty((a["count"], width), dtype=np.float64)
        for i in range(a["count"]):
            out[i] = struct.unpack_from("<" + fmt * width, buf, start + i * stride)
        if a.get("normalized") and fmt != "f":
            out /= float(2 ** (8 * size) - 1) if fmt.isupper() else float(2 ** (8 * size - 1) - 1)
        return out


def _node_matrix(node):
    if "matrix" in node:
        return np.array(node["matrix"], dtype=np.float64).reshape(4, 4).T  # column-major
    t = np.array(node.get("translation", [0, 0, 0]), dtype=np.float64)
    x, y, z, w = node.get("rotation", [0, 0, 0, 1])
    s = np.array(node.get("scale", [1, 1, 1]), dtype=np.float64)
    r = np.array([
        [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
        [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
        [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
    ])
    m = np.eye(4)
    m[:3, :3] = r * s[None, :]
    m[:3, 3] = t
    return m


def _walk(doc):
    """(node index, world matrix) in depth-first order from the scene's roots."""
    scene = doc["scenes"][doc.get("scene", 0)]
    stack = [(i, np.eye(4)) for i in reversed(scene["nodes"])]
    while stack:
        i, parent = stack.pop()
        node = doc["nodes"][i]
        world = parent @ _node_matrix(node)
        yield i, world
        for c in reversed(node.get("children", [])):
            stack.append((c, world))


def _ext(obj, name):
    return obj.get("extensions", {}).get(name)


class Material:
    """A glTF material reduced the way photonfarm's loader reduces it."""

    def __init__(self, m, gltf):
        pbr = m.get("pbrMetallicRoughness", {})
        self.name = m.get("name", "")
        self.base = [min(1.0, c) for c in pbr.get("baseColorFactor", [1, 1, 1, 1])[:3]]
        self.metallic = min(1.0, max(0.0, pbr.get("metallicFactor", 1.0)))
        self.roughness = min(1.0, max(0.0, pbr.get("roughnessFactor", 1.0)))
        tr = _ext(m, "KHR_materials_transmission")
        self.transmission = min(1.0, max(0.0, tr.get("transmissionFactor", 0.0))) if tr else 0.0
        ior = _ext(m, "KHR_materials_ior")
        self.ior = ior.get("ior", 1.5) if ior else 1.5
        # The dielectric layer as photonfarm's loader reads it (gltf_materials.cpp).
        spec = _ext(m, "KHR_materials_specular")
        self.specular = min(1.0, max(0.0, spec.get("specularFactor", 1.0))) if spec else 1.0
        self.specular_color = list(spec.get("specularColorFactor", [1, 1, 1])) if spec else [1, 1, 1]
        vol = _ext(m, "KHR_materials_volume")
        self.thin = not (vol and vol.get("thicknessFactor", 0.0) > 0.0)
        strength = (_ext(m, "KHR_materials_emissive_strength") or {}).get("emissiveStrength", 1.0)
        self.emission = [c * strength for c in m.get("emissiveFactor", [0, 0, 0])]
        self.double_sided = m.get("doubleSided", False)
        # Not converted (photonfarm renders it): said in the warnings.
        self.unconverted = [k for k in ("emissiveTexture",) if k in m]
        self.texture = _texture(gltf, pbr.get("baseColorTexture"))  # (filename, filter, wrap) or None
        self.texcoord = pbr.get("baseColorTexture", {}).get("texCoord", 0)
        # normalTexture: Mitsuba's normalmap BSDF around this one (its frame's s along
        # dp/du, t = n x s: glTF's tangent frame where the tangent follows +u).
        self.normal_texture = _texture(gltf, m.get("normalTexture"))
        self.normal_scale = m.get("normalTexture", {}).get("scale", 1.0)
        self.normal_texcoord = m.get("normalTexture", {}).get("texCoord", 0)
        # alphaMode: Mitsuba's mask BSDF; alpha = baseColorFactor.a x the texture's alpha.
        self.alpha_mode = m.get("alphaMode", "OPAQUE")
        self.alpha_cutoff = m.get("alphaCutoff", 0.5)
        self.alpha = pbr.get("baseColorFactor", [1, 1, 1, 1])[3] if len(pbr.get("baseColorFactor", [])) > 3 else 1.0
        if self.alpha_mode not in ("OPAQUE", "MASK", "BLEND"):
            self.alpha_mode = "OPAQUE"
        if self.texture and self.normal_texture and self.texcoord != self.normal_texcoord:
            self.unconverted.append("normalTexture's texCoord (the baseColorTexture's is used)")

    def uses_uvs(self):
        return self.texture is not None or self.normal_texture is not None

    def emissive(self):
        return max(self.emission) > 0


def _texture(gltf, info):
    """(filename, filter, wrap) of a textureInfo, or None."""
    if info is None:
        return None
    t = gltf.doc["textures"][info["index"]]
    img = gltf.doc["images"][t["source"]]
    sampler = gltf.doc.get("samplers", [{}])[t["sampler"]] if "sampler" in t else {}
    nearest = sampler.get("magFilter") == 9728
    wrap = {33071: "clamp", 33648: "mirror"}.get(sampler.get("wrapS", 10497), "repeat")
    return (os.path.join(gltf.folder, img["uri"]), "nearest" if nearest else "bilinear", wrap)


def default_material():
    m = Material.__new__(Material)
    m.name, m.base, m.metallic, m.roughness = "default", [0.8, 0.8, 0.8], 0.0, 1.0
    m.transmission, m.ior, m.thin, m.emission, m.double_sided = 0.0, 1.5, True, [0, 0, 0], False
    m.specular, m.specular_color = 0.0, [1, 1, 1]
    m.texture, m.texcoord, m.normal_texture, m.normal_texcoord = None, 0, None, 0
    m.alpha_mode, m.alpha = "OPAQUE", 1.0
    m.unconverted = []
    return m


def _image(mi, filename):
    """The image's texels as floats in [0, 1], rows from the top (H, W, C)."""
    return np.array(mi.Bitmap(filename).convert(component_format=mi.Struct.Type.Float32, srgb_gamma=False))


def _normal_map(mi, m, bsdf):
    """`bsdf` under m's normal texture (its scale baked into the texels)."""
    filename, filt, wrap = m.normal_texture
    tex = {"type": "bitmap", "filter_type": filt, "wrap_mode": wrap, "raw": True}
    if abs(m.normal_scale - 1.0) > 1e-9:
        n = _image(mi, filename)[:, :, :3] * 2.0 - 1.0
        n[:, :, :2] *= m.normal_scale
        tex["data"] = mi.TensorXf(((n + 1.0) * 0.5).astype(np.float32))
    else:
        tex["filename"] = filename
    return {"type": "normalmap", "normalmap": tex, "bsdf": bsdf}


def _alpha_mask(mi, m, bsdf):
    """`bsdf` under Mitsuba's mask (null with probability 1 - opacity): MASK's opacity
    is alpha >= alphaCutoff, 0 or 1 per texel, so a nearest lookup of the thresholded
    texels cuts where photonfarm's threshold of the filtered alpha does; BLEND's is alpha."""
    if m.texture is None:
        opacity = {"type": "rgb", "value": float(m.alpha)} if m.alpha_mode == "BLEND" else \
            {"type": "rgb", "value": 1.0 if m.alpha >= m.alpha_cutoff else 0.0}
        return {"type": "mask", "opacity": opacity, "bsdf": bsdf}
    filename, filt, wrap = m.texture
    img = _image(mi, filename)
    a = (img[:, :, 3] if img.shape[2] == 4 else np.ones(img.shape[:2])) * m.alpha
    if m.alpha_mode == "MASK":
        a, filt = (a >= m.alpha_cutoff).astype(np.float64), "nearest"
    data = mi.TensorXf(a[:, :, None].astype(np.float32))
    return {"type": "mask", "bsdf": bsdf,
            "opacity": {"type": "bitmap", "data": data, "filter_type": filt, "wrap_mode": wrap, "raw": True}}


def _rgb(v):
    return {"type": "rgb", "value": [float(x) for x in v]}


def _bsdf(m, warnings, texture_filter=None, native=False):
    """Photonfarm's material as Mitsuba BSDFs: the surface (_surface), under a normal
    map and an alpha mask where the material has them."""
    import mitsuba as mi
    for what in m.unconverted:
        warnings.append(f"material '{m.name}': {what} not converted")
    bsdf = _surface(m, warnings, texture_filter, native)
    if m.normal_texture is not None:
        bsdf = _normal_map(mi, m, bsdf)
    if m.alpha_mode != "OPAQUE":
        bsdf = _alpha_mask(mi, m, bsdf)
    return bsdf


def _surface(m, warnings, texture_filter=None, native=False):
    """Photonfarm's stochastic lobe mix as Mitsuba BSDFs."""
    if m.texture:
        filename, filt, wrap = m.texture
        reflectance = {"type": "bitmap", "filename": filename, "filter_type": texture_filter or filt,
                       "wrap_mode": wrap, "raw": False}
        if any(abs(c - 1.0) > 1e-6 for c in m.base):
            warnings.append(f"material '{m.name}': baseColorFactor x texture not converted (texture used alone)")
    else:
        reflectance = _rgb(m.base)
    diffuse = {"type": "twosided", "bsdf": {"type": "diffuse", "reflectance": reflectance}}
    mirror = {"type": "twosided", "bsdf": {"type": "conductor", "material": "none",
                                           "specular_reflectance": _rgb(m.base)}}
    if m.thin:
        # glTF's thin wall, one Fresnel interface (gltf_thin_wall.py), not Mitsuba's
        # thindielectric slab.
        glass = {"type": "gltf_thin_wall", "eta": float(m.ior), "tint_r": float(m.base[0]),
                 "tint_g": float(m.base[1]), "tint_b": float(m.base[2])}
    elif m.roughness >= SMOOTH_ROUGHNESS:
        # Rough solid glass, as photonfarm's lib/rough_dielectric.glsl (Walter et al. 2007,
        # GGX); Mitsuba's Smith G is separable where photonfarm's is height-correlated.
        glass = {"type": "roughdielectric", "distribution": "ggx", "alpha": m.roughness * m.roughness,
                 "int_ior": float(m.ior), "ext_ior": 1.0, "specular_transmittance": _rgb(m.base)}
    else:
        glass = {"type": "dielectric", "int_ior": float(m.ior), "ext_ior": 1.0,
                 "specular_transmittance": _rgb(m.base)}
    layer = m.metallic < 1.0 and m.transmission < 1.0 and m.specular > 0.0
    if m.roughness >= SMOOTH_ROUGHNESS and (m.metallic > 0.0 or layer):
        # The opaque glTF BRDF; glass (rough when solid, smooth on a thin wall, as
        # photonfarm renders it) chosen with probability (1 - metallic) transmission, as
        # shaders/lib/specular.glsl does.
        opaque = _gltf_brdf(m, warnings, native, texture=m.texture is not None)
        p_glass = (1.0 - m.metallic) * m.transmission
        if m.transmission > 0.0 and m.thin:
            warnings.append(f"material '{m.name}': rough thin-walled transmission converted as smooth "
                            "(Mitsuba has no rough thin wall; photonfarm's is rough)")
        if p_glass >= 1.0:
            return glass
        if p_glass > 0.0:
            return {"type": "blendbsdf", "weight": float(p_glass), "bsdf_0": opaque, "bsdf_1": glass}
        return opaque
    if layer:
        warnings.append(f"material '{m.name}': smooth dielectric layer (roughness {m.roughness}) not converted: "
                        "Lambertian")
    nonmetal = diffuse
    if m.transmission >= 1.0:
        nonmetal = glass
    elif m.transmission > 0.0:
        nonmetal = {"type": "blendbsdf", "weight": float(m.transmission), "bsdf_0": diffuse, "bsdf_1": glass}
    if m.metallic >= 1.0:
        return mirror
    if m.metallic > 0.0:
        return {"type": "blendbsdf", "weight": float(m.metallic), "bsdf_0": nonmetal, "bsdf_1": mirror}
    return nonmetal


def _gltf_brdf(m, warnings, native, texture):
    """The opaque part of a rough glTF material: `gltf_pbr` (gltf_pbr.py, the exact
    model), or with native=True Mitsuba's neighbours of it: `roughconductor` for a
    metal (constant F = baseColor, separable G), `principled` otherwise (Disney
    diffuse: retro-reflection at grazing)."""
    opaque_dielectric = (1.0 - m.metallic) * (1.0 - m.transmission)
    metallic = m.metallic / max(1e-8, m.metallic + opaque_dielectric)
    alpha = m.roughness * m.roughness
    if texture:
        warnings.append(f"material '{m.name}': baseColorTexture on a rough material not converted (factor used)")
    r = (m.ior - 1.0) / (m.ior + 1.0)
    f0 = [min(1.0, r * r * c) for c in m.specular_color]
    if native:
        if metallic >= 1.0:
            warnings.append(f"material '{m.name}': roughconductor: Fresnel constant (no Schlick rise), separable G")
            return {"type": "twosided", "bsdf": {"type": "roughconductor", "distribution": "ggx", "alpha": alpha,
                                                 "material": "none", "specular_reflectance": _rgb(m.base)}}
        warnings.append(f"material '{m.name}': principled: Disney diffuse, not Lambertian")
        return {"type": "twosided", "bsdf": {"type": "principled", "base_color": _rgb(m.base),
                                             "metallic": float(metallic), "roughness": float(m.roughness),
                                             "specular": float(m.specular * r * r / 0.08)}}
    return {"type": "twosided", "bsdf": {"type": "gltf_pbr", "base_r": float(m.base[0]), "base_g": float(m.base[1]),
                                         "base_b": float(m.base[2]), "metallic": float(metallic), "alpha": alpha,
                                         "f0_r": f0[0], "f0_g": f0[1], "f0_b": f0[2],
                                         "specular": float(m.specular)}}


def _triangles(gltf, prim, world, material):
    """World-space positions, normals (or None), uvs (or None), faces of one primitive."""
    if prim.get("mode", 4) != 4:
        return None
    attrs = prim["attributes"]
    p = gltf.accessor(attrs["POSITION"])
    pw = (world @ np.c_[p, np.ones(len(p))].T).T[:, :3]
    idx = gltf.accessor(prim["indices"])[:, 0].astype(np.int64) if "indices" in prim else np.arange(len(p))
    faces = idx.reshape(-1, 3)
    if np.linalg.det(world[:3, :3]) < 0:
        faces = faces[:, [0, 2, 1]]
    normals = None
    if "NORMAL" in attrs:
        n = gltf.accessor(attrs["NORMAL"])
        nw = (np.linalg.inv(world[:3, :3]).T @ n.T).T
        normals = nw / np.maximum(np.linalg.norm(nw, axis=1, keepdims=True), 1e-30)
    uvs = None
    key = f"TEXCOORD_{material.texcoord if material.texture else material.normal_texcoord}"
    if material.uses_uvs() and key in attrs:
        uvs = gltf.accessor(attrs[key])
    return pw, normals, uvs, faces


def _mesh(mi, name, pw, normals, uvs, faces, bsdf, emitter):
    props = mi.Properties()
    props["bsdf"] = mi.load_dict(bsdf)
    if emitter is not None:
        props["emitter"] = mi.load_dict(emitter)
    mesh = mi.Mesh(name, vertex_count=len(pw), face_count=len(faces), has_vertex_normals=normals is not None,
                   has_vertex_texcoords=uvs is not None, props=props)
    params = mi.traverse(mesh)
    F = type(params["vertex_positions"])
    U = type(params["faces"])
    params["vertex_positions"] = F(pw.astype(np.float32).ravel())
    params["faces"] = U(faces.astype(np.uint32).ravel())
    if normals is not None:
        params["vertex_normals"] = F(normals.astype(np.float32).ravel())
    if uvs is not None:
        params["vertex_texcoords"] = F(uvs.astype(np.float32).ravel())
    params.update()
    return mesh


def _light(light, world, warnings):
    color = np.array(light.get("color", [1, 1, 1]), dtype=np.float64)
    value = color * light.get("intensity", 1.0) / PHOTOMETRIC
    pos = (world @ np.array([0, 0, 0, 1.0]))[:3]
    forward = world[:3, :3] @ np.array([0, 0, -1.0])
    forward /= np.linalg.norm(forward)
    up = np.array([0, 1.0, 0]) if abs(forward[1]) < 0.99 else np.array([1.0, 0, 0])
    kind = light["type"]
    if kind == "point":
        return {"type": "point", "position": pos.tolist(), "intensity": _rgb(value)}
    if kind == "directional":
        return {"type": "directional", "direction": forward.tolist(), "irradiance": _rgb(value)}
    if kind == "spot":
        import mitsuba as mi
        spot = light.get("spot", {})
        outer = spot.get("outerConeAngle", math.pi / 4)
        inner = spot.get("innerConeAngle", 0.0)
        warnings.append("spot light: Mitsuba's cone falloff is linear in angle, glTF's squared-linear in cosine")
        return {"type": "spot", "intensity": _rgb(value), "cutoff_angle": math.degrees(outer),
                "beam_width": math.degrees(inner),
                "to_world": mi.ScalarTransform4f().look_at(origin=pos.tolist(), target=(pos + forward).tolist(),
                                                           up=up.tolist())}
    warnings.append(f"light type '{kind}' not converted")
    return None


def _camera(cam, world, width, height, spp):
    import mitsuba as mi
    persp = cam["perspective"]
    origin = (world @ np.array([0, 0, 0, 1.0]))[:3]
    forward = world[:3, :3] @ np.array([0, 0, -1.0])
    up = world[:3, :3] @ np.array([0, 1.0, 0])
    return {
        "type": "perspective",
        "fov_axis": "y",
        "fov": math.degrees(persp["yfov"]),
        "near_clip": float(persp.get("znear", 0.01)),
        "to_world": mi.ScalarTransform4f().look_at(origin=origin.tolist(), target=(origin + forward).tolist(),
                                                   up=up.tolist()),
        "film": {"type": "hdrfilm", "width": width, "height": height, "rfilter": {"type": "box"},
                 "pixel_format": "rgb", "sample_border": False},
        "sampler": {"type": "independent", "sample_count": spp},
    }


def convert(path, width, height, spp=1, integrator=None, texture_filter=None, native=False):
    """Returns (Mitsuba scene dict, info) for the glTF at `path`; info has 'warnings',
    'triangles', 'emitters', 'lights' (punctual) and 'delta_lights_only'."""
    import mitsuba as mi
    import gltf_thin_wall
    gltf_thin_wall.register()
    import gltf_pbr
    gltf_pbr.register()
    gltf = Gltf(path)
    doc = gltf.doc
    warnings = []
    materials = [Material(m, gltf) for m in doc.get("materials", [])]
    scene = {"type": "scene", "integrator": integrator or {"type": "path", "max_depth": -1}}
    camera = None
    triangles = emitters = lights = 0
    for node_index, world in _walk(doc):
        node = doc["nodes"][node_index]
        if "mesh" in node:
            for k, prim in enumerate(doc["meshes"][node["mesh"]]["primitives"]):
                m = materials[prim["material"]] if "material" in prim else default_material()
                tri = _triangles(gltf, prim, world, m)
                if tri is None:
                    warnings.append(f"node {node_index}: primitive {k} is not triangles, skipped")
                    continue
                pw, normals, uvs, faces = tri
                emitter = None
                if m.emissive():
                    emitter = {"type": "area", "radiance": _rgb(m.emission)}
                    emitters += 1
                    if m.double_sided:
                        warnings.append(f"material '{m.name}': double-sided emission converted one-sided (front)")
                    # Mitsuba's area light emits on the shading normal's side; photonfarm on
                    # the winding's side: face normals keep the two the same.
                    normals = None
                scene[f"mesh_{node_index}_{k}"] = _mesh(mi, f"mesh_{node_index}_{k}", pw, normals, uvs, faces,
                                                        _bsdf(m, warnings, texture_filter, native), emitter)
                triangles += len(faces)
        light_ref = _ext(node, "KHR_lights_punctual")
        if light_ref is not None:
            light = doc["extensions"]["KHR_lights_punctual"]["lights"][light_ref["light"]]
            d = _light(light, world, warnings)
            if d is not None:
                scene[f"light_{node_index}"] = d
                lights += 1
        if "camera" in node and camera is None and doc["cameras"][node["camera"]].get("type") == "perspective":
            camera = _camera(doc["cameras"][node["camera"]], world, width, height, spp)
    if camera is None:
        raise ValueError(f"{path}: no perspective camera (photonfarm would frame a default one)")
    scene["sensor"] = camera
    info = {"warnings": sorted(set(warnings)), "triangles": triangles, "emitters": emitters, "lights": lights,
            "delta_lights_only": emitters == 0 and lights > 0,
            "has_specular": any(m.metallic > 0 or m.transmission > 0 for m in materials),
            # Mitsuba's path integrator's shadow rays stop at a mask; volpath's pass it.
            "has_mask": any(m.alpha_mode != "OPAQUE" for m in materials)}
    return scene, info


def main(argv):
    import mitsuba as mi
    mi.set_variant("scalar_rgb")
    for path in argv[1:]:
        _, info = convert(path, 64, 48)
        print(path, json.dumps(info, indent=1))


if __name__ == "__main__":
    main(sys.argv)
