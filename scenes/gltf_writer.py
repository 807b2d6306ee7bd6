"""Writing glTF 2.0 (.gltf + .bin, .glb, or one .gltf with data: URIs) and PNG files
for scenes/generate.py, deterministically: insertion-ordered JSON with rounded floats,
PNGs in stored deflate blocks (independent of the zlib version)."""

import base64
import json
import os
import struct
import zlib

from shapes import tidy, tidy_list

FLOAT = 5126
UNSIGNED_SHORT = 5123
UNSIGNED_INT = 5125
ARRAY_BUFFER = 34962
ELEMENT_ARRAY_BUFFER = 34963
NEAREST = 9728
REPEAT = 10497
CLAMP_TO_EDGE = 33071


# ---- PNG ------------------------------------------------------------------------------

def png_rgb(width, height, pixel, alpha=False):
    """An 8-bit RGB PNG; pixel(x, y) -> (r, g, b), or (r, g, b, a) with alpha=True (RGBA).
    Deflate in stored blocks."""
    raw = bytearray()
    for y in range(height):
        raw.append(0)  # filter: none
        for x in range(width):
            raw += bytes(pixel(x, y))
    stream = bytearray(b"\x78\x01")
    for start in range(0, len(raw), 65535):
        block = raw[start:start + 65535]
        final = 1 if start + 65535 >= len(raw) else 0
        stream += struct.pack("<BHH", final, len(block), 0xFFFF ^ len(block)) + block
    stream += struct.pack(">I", zlib.adler32(bytes(raw)))

    def chunk(kind, data):
        return (struct.pack(">I", len(data)) + kind + data +
                struct.pack(">I", zlib.crc32(kind + data) & 0xFFFFFFFF))

    header = struct.pack(">IIBBBBB", width, height, 8, 6 if alpha else 2, 0, 0, 0)
    return (b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", header) + chunk(b"IDAT", bytes(stream)) +
            chunk(b"IEND", b""))


# ---- glTF builder ---------------------------------------------------------------------

class Gltf:
    def __init__(self, generator_note):
        self.bin = bytearray()
        self.doc = {
            "asset": {"version": "2.0", "generator": "photonfarm scenes/generate.py",
                      "copyright": generator_note},
            "extensionsUsed": [],
            "scene": 0,
            "scenes": [{"name": "scene", "nodes": []}],
            "nodes": [], "cameras": [], "meshes": [], "materials": [],
            "textures": [], "images": [], "samplers": [],
            "accessors": [], "bufferViews": [], "buffers": [],
        }
        self.lights = []
        self.root_extensions = {}  # name -> object, beside KHR_lights_punctual's
        self.geometry_cache = {}

    def use(self, extension):
        if extension not in self.doc["extensionsUsed"]:
            self.doc["extensionsUsed"].append(extension)

    def _view(self, data, target=None):
        while len(self.bin) % 4:
            self.bin.append(0)
        view = {"buffer": 0, "byteOffset": len(self.bin), "byteLength": len(data)}
        if target:
            view["target"] = target
        self.bin += data
        self.doc["bufferViews"].append(view)
        return len(self.doc["bufferViews"]) - 1

    def _accessor(self, values, kind, with_bounds=False):
        width = {"SCALAR": 1, "VEC2": 2, "VEC3": 3}[kind]
        if kind == "SCALAR":
            component = UNSIGNED_SHORT if max(values) < 65536 else UNSIGNED_INT
            fmt = "<H" if component == UNSIGNED_SHORT else "<I"
            data = b"".join(struct.pack(fmt, v) for v in values)
            target, count = ELEMENT_ARRAY_BUFFER, len(values)
        else:
            component = FLOAT
            data = b"".join(struct.pack("<" + "f" * width, *v) for v in values)
            target, count = ARRAY_BUFFER, len(values)
        accessor = {"bufferView": self._view(data, target), "componentType": component,
                    "count": count, "type": kind}
        if with_bounds:  # glTF requires min/max on POSITION
            accessor["min"] = [tidy(min(v[i] for v in values)) for i in range(width)]
            accessor["max"] = [tidy(max(v[i] for v in values)) for i in range(width)]
        self.doc["accessors"].append(accessor)
        return len(self.doc["accessors"]) - 1

    def _floats(self, values, kind):
        """A float accessor (keyframe times and values) with the min/max glTF requires."""
        width = {"SCALAR": 1, "VEC3": 3, "VEC4": 4}[kind]
        rows = [values[i:i + width] for i in range(0, len(values), width)]
        data = b"".join(struct.pack("<" + "f" * width, *row) for row in rows)
        accessor = {"bufferView": self._view(data), "componentType": FLOAT, "count": len(rows),
                    "type": kind,
                    "min": [tidy(min(r[i] for r in rows)) for i in range(width)],
                    "max": [tidy(max(r[i] for r in rows)) for i in range(width)]}
        self.doc["accessors"].append(accessor)
        return len(self.doc["accessors"]) - 1

    def animation(self, name, channels):
        """An animation; channels are (node, path, times, flat values, interpolation)."""
        samplers, targets = [], []
        for node, path, times, values, interpolation in channels:
            kind = "VEC4" if path == "rotation" else "VEC3"
            samplers.append({"input": self._floats(tidy_list(times), "SCALAR"),
                             "interpolation": interpolation,
                             "output": self._floats(tidy_list(values), kind)})
            targets.append({"sampler": len(samplers) - 1, "target": {"node": node, "path": path}})
        self.doc.setdefault("animations", []).append(
            {"name": name, "channels": targets, "samplers": samplers})
        return len(self.doc["animations"]) - 1

    def primitive(self, geometry, material, uvs=False):
        # Keyed by identity; the cache keeps the geometry alive so no id is reused.
        key = (id(geometry), uvs)
        if key not in self.geometry_cache:
            attributes = {"POSITION": self._accessor(geometry.positions, "VEC3", True),
                          "NORMAL": self._accessor(geometry.normals, "VEC3")}
            if uvs:
                attributes["TEXCOORD_0"] = self._accessor(geometry.uvs, "VEC2")
            self.geometry_cache[key] = (attributes, self._accessor(geometry.indices, "SCALAR"),
                                        geometry)
        attributes, indices, _ = self.geometry_cache[key]
        return {"attributes": dict(attributes), "indices": indices, "material": material}

    def mesh(self, name, primitives):
        self.doc["meshes"].append({"name": name, "primitives": primitives})
        return len(self.doc["meshes"]) - 1

    def material(self, name, base=(0.8, 0.8, 0.8), metallic=0.0, roughness=1.0, emission=None,
                 strength=None, transmission=None, ior=None, thickness=None, texture=None,
                 double_sided=False, lambertian=False):
        pbr = {"baseColorFactor": tidy_list(list(base) + [1.0]),
               "metallicFactor": tidy(metallic), "roughnessFactor": tidy(roughness)}
        if texture is not None:
            pbr["baseColorTexture"] = {"index": texture}
        m = {"name": name, "pbrMetallicRoughness": pbr}
        extensions = {}
        if emission is not None:
            m["emissiveFactor"] = tidy_list(emission)
        if strength is not None:
            extensions["KHR_materials_emissive_strength"] = {"emissiveStrength": tidy(strength)}
        if transmission is not None:
            extensions["KHR_materials_transmission"] = {"transmissionFactor": tidy(transmission)}
        if ior is not None:
            extensions["KHR_materials_ior"] = {"ior": tidy(ior)}
        if thickness is not None:
            extensions["KHR_materials_volume"] = {"thicknessFactor": tidy(thickness)}
        if lambertian:  # what Blender's exporter writes for a purely diffuse surface
            extensions["KHR_materials_specular"] = {"specularFactor": 0.0}
        if extensions:
            m["extensions"] = extensions
            for name_ in extensions:
                self.use(name_)
        if double_sided:
            m["doubleSided"] = True
        self.doc["materials"].append(m)
        return len(self.doc["materials"]) - 1

    def texture_png(self, name, uri, png, embed=False, in_buffer=False, wrap=REPEAT):
        """A baseColor texture, nearest filtering, repeating (or wrap); returns its index.
        The PNG is the file uri, or embedded as a data: URI, or stored in a bufferView."""
        if not self.doc["samplers"]:
            self.doc["samplers"].append({"magFilter": NEAREST, "minFilter": NEAREST,
                                         "wrapS": wrap, "wrapT": wrap})
        image = {"name": name, "uri": uri}
        if embed:
            image["uri"] = "data:image/png;base64," + base64.b64encode(png).decode("ascii")
        if in_buffer:
            image = {"name": name, "bufferView": self._view(png), "mimeType": "image/png"}
        self.doc["images"].append(image)
        self.doc["textures"].append({"sampler": 0, "source": len(self.doc["images"]) - 1})
        return len(self.doc["textures"]) - 1

    def camera(self, name, yfov, aspect=1.0):
        self.doc["cameras"].append({"name": name, "type": "perspective", "perspective": {
            "yfov": tidy(yfov), "aspectRatio": tidy(aspect), "znear": 0.01}})
        return len(self.doc["cameras"]) - 1

    def point_light(self, name, candela, color=(1.0, 1.0, 1.0)):
        return self.light({"name": name, "type": "point", "color": tidy_list(color),
                           "intensity": tidy(candela)})

    def light(self, description):
        """A KHR_lights_punctual light given as its JSON object."""
        self.use("KHR_lights_punctual")
        self.lights.append(description)
        return len(self.lights) - 1

    def raw_primitive(self, positions, indices, material, mode):
        """A primitive from plain lists, in any mode (strips and fans for the fuzzer)."""
        return {"attributes": {"POSITION": self._accessor(positions, "VEC3", True)},
                "indices": self._accessor(indices, "SCALAR"), "material": material,
                "mode": mode}

    def node(self, name, root=True, mesh=None, camera=None, light=None, translation=None,
             rotation=None, scale=None, children=None, extensions=None):
        n = {"name": name}
        for key, value in (("mesh", mesh), ("camera", camera)):
            if value is not None:
                n[key] = value
        if light is not None:
            n["extensions"] = {"KHR_lights_punctual": {"light": light}}
        if extensions:
            n.setdefault("extensions", {}).update(extensions)
            for name_ in extensions:
                self.use(name_)
        for key, value in (("translation", translation), ("rotation", rotation), ("scale", scale)):
            if value is not None:
                n[key] = tidy_list(value)
        if children:
            n["children"] = children
        self.doc["nodes"].append(n)
        index = len(self.doc["nodes"]) - 1
        if root:
            self.doc["scenes"][0]["nodes"].append(index)
        return index

    def extras(self, values):
        self.doc["scenes"][0]["extras"] = {k: tidy(v) for k, v in values.items()}

    def _document(self, buffer):
        doc = {k: v for k, v in self.doc.items() if v != []}
        doc["buffers"] = [buffer]
        if self.lights:
            doc["extensions"] = {"KHR_lights_punctual": {"lights": self.lights}}
        if self.root_extensions:
            doc.setdefault("extensions", {}).update(self.root_extensions)
        return doc

    def _bin(self):
        data = bytes(self.bin)
        return data + b"\0" * (-len(data) % 4)

    def write_gltf(self, folder, stem, bin_stem=None):
        """<stem>.gltf and its buffer <stem>.bin; with bin_stem, the buffer of another
        scene written from the same geometry (<bin_stem>.bin, byte for byte the same)."""
        data = self._bin()
        doc = self._document({"uri": (bin_stem or stem) + ".bin", "byteLength": len(data)})
        if bin_stem is None:
            write(os.path.join(folder, stem + ".bin"), data)
        write(os.path.join(folder, stem + ".gltf"), dumps(doc))

    def write_embedded_gltf(self, path):
        data = self._bin()
        uri = "data:application/octet-stream;base64," + base64.b64encode(data).decode("ascii")
        write(path, dumps(self._document({"uri": uri, "byteLength": len(data)})))

    def write_glb(self, path):
        data = self._bin()
        text = dumps(self._document({"byteLength": len(data)}))
        text += b" " * (-len(text) % 4)
        glb = struct.pack("<III", 0x46546C67, 2, 12 + 8 + len(text) + 8 + len(data))
        glb += struct.pack("<II", len(text), 0x4E4F534A) + text
        glb += struct.pack("<II", len(data), 0x004E4942) + data
        write(path, glb)


def dumps(doc):
    return (json.dumps(doc, indent=1, ensure_ascii=True) + "\n").encode("ascii")


def write(path, data):
    os.makedirs(os.path.dirname(path), exist_ok=True)
    with open(path, "wb") as f:
        f.write(data)
