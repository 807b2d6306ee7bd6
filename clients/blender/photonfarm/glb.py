"""What the add-on reads and fixes in the .glb Blender's exporter wrote, without bpy:
the JSON chunk, the camera's index, whether it animates, and glass made solid."""

import json
import struct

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
