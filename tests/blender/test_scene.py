"""The test scenes, built with bpy the way an artist would. build(), the shot: a box of
diffuse walls lit by two emissive panels and a small point light, a glass sphere, a
metal sphere and a cube that moves over frames 1 to 3, seen by one camera.
build_lights(): a floor under a sun, a point and a spot light with node trees
(Blender.LightsMatchCycles). Small on purpose (tests/blender). Run as a script, it saves
either to a .blend from a Blender session of its own:
    python test_scene.py shot|lights OUT.blend"""

import math

import bpy

FRAME_START, FRAME_END, FPS = 1, 3, 24


def material(name, color, metallic=0.0, roughness=0.5, transmission=0.0, ior=1.5,
             emission=None, strength=0.0):
    m = bpy.data.materials.new(name)
    m.use_nodes = True
    bsdf = m.node_tree.nodes["Principled BSDF"]
    bsdf.inputs["Base Color"].default_value = (*color, 1.0)
    bsdf.inputs["Metallic"].default_value = metallic
    bsdf.inputs["Roughness"].default_value = roughness
    bsdf.inputs["Transmission Weight"].default_value = transmission
    bsdf.inputs["IOR"].default_value = ior
    if emission is not None:
        bsdf.inputs["Emission Color"].default_value = (*emission, 1.0)
        bsdf.inputs["Emission Strength"].default_value = strength
    return m


def add(obj, mat):
    obj.data.materials.append(mat)
    return obj


def plane(name, location, rotation, size, mat):
    bpy.ops.mesh.primitive_plane_add(size=size, location=location, rotation=rotation)
    obj = bpy.context.active_object
    obj.name = name
    return add(obj, mat)


def build():
    """Replaces the open file's contents with the test scene; returns the scene."""
    bpy.ops.wm.read_factory_settings(use_empty=True)
    scene = bpy.context.scene
    white = material("white", (0.75, 0.75, 0.75), roughness=0.9)
    red = material("red", (0.7, 0.1, 0.1), roughness=0.9)
    green = material("green", (0.1, 0.6, 0.15), roughness=0.9)
    glass = material("glass", (1.0, 1.0, 1.0), roughness=0.0, transmission=1.0, ior=1.5)
    metal = material("gold", (1.0, 0.78, 0.34), metallic=1.0, roughness=0.05)
    panel = material("panel", (1.0, 1.0, 1.0), emission=(1.0, 0.9, 0.8), strength=6.0)
    blue = material("blue", (0.2, 0.3, 0.8), roughness=0.6)

    # The box (Blender is Z up): floor, ceiling, back, left (red) and right (green).
    plane("floor", (0, 0, 0), (0, 0, 0), 4, white)
    plane("ceiling", (0, 0, 4), (math.pi, 0, 0), 4, white)
    plane("back", (0, 2, 2), (math.pi / 2, 0, 0), 4, white)
    plane("left", (-2, 0, 2), (0, math.pi / 2, 0), 4, red)
    plane("right", (2, 0, 2), (0, -math.pi / 2, 0), 4, green)
    # Two emissive panels just under the ceiling, facing down.
    plane("panel.left", (-0.8, 0.3, 3.98), (math.pi, 0, 0), 0.8, panel)
    plane("panel.right", (0.8, 0.3, 3.98), (math.pi, 0, 0), 0.8, panel)

    bpy.ops.mesh.primitive_uv_sphere_add(radius=0.6, location=(-0.8, 0.4, 0.6), segments=24, ring_count=12)
    add(bpy.context.active_object, glass).name = "glass.sphere"
    bpy.ops.mesh.primitive_uv_sphere_add(radius=0.5, location=(0.9, 0.8, 0.5), segments=24, ring_count=12)
    add(bpy.context.active_object, metal).name = "gold.sphere"

    # The animated object: a cube sliding across the floor, keyed on every frame.
    bpy.ops.mesh.primitive_cube_add(size=0.5, location=(0.0, -0.6, 0.25))
    cube = add(bpy.context.active_object, blue)
    cube.name = "moving.cube"
    scene.frame_start, scene.frame_end = FRAME_START, FRAME_END
    scene.render.fps, scene.render.fps_base = FPS, 1.0
    for frame, x in ((FRAME_START, -0.6), (FRAME_END, 0.6)):
        cube.location.x = x
        cube.keyframe_insert("location", frame=frame)

    bpy.ops.object.light_add(type="POINT", location=(0.0, -1.0, 3.0))
    bpy.context.active_object.data.energy = 20.0  # watts; the exporter writes candela

    bpy.ops.object.camera_add(location=(0.0, -7.0, 2.0), rotation=(math.pi / 2, 0.0, 0.0))
    camera = bpy.context.active_object
    camera.data.lens_unit = "FOV"
    camera.data.angle = math.radians(50)
    scene.camera = camera

    scene.render.resolution_x, scene.render.resolution_y = 64, 48
    scene.render.resolution_percentage = 100
    scene.frame_set(FRAME_START)
    return scene


# The lights scene (Blender.LightsMatchCycles): a grey Lambertian floor seen from above,
# lit by a sun, a point and a spot light, each with a node tree (Blender 4.2 and 5.0 make
# one on use_nodes; from 5.1 every light has one) that the exporter misreads: the sun's
# Emission Strength 1 (the exporter writes Strength x 683 lx, not energy x Strength), the
# point's Emission Strength and Color, the spot's Light Falloff (Quadratic) into the
# Emission Strength. Point and spot have radius 0 and no camera visibility, so that only
# the floor is seen; Cycles renders it, with a black world.
LIGHTS = {  # name: (type, energy, colour, location, rotation)
    "sun": ("SUN", 2.0, (1.0, 0.95, 0.9), (0.0, 0.0, 5.0), (math.radians(30), 0.0, math.radians(20))),
    "point": ("POINT", 60.0, (0.9, 0.95, 1.0), (0.6, 0.3, 2.5), (0.0, 0.0, 0.0)),
    "spot": ("SPOT", 80.0, (1.0, 1.0, 1.0), (-0.3, -0.2, 3.0), (math.radians(8), 0.0, 0.0)),
}


def emission_node(light):
    if light.node_tree is None:
        light.use_nodes = True  # a node tree where the Blender makes none itself (4.2, 5.0)
    return next(n for n in light.node_tree.nodes if n.bl_idname == "ShaderNodeEmission")


def build_lights(samples=16):
    bpy.ops.wm.read_factory_settings(use_empty=True)
    scene = bpy.context.scene
    floor = material("floor", (0.8, 0.8, 0.8), roughness=1.0)
    floor.node_tree.nodes["Principled BSDF"].inputs["Specular IOR Level"].default_value = 0.0  # Lambertian
    plane("floor", (0, 0, 0), (0, 0, 0), 12, floor)
    for name, (kind, energy, color, location, rotation) in LIGHTS.items():
        bpy.ops.object.light_add(type=kind, location=location, rotation=rotation)
        obj = bpy.context.active_object
        obj.name = obj.data.name = name
        light = obj.data
        light.energy, light.color = energy, color
        if kind != "SUN":
            light.shadow_soft_size = 0.0
            obj.visible_camera = False
        emission = emission_node(light)
        if kind == "POINT":
            emission.inputs["Strength"].default_value = 1.5
            emission.inputs["Color"].default_value = (1.0, 0.8, 0.6, 1.0)
        elif kind == "SPOT":
            light.spot_size, light.spot_blend = math.radians(50), 0.15
            emission.inputs["Color"].default_value = (0.7, 0.85, 1.0, 1.0)
            falloff = light.node_tree.nodes.new("ShaderNodeLightFalloff")
            falloff.inputs["Strength"].default_value = 2.0
            light.node_tree.links.new(falloff.outputs["Quadratic"], emission.inputs["Strength"])
    bpy.ops.object.camera_add(location=(0.0, 0.0, 6.0), rotation=(0.0, 0.0, 0.0))
    camera = bpy.context.active_object
    camera.data.lens_unit = "FOV"
    camera.data.angle = math.radians(50)
    scene.camera = camera
    world = bpy.data.worlds.new("black")
    world.use_nodes = True
    world.node_tree.nodes["Background"].inputs["Strength"].default_value = 0.0
    scene.world = world
    scene.render.engine = "CYCLES"
    scene.cycles.device = "CPU"
    scene.cycles.samples = samples  # photonfarm's passes follow them
    scene.cycles.use_adaptive_sampling = False
    scene.cycles.use_denoising = False
    scene.render.resolution_x, scene.render.resolution_y = 64, 48
    scene.render.resolution_percentage = 100
    return scene


if __name__ == "__main__":
    # A .blend saved by a Blender session of its own, as artists' files arrive:
    #   python test_scene.py shot|lights OUT.blend
    import sys
    what, out = sys.argv[1:3]
    (build if what == "shot" else build_lights)()
    result = bpy.ops.wm.save_as_mainfile(filepath=out)
    sys.stdout.flush()
    import os
    os._exit(0 if result == {"FINISHED"} else 1)
