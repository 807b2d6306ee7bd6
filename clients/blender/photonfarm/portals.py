"""Blender's light portals as photonfarm's PHOTONFARM_light_portals (docs/light_portals.md),
without bpy or numpy.

In Cycles a portal is an area light with Portal ticked (light.cycles.is_portal): it
emits nothing and tells Cycles where the world's light comes in. Blender's glTF exporter
skips area lights, so the add-on writes each portal itself, after the export: a quad
mesh of the light's rectangle (a disk or an ellipse by the rectangle around it, so the
opening is never cut), shown by a node with {"portal": i}, and the root extension's
list, with no light list: every sun of the scene shines through every portal. photonfarm
then emits its suns' photons through the windows instead of over the whole scene (the
image is the same, with less noise), provided that the portals cover every opening
through which sunlight reaches what the camera sees, as Cycles asks of them too."""

import struct
from dataclasses import dataclass

EXTENSION = "PHOTONFARM_light_portals"
FLOAT, UNSIGNED_SHORT = 5126, 5123
ARRAY_BUFFER, ELEMENT_ARRAY_BUFFER = 34962, 34963


@dataclass(frozen=True)
class Portal:
    name: str
    corners: tuple  # four (x, y, z) in glTF's frame (+Y up), in order around the quad


def blender_to_gltf(p):
    """A point of Blender's frame (+Z up) in glTF's (+Y up), as the exporter's export_yup."""
    return (p[0], p[2], -p[1])


def area_light_corners(shape, size, size_y, matrix_world):
    """The four corners, in glTF's frame, of an area light of this shape ("SQUARE",
    "RECTANGLE", "DISK", "ELLIPSE"; Light.shape) and size (Light.size, Light.size_y)
    placed by matrix_world (4 rows of 4, Object.matrix_world). The light lies in its
    local XY plane, centred; a disk or an ellipse gives the rectangle around it."""
    sx = float(size)
    sy = float(size_y) if shape in ("RECTANGLE", "ELLIPSE") else sx
    corners = []
    for x, y in ((-0.5, -0.5), (0.5, -0.5), (0.5, 0.5), (-0.5, 0.5)):
        local = (x * sx, y * sy, 0.0, 1.0)
        world = [sum(matrix_world[r][c] * local[c] for c in range(4)) for r in range(3)]
        corners.append(blender_to_gltf(world))
    return tuple(corners)


def _append(binary, data):
    """(the BIN chunk with data appended at a 4-byte boundary, the offset of data)."""
    out = bytearray(binary or b"")
    out += b"\0" * (-len(out) % 4)
    offset = len(out)
    out += data
    return out, offset


def add_portals(document, binary, portals):
    """Adds each Portal to the document as a quad mesh (two triangles), a root node that
    shows it and the root extension's entry; the quads' bytes go to the end of the BIN
    chunk (buffer 0). Returns the new BIN chunk (binary itself when there are none)."""
    if not portals:
        return binary
    buffers = document.setdefault("buffers", [])
    if not buffers:
        buffers.append({"byteLength": 0})
    views = document.setdefault("bufferViews", [])
    accessors = document.setdefault("accessors", [])
    meshes = document.setdefault("meshes", [])
    nodes = document.setdefault("nodes", [])
    scenes = document.setdefault("scenes", [{"nodes": []}])
    scene = scenes[document.get("scene", 0)]
    entries = []
    out = binary
    for index, portal in enumerate(portals):
        if len(portal.corners) != 4:
            raise ValueError(f"portal {portal.name!r} has {len(portal.corners)} corners, not 4")
        positions = b"".join(struct.pack("<3f", *c) for c in portal.corners)
        out, offset = _append(out, positions)
        views.append({"buffer": 0, "byteOffset": offset, "byteLength": len(positions), "target": ARRAY_BUFFER})
        accessors.append({"bufferView": len(views) - 1, "componentType": FLOAT, "count": 4, "type": "VEC3",
                          "min": [min(c[i] for c in portal.corners) for i in range(3)],
                          "max": [max(c[i] for c in portal.corners) for i in range(3)]})
        position = len(accessors) - 1
        indices = struct.pack("<6H", 0, 1, 2, 0, 2, 3)
        out, offset = _append(out, indices)
        views.append({"buffer": 0, "byteOffset": offset, "byteLength": len(indices),
                      "target": ELEMENT_ARRAY_BUFFER})
        accessors.append({"bufferView": len(views) - 1, "componentType": UNSIGNED_SHORT, "count": 6,
                          "type": "SCALAR"})
        meshes.append({"name": portal.name, "primitives": [{"attributes": {"POSITION": position},
                                                            "indices": len(accessors) - 1}]})
        nodes.append({"name": portal.name, "mesh": len(meshes) - 1, "extensions": {EXTENSION: {"portal": index}}})
        scene.setdefault("nodes", []).append(len(nodes) - 1)
        entries.append({"name": portal.name})
    out = bytes(out) + b"\0" * (-len(out) % 4)
    buffers[0]["byteLength"] = len(out)
    document.setdefault("extensions", {})[EXTENSION] = {"portals": entries}
    used = document.setdefault("extensionsUsed", [])
    if EXTENSION not in used:
        used.append(EXTENSION)
    return out
