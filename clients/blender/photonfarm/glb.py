"""What the add-on reads and fixes in the .glb Blender's exporter wrote, without bpy:
the JSON chunk, the camera's index, whether it animates, and glass made solid."""

import json
import struct

import numpy as np

GLB_MAGIC, JSON_CHUNK, BIN_CHUNK = 0x46546C67, 0x4E4F534A, 0x004E4942


class GlbError(ValueError):
    pass


def split(glb):
    """(the JSON document, the BIN chunk's bytes or None)."""
    if len(glb) < 20:
        raise GlbError("shorter than a .glb header")
    magic, version, _ = struct.unpack_from("<3I", glb)
    if magic != GLB_MAGIC or version != 2:
        raise GlbError("not a glTF 2.0 .glb")
    length, kind = struct.unpack_from("<2I", glb, 12)
    if kind != JSON_CHUNK:
        raise GlbError("the first chunk is not JSON")
    document = json.loads(glb[20:20 + length])
    rest = 20 + length
    binary = None
    if rest + 8 <= len(glb):
        blength, bkind = struct.unpack_from("<2I", glb, rest)
        if bkind == BIN_CHUNK:
            binary = glb[rest + 8:rest + 8 + blength]
    return document, binary


def join(document, binary):
    """A .glb of the document and BIN chunk (chunks padded to 4 bytes as the spec says:
    JSON with spaces, BIN with zeros). Deterministic: the same input gives the same bytes,
    which is what lets an unchanged scene hash to the scene already stored."""
    text = json.dumps(document, separators=(",", ":"), sort_keys=True).encode()
    text += b" " * (-len(text) % 4)
    chunks = struct.pack("<2I", len(text), JSON_CHUNK) + text
    if binary is not None:
        binary = binary + b"\0" * (-len(binary) % 4)
        chunks += struct.pack("<2I", len(binary), BIN_CHUNK) + binary
    return struct.pack("<3I", GLB_MAGIC, 2, 12 + len(chunks)) + chunks


INDEX_TYPES = {5121: np.uint8, 5123: np.uint16, 5125: np.uint32}


def sort_triangles(document, binary):
    """Blender's exporter writes a mesh's triangles in an order that can change from one
    Blender session to the next (the same triangles, the same vertices), so an unchanged
    scene would hash differently and be uploaded again. Each indexed triangle list is put
    in one order: every triangle rotated to start at its lowest index (its winding kept),
    then the triangles sorted. Triangle order means nothing to the renderer. Returns the
    new BIN chunk."""
    if binary is None:
        return None
    out = bytearray(binary)
    views = document.get("bufferViews", [])
    accessors = document.get("accessors", [])
    users = {}
    for accessor in accessors:
        users[accessor.get("bufferView")] = users.get(accessor.get("bufferView"), 0) + 1
    done = set()
    for mesh in document.get("meshes", []):
        for primitive in mesh.get("primitives", []):
            index = primitive.get("indices")
            if index is None or index in done or primitive.get("mode", 4) != 4:
                continue
            accessor = accessors[index]
            view_index = accessor.get("bufferView")
            dtype = INDEX_TYPES.get(accessor.get("componentType"))
            if view_index is None or dtype is None or users.get(view_index) != 1 or "sparse" in accessor:
                continue
            view = views[view_index]
            if view.get("buffer", 0) != 0 or view.get("byteStride") or accessor["count"] % 3:
                continue
            start = view.get("byteOffset", 0) + accessor.get("byteOffset", 0)
            count = accessor["count"]
            triangles = np.frombuffer(out, dtype, count, start).reshape(-1, 3).copy()
            rows = np.arange(len(triangles))[:, None]
            turn = (np.argmin(triangles, axis=1)[:, None] + np.arange(3)[None, :]) % 3
            triangles = triangles[rows, turn]
            triangles = triangles[np.lexsort(triangles.T[::-1])]
            out[start:start + triangles.nbytes] = triangles.tobytes()
            done.add(index)
    return bytes(out)


def make_glass_solid(document):
    """Blender's exporter writes KHR_materials_volume only when a material has a "glTF
    Material Output" node group with a Thickness; without it a transmissive material is
    a thin wall in glTF, which does not bend light. A Principled BSDF with transmission is
    solid glass in Blender (Cycles refracts it), so such materials get the volume
    extension with a thickness (photonfarm reads any thickness > 0 as a solid that
    refracts). Returns the names of the materials changed."""
    changed = []
    for material in document.get("materials", []):
        extensions = material.get("extensions", {})
        transmission = extensions.get("KHR_materials_transmission")
        if not transmission or transmission.get("transmissionFactor", 0) <= 0:
            continue
        if "KHR_materials_volume" in extensions:
            continue
        extensions["KHR_materials_volume"] = {"thicknessFactor": 1.0}
        material["extensions"] = extensions
        changed.append(material.get("name", "?"))
    if changed:
        used = document.setdefault("extensionsUsed", [])
        if "KHR_materials_volume" not in used:
            used.append("KHR_materials_volume")
    return changed


def camera_index(document, camera_object_name):
    """The glTF camera index of the node Blender exported for that camera object, or -1."""
    for node in document.get("nodes", []):
        if node.get("name") == camera_object_name and "camera" in node:
            return node["camera"]
    return -1


def has_animations(document):
    return bool(document.get("animations"))
