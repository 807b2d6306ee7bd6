"""The scene as photonfarm reads it best, written by Blender's own glTF exporter
(io_scene_gltf2): one .glb with cameras, punctual lights in the exporter's default
"Standard" (physical, photometric) unit mode, which photonfarm divides by 683 lm/W like
Blender's importer, emission strength (KHR_materials_emissive_strength), modifiers
applied, animations, only what renders. Then each light's colour and intensity are set
from Blender's own data as Cycles renders it (lights.py: the exporter reads a light node
tree's Strength instead of the light's energy), glass is made solid
(glb.make_glass_solid), Cycles' light portals (area lights with Portal ticked, which the
exporter skips) are added as PHOTONFARM_light_portals quads (portals.py) and the
triangles put in one order (glb.sort_triangles), so that the same scene gives the same
bytes in every Blender session.
Runs on Blender's main thread: the exporter uses bpy."""

import os
import warnings

import bpy

from . import glb, lights, portals

EXPORT_OPTIONS = dict(
    export_format="GLB",
    use_active_scene=True,
    use_renderable=True,  # what the render sees, not what the viewport shows
    export_cameras=True,
    export_lights=True,
    export_import_convert_lighting_mode="SPEC",  # "Standard": the physical units
    export_apply=True,
    export_animations=True,
    export_yup=True,
    export_extras=False,
    export_draco_mesh_compression_enable=False,
)


def blender_warnings(scene):
    """What the exporter drops without a word, said before submitting."""
    notes = []
    for obj in scene.objects:
        if obj.type == "LIGHT" and obj.data.type == "AREA" and not obj.hide_render and not is_portal(obj.data):
            notes.append(f"area light {obj.name!r}: glTF has no area lights (the exporter skips it); "
                         "use an emissive plane")
    world = scene.world
    if world is not None and world.use_nodes:
        background = world.node_tree.nodes.get("Background")
        if background is not None:
            color = background.inputs["Color"].default_value
            strength = background.inputs["Strength"].default_value
            if strength > 0 and max(color[:3]) > 0:
                notes.append("the world's background light is not exported (glTF has no environment)")
    return notes


def is_portal(light):
    """Whether a bpy area light is a Cycles light portal (Light.cycles.is_portal)."""
    return light.type == "AREA" and bool(getattr(getattr(light, "cycles", None), "is_portal", False))


def light_portals(scene):
    """The scene's rendered Cycles portals as portals.Portal, in object-name order."""
    out = []
    for obj in sorted(scene.objects, key=lambda o: o.name):
        if obj.type != "LIGHT" or obj.hide_render or not is_portal(obj.data):
            continue
        light = obj.data
        matrix = [list(row) for row in obj.matrix_world]
        out.append(portals.Portal(obj.name, portals.area_light_corners(light.shape, light.size,
                                                                       getattr(light, "size_y", light.size),
                                                                       matrix)))
    return out


def _linked(socket):
    """The node (reroutes followed) whose output feeds socket and that output, or
    (None, None) when nothing does; muted links count as none, as in Cycles."""
    while True:
        links = [link for link in socket.links if not link.is_muted]
        if not links:
            return None, None
        node, output = links[0].from_node, links[0].from_socket
        if node.bl_idname != "NodeReroute":
            return node, output
        socket = node.inputs[0]


def _unlinked(node, *names):
    return all(_linked(node.inputs[name])[0] is None for name in names if name in node.inputs)


def light_nodes(light):
    """A light's node tree as Cycles reads it: (lights.Emission or None, what it does
    beyond a constant emission or None). Cycles uses the tree where use_nodes is on
    (Blender 4.2-5.0; from 5.1 every light has one); EEVEE ignores it."""
    tree = light.node_tree
    with warnings.catch_warnings():  # Blender 5 calls use_nodes deprecated, and keeps it True
        warnings.simplefilter("ignore", DeprecationWarning)
        uses_nodes = getattr(light, "use_nodes", True)
    if tree is None or not uses_nodes:
        return None, None
    outputs = [n for n in tree.nodes if n.bl_idname == "ShaderNodeOutputLight"]
    output = next((n for n in outputs if n.is_active_output), outputs[0] if outputs else None)
    if output is None:
        return None, "its node tree has no Light Output"
    node, _ = _linked(output.inputs["Surface"])
    if node is None:
        return None, "nothing feeds its Light Output"
    if node.bl_idname != "ShaderNodeEmission" or node.mute:
        return None, f"its Light Output is fed by {node.bl_label} {node.name!r}, not an Emission node"
    color_from, _ = _linked(node.inputs["Color"])
    if color_from is not None:
        return None, f"its Emission Color comes from {color_from.bl_label} {color_from.name!r}"
    strength = node.inputs["Strength"].default_value
    source, output_socket = _linked(node.inputs["Strength"])
    if source is not None:
        # Light Falloff's Quadratic output with Smooth 0 is its Strength: a punctual light
        # falls off quadratically already.
        constant = (source.bl_idname == "ShaderNodeLightFalloff" and output_socket.name == "Quadratic"
                    and not source.mute and _unlinked(source, "Strength", "Smooth")
                    and source.inputs["Smooth"].default_value == 0.0)
        if not constant:
            return None, f"its Emission Strength comes from {source.bl_label} {source.name!r}"
        strength = source.inputs["Strength"].default_value
    return lights.Emission(strength=float(strength), color=tuple(node.inputs["Color"].default_value)[:3]), None


def _area(light, matrix_world):
    try:
        return float(light.area(matrix_world=matrix_world))  # Blender 5.1 and later
    except TypeError:
        return float(light.area(world_matrix=matrix_world))  # Blender 5.0


def blender_light(light, obj):
    """(lights.BlenderLight of a bpy light shown by obj, a note or None)."""
    emission, trouble = light_nodes(light)
    color = tuple(light.color)
    if getattr(light, "use_temperature", False):
        color = tuple(c * t for c, t in zip(color, light.temperature_color))
    area = 1.0
    if not getattr(light, "normalize", True) and obj is not None:
        area = _area(light, obj.matrix_world)
    data = lights.BlenderLight(type=light.type, energy=float(light.energy), color=color,
                               exposure=float(getattr(light, "exposure", 0.0)), area=area, emission=emission,
                               spot_size=float(getattr(light, "spot_size", 0.0)),
                               spot_blend=float(getattr(light, "spot_blend", 0.0)))
    note = None
    if trouble:
        note = (f"light {light.name!r}: {trouble}, which glTF cannot carry: exported with its energy and "
                "colour alone (Cycles renders it otherwise)")
    return data, note


def correct_lights(scene, document, mode):
    """Sets every exported light's colour and intensity (lights.correct) from the Blender
    light of its name; returns the notes: node trees that do more than a constant
    emission, and each intensity that the exporter wrote otherwise."""
    shown = {}
    for obj in scene.objects:
        if obj.type == "LIGHT":
            shown.setdefault(obj.data.name, obj)
    exported = document.get("extensions", {}).get("KHR_lights_punctual", {}).get("lights", [])
    found, notes = {}, []
    for gltf in exported:
        light = bpy.data.lights.get(gltf.get("name", ""))
        if light is None or light.type not in lights.GLTF_TYPES:
            notes.append(f"light {gltf.get('name')!r}: no Blender light of that name; exported as the exporter wrote it")
            continue
        found[light.name], note = blender_light(light, shown.get(light.name))
        if note:
            notes.append(note)
    unit = {"directional": "lx", "point": "cd", "spot": "cd"} if mode == "SPEC" else {}
    for name, before, after in lights.correct(document, found, mode):
        if abs(before - after) > 1e-4 * max(abs(after), 1e-9):
            kind = next(g["type"] for g in exported if g.get("name") == name)
            notes.append(f"light {name!r}: {after:.6g} {unit.get(kind, '')} as Cycles renders it "
                         f"(Blender's exporter wrote {before:.6g})".replace("  ", " "))
    return notes


def export_scene(scene, path):
    """Writes the scene's .glb to path; returns (its bytes, the glTF document, notes)."""
    os.makedirs(os.path.dirname(path), exist_ok=True)
    raw_path = path + ".exported.glb"
    # Options a later exporter renamed or dropped are left out (and said), not fatal.
    known = bpy.ops.export_scene.gltf.get_rna_type().properties.keys()
    options = {k: v for k, v in EXPORT_OPTIONS.items() if k in known}
    missing = sorted(set(EXPORT_OPTIONS) - set(options))
    result = bpy.ops.export_scene.gltf(filepath=raw_path, **options)
    if "FINISHED" not in result:
        raise RuntimeError(f"Blender's glTF exporter did not finish ({result})")
    with open(raw_path, "rb") as f:
        document, binary = glb.split(f.read())
    os.remove(raw_path)
    notes = blender_warnings(scene)
    notes += correct_lights(scene, document, options.get("export_import_convert_lighting_mode", "SPEC"))
    if missing:
        notes.append("this Blender's glTF exporter lacks the options " + ", ".join(missing) + " (its defaults used)")
    for name in glb.make_glass_solid(document):
        notes.append(f"material {name!r}: transmission exported as solid glass (KHR_materials_volume)")
    quads = light_portals(scene)
    binary = portals.add_portals(document, binary, quads)
    for portal in quads:
        notes.append(f"light portal {portal.name!r}: exported as a PHOTONFARM_light_portals window; the suns' "
                     "photons enter through the portals alone (docs/light_portals.md)")
    data = glb.join(document, glb.sort_triangles(document, binary))
    with open(path, "wb") as f:
        f.write(data)
    return data, document, notes
