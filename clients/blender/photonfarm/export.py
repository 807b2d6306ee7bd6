"""The scene as photonfarm reads it best, written by Blender's own glTF exporter
(io_scene_gltf2): one .glb with cameras, punctual lights in the exporter's default
"Standard" (physical, photometric) unit mode, which photonfarm divides by 683 lm/W like
Blender's importer, emission strength (KHR_materials_emissive_strength), modifiers
applied, animations, only what renders. Then glass is made solid (glb.make_glass_solid)
and the triangles put in one order (glb.sort_triangles), so that the same scene gives
the same bytes in every Blender session.
Runs on Blender's main thread: the exporter uses bpy."""

import os

import bpy

from . import glb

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
        if obj.type == "LIGHT" and obj.data.type == "AREA" and not obj.hide_render:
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
    if missing:
        notes.append("this Blender's glTF exporter lacks the options " + ", ".join(missing) + " (its defaults used)")
    for name in glb.make_glass_solid(document):
        notes.append(f"material {name!r}: transmission exported as solid glass (KHR_materials_volume)")
    data = glb.join(document, glb.sort_triangles(document, binary))
    with open(path, "wb") as f:
        f.write(data)
    return data, document, notes
