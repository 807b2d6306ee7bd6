#!/usr/bin/env python3
"""Writes a heavy scene for scale checks (issue 17): N finely tessellated spheres on a
floor under an area light, as one .glb with indexed triangles and normals. The sphere
mesh is written once and placed by N nodes (glTF instancing), as exporters do for
repeated objects; photonfarm's loader flattens the instances into N copies.

Usage: python3 scenes/heavy_spheres.py OUT.glb [--triangles 2000000] [--spheres 8] [--materials 4]
(or python3 scenes/generate.py --heavy OUT.glb ..., which uses 64 spheres and 16 materials)
Python 3 standard library only; deterministic. Not part of scenes/ (too big to keep):
tests and the bench generate it where they need it.
"""

import argparse
import array
import json
import math
import struct
import sys


def sphere(segments, rings):
    pos, nrm, idx = array.array("f"), array.array("f"), array.array("I")
    for r in range(rings + 1):
        theta = math.pi * r / rings
        for s in range(segments + 1):
            phi = 2 * math.pi * s / segments
            n = (math.sin(theta) * math.cos(phi), math.cos(theta), math.sin(theta) * math.sin(phi))
            pos.extend(n)
            nrm.extend(n)
    row = segments + 1
    for r in range(rings):
        for s in range(segments):
            a, b = r * row + s, r * row + s + 1
            c, d = a + row, b + row
            if r != 0:
                idx.extend((a, b, c))
            if r != rings - 1:
                idx.extend((b, d, c))
    return pos, nrm, idx


def colour(k, n):
    """n distinct saturated colours around the hue circle, deterministic."""
    h = 6.0 * k / n
    x = 1 - abs(h % 2 - 1)
    r, g, b = [(1, x, 0), (x, 1, 0), (0, 1, x), (0, x, 1), (x, 0, 1), (1, 0, x)][int(h) % 6]
    return tuple(round(0.15 + 0.65 * c, 4) for c in (r, g, b))


def main(argv=None, spheres=8, materials=4):
    ap = argparse.ArgumentParser()
    ap.add_argument("out")
    ap.add_argument("--triangles", type=int, default=2_000_000)
    ap.add_argument("--spheres", type=int, default=spheres, help="instances of the one sphere mesh")
    ap.add_argument("--materials", type=int, default=materials, help="sphere materials (one mesh each, same accessors)")
    a = ap.parse_args(argv)
    per = a.triangles / a.spheres
    rings = max(4, int(math.sqrt(per / 4)))
    segments = max(8, int(per / (2 * rings)))
    pos, nrm, idx = sphere(segments, rings)
    floor_pos = array.array("f", [-20, 0, -20, 20, 0, -20, 20, 0, 20, -20, 0, 20])
    floor_nrm = array.array("f", [0, 1, 0] * 4)
    floor_idx = array.array("I", [0, 2, 1, 0, 3, 2])
    light_pos = array.array("f", [-1, 6, -1, 1, 6, -1, 1, 6, 1, -1, 6, 1])
    light_nrm = array.array("f", [0, -1, 0] * 4)
    light_idx = array.array("I", [0, 1, 2, 0, 2, 3])
    blob = bytearray()
    views, accessors = [], []

    def add(data, kind, count, target, minmax=None):
        while len(blob) % 4:
            blob.append(0)
        views.append({"buffer": 0, "byteOffset": len(blob), "byteLength": len(data) * 4, "target": target})
        blob.extend(data.tobytes())
        acc = {"bufferView": len(views) - 1, "componentType": 5126 if data.typecode == "f" else 5125,
               "count": count, "type": kind}
        if minmax:
            acc["min"], acc["max"] = minmax
        accessors.append(acc)
        return len(accessors) - 1

    def mesh(p, n, i, material):
        return {"primitives": [{"attributes": {
            "POSITION": add(p, "VEC3", len(p) // 3, 34962,
                            ([min(p[k::3]) for k in range(3)], [max(p[k::3]) for k in range(3)])),
            "NORMAL": add(n, "VEC3", len(n) // 3, 34962)},
            "indices": add(i, "SCALAR", len(i), 34963), "material": material}]}

    colours = [colour(k, max(1, a.materials)) for k in range(max(1, a.materials))]
    materials = [{"name": "floor", "pbrMetallicRoughness": {"baseColorFactor": [0.7, 0.7, 0.7, 1],
                                                           "metallicFactor": 0, "roughnessFactor": 1}},
                 {"name": "light", "emissiveFactor": [1, 1, 1],
                  "extensions": {"KHR_materials_emissive_strength": {"emissiveStrength": 20}},
                  "pbrMetallicRoughness": {"baseColorFactor": [0, 0, 0, 1], "metallicFactor": 0}}]
    for c in colours:
        materials.append({"name": "sphere", "pbrMetallicRoughness": {"baseColorFactor": list(c) + [1],
                                                                    "metallicFactor": 0, "roughnessFactor": 1}})
    meshes = [mesh(floor_pos, floor_nrm, floor_idx, 0), mesh(light_pos, light_nrm, light_idx, 1)]
    sphere_meshes = []
    for k in range(len(colours)):  # one accessor set, one mesh a material
        if k == 0:
            m = mesh(pos, nrm, idx, 2)
        else:
            m = json.loads(json.dumps(meshes[2]))
            m["primitives"][0]["material"] = 2 + k
        meshes.append(m)
        sphere_meshes.append(len(meshes) - 1)
    nodes = [{"mesh": 0}, {"mesh": 1},
             {"camera": 0, "translation": [0, 3, 9], "rotation": [-0.1305262, 0, 0, 0.9914449]}]
    side = math.ceil(math.sqrt(a.spheres))
    for s in range(a.spheres):
        x, z = s % side, s // side
        nodes.append({"mesh": sphere_meshes[s % len(sphere_meshes)],
                      "translation": [(x - (side - 1) / 2) * 2.5, 1, (z - (side - 1) / 2) * 2.5]})
    doc = {"asset": {"version": "2.0", "generator": "photonfarm scenes/heavy_spheres.py"},
           "extensionsUsed": ["KHR_materials_emissive_strength"],
           "scene": 0, "scenes": [{"nodes": list(range(len(nodes)))}], "nodes": nodes, "meshes": meshes,
           "materials": materials, "cameras": [{"type": "perspective", "perspective": {"yfov": 0.8, "znear": 0.01}}],
           "accessors": accessors, "bufferViews": views, "buffers": [{"byteLength": len(blob)}]}
    js = json.dumps(doc, separators=(",", ":")).encode()
    js += b" " * (-len(js) % 4)
    while len(blob) % 4:
        blob.append(0)
    with open(a.out, "wb") as f:
        f.write(struct.pack("<III", 0x46546C67, 2, 12 + 8 + len(js) + 8 + len(blob)))
        f.write(struct.pack("<II", len(js), 0x4E4F534A) + js)
        f.write(struct.pack("<II", len(blob), 0x004E4942) + blob)
    tris = a.spheres * (len(idx) // 3) + 4
    print(f"{a.out}: {tris} triangles ({a.spheres} instances of a {len(idx) // 3}-triangle sphere)", file=sys.stderr)


if __name__ == "__main__":
    main()
