#!/usr/bin/env python3
"""Writes photonfarm's test scenes (glTF 2.0) into scenes/, and the fuzzer's seed
corpus into tests/fuzz/corpus/.

Python 3 standard library only. Deterministic: rerunning it rewrites every file byte
for byte (no timestamps, no dict-order or float-printing surprises, PNGs stored with
uncompressed deflate blocks so zlib's version does not matter).

Usage: python3 scenes/generate.py        (from anywhere)
       python3 scenes/generate.py --heavy OUT.glb [--triangles N] [--spheres S] [--materials M]
           the heavy scene (issue 17), not kept in scenes/: N triangles (2 000 000) of
           S instances (64) of one sphere mesh in M materials (16), heavy_spheres.py

Conventions: metres, +Y up, cameras look down their local -Z. Materials always state
metallicFactor (glTF's default is 1, a metal) and roughnessFactor. Analytic
parameters of a scene are in its glTF scene object's "extras".
"""

import math
import os
import sys

sys.dont_write_bytecode = True  # keep scenes/ free of __pycache__
from gltf_writer import CLAMP_TO_EDGE, Gltf, png_rgb, write
from shapes import Geometry, tidy, tidy_list, axis_quaternion, look_at_quaternion, ring_band, unit_cube, uv_sphere

HERE = os.path.dirname(os.path.abspath(__file__))
CORPUS = os.path.join(HERE, "..", "tests", "fuzz", "corpus")

# ---- the scenes -----------------------------------------------------------------------

WHITE = (0.73, 0.73, 0.73)
RED = (0.63, 0.065, 0.05)
GREEN = (0.14, 0.45, 0.091)
GOLD = (1.0, 0.766, 0.336)  # glTF sample models' gold baseColor (linear)
CEILING_LIGHT_Y = 1.98  # 2 cm below the ceiling, so the two never touch


def cornell_room(g, light_strength=15.0):
    """Walls of a 2 m box (x, z in [-1, 1], y in [0, 2]) open towards +z, a 0.5 m
    square light facing down under the ceiling, and a camera looking in from +z.
    Returns the room node (walls and light are its children)."""
    white = g.material("white", WHITE, lambertian=True)
    red = g.material("red", RED, lambertian=True)
    green = g.material("green", GREEN, lambertian=True)
    light = g.material("light", (0.78, 0.78, 0.78), emission=(1.0, 1.0, 1.0),
                       strength=light_strength, lambertian=True)
    shell = Geometry()
    shell.quad((-1, 0, 1), (2, 0, 0), (0, 0, -2))   # floor, facing +y
    shell.quad((-1, 2, -1), (2, 0, 0), (0, 0, 2))   # ceiling, facing -y
    shell.quad((-1, 0, -1), (2, 0, 0), (0, 2, 0))   # back wall, facing +z
    left = Geometry().quad((-1, 0, 1), (0, 0, -2), (0, 2, 0))   # facing +x
    right = Geometry().quad((1, 0, -1), (0, 0, 2), (0, 2, 0))   # facing -x
    lamp = Geometry().quad((-0.25, CEILING_LIGHT_Y, -0.25), (0.5, 0, 0), (0, 0, 0.5))
    walls = g.mesh("walls", [g.primitive(shell, white), g.primitive(left, red),
                             g.primitive(right, green)])
    lamp_mesh = g.mesh("ceiling_light", [g.primitive(lamp, light)])
    children = [g.node("walls", root=False, mesh=walls),
                g.node("ceiling_light", root=False, mesh=lamp_mesh)]
    g.node("camera", camera=g.camera("front", 0.6911), translation=(0.0, 1.0, 3.9))
    return children


def cornell_box():
    g = Gltf("Cornell box: red left wall, green right wall, two white boxes, area light")
    children = cornell_room(g)
    white = 0  # the room's first material
    box = g.mesh("box", [g.primitive(unit_cube(), white)])
    children.append(g.node("tall_box", root=False, mesh=box, translation=(-0.35, 0.6, -0.3),
                           rotation=axis_quaternion((0, 1, 0), 17.0), scale=(0.6, 1.2, 0.6)))
    children.append(g.node("short_box", root=False, mesh=box, translation=(0.35, 0.3, 0.35),
                           rotation=axis_quaternion((0, 1, 0), -17.0), scale=(0.6, 0.6, 0.6)))
    g.node("cornell_box", children=children)
    return g


def far_cornell_box(t):
    """The Cornell box, camera included, under one root node that places it at survey
    coordinates (t, t/2, -t), as CAD, BIM and GIS exports do (issue 20)."""
    g = cornell_box()
    roots = g.doc["scenes"][0]["nodes"]
    g.doc["scenes"][0]["nodes"] = []
    g.node("survey_offset", translation=(t, t / 2, -t), children=roots)
    g.doc["scenes"][0]["extras"] = {"translation": tidy_list((t, t / 2, -t))}
    return g


FAR_ROOM_OFFSET = (-1.0e5, 0.0, 0.0)


def two_rooms_far():
    """The Cornell box with the camera in it, and a second, unlit copy of its walls and
    boxes 1e5 m away along -x (outside the view): a scene whose extent float32 cannot
    resolve at the camera, however it is centred."""
    g = cornell_box()
    near = g.doc["nodes"][g.doc["scenes"][0]["nodes"][1]]["children"]
    far = [i for i in near if g.doc["nodes"][i]["name"] != "ceiling_light"]
    g.node("far_room", translation=FAR_ROOM_OFFSET, children=far)
    g.doc["scenes"][0]["extras"] = {"farRoomOffset": tidy_list(FAR_ROOM_OFFSET)}
    return g


def glass_mirror_box():
    g = Gltf("Cornell box with a solid glass sphere and a mirror sphere")
    children = cornell_room(g)
    glass = g.material("glass", (1.0, 1.0, 1.0), roughness=0.0, transmission=1.0, ior=1.5,
                       thickness=1.0)
    mirror = g.material("mirror", (0.95, 0.95, 0.95), metallic=1.0, roughness=0.0)
    sphere = uv_sphere()
    glass_mesh = g.mesh("glass_sphere", [g.primitive(sphere, glass)])
    mirror_mesh = g.mesh("mirror_sphere", [g.primitive(sphere, mirror)])
    children.append(g.node("glass_sphere", root=False, mesh=glass_mesh,
                           translation=(-0.45, 0.401, -0.25), scale=(0.4, 0.4, 0.4)))
    children.append(g.node("mirror_sphere", root=False, mesh=mirror_mesh,
                           translation=(0.45, 0.401, 0.3), scale=(0.4, 0.4, 0.4)))
    g.node("glass_mirror_box", children=children)
    return g


def rough_materials():
    """The Cornell room with glTF's metallic-roughness materials: a rough gold sphere
    (metallic 1, roughness 0.35) and a red plastic sphere (roughness 0.3, glTF's
    default dielectric layer: ior 1.5, no KHR_materials_specular)."""
    g = Gltf("Cornell box with a rough gold sphere and a red plastic sphere")
    children = cornell_room(g)
    gold = g.material("rough_gold", GOLD, metallic=1.0, roughness=0.35)
    plastic = g.material("red_plastic", (0.8, 0.05, 0.05), roughness=0.3)
    sphere = uv_sphere()
    gold_mesh = g.mesh("gold_sphere", [g.primitive(sphere, gold)])
    plastic_mesh = g.mesh("plastic_sphere", [g.primitive(sphere, plastic)])
    children.append(g.node("gold_sphere", root=False, mesh=gold_mesh,
                           translation=(-0.45, 0.401, -0.25), scale=(0.4, 0.4, 0.4)))
    children.append(g.node("plastic_sphere", root=False, mesh=plastic_mesh,
                           translation=(0.45, 0.401, 0.3), scale=(0.4, 0.4, 0.4)))
    g.node("rough_materials", children=children)
    return g


def caustic_ring():
    g = Gltf("Point light, white plane, glass sphere and a mirror ring (cardioid caustic)")
    white = g.material("white_plane", (0.8, 0.8, 0.8), lambertian=True)
    glass = g.material("glass", (1.0, 1.0, 1.0), roughness=0.0, transmission=1.0, ior=1.5,
                       thickness=1.0)
    metal = g.material("ring_metal", (0.95, 0.93, 0.88), metallic=1.0, roughness=0.0)
    plane = Geometry().quad((-2, 0, 2), (4, 0, 0), (0, 0, -4))
    g.node("plane", mesh=g.mesh("plane", [g.primitive(plane, white)]))
    g.node("ring", mesh=g.mesh("ring", [g.primitive(ring_band(), metal)]),
           translation=(0.0, 0.001, 0.0))
    g.node("glass_sphere", mesh=g.mesh("glass_sphere", [g.primitive(uv_sphere(), glass)]),
           translation=(-1.1, 0.301, 0.3), scale=(0.3, 0.3, 0.3))
    # 13660 cd / 683 lm/W = 20 W/sr, low over the +z side so light grazes into the ring.
    g.node("point_light", light=g.point_light("point", 13660.0), translation=(0.0, 1.2, 3.0))
    eye = (0.0, 2.6, 2.6)
    g.node("camera", camera=g.camera("above", 0.8), translation=eye,
           rotation=look_at_quaternion(eye, (0.0, 0.0, 0.0)))
    return g


def spot_table():
    """A glass sphere and a small mirror ring on a table top lit by a spot light (issue 27's
    second caustic scene): the table top is one zero-thickness quad floating 0.75 m over
    the floor, so the floor in its shadow must stay dark (no light through the top), the
    sphere focuses a sharp caustic on the top, the ring draws its cardioid there, and the
    spot's blend gives the floor a soft-edged pool; a back wall closes the view."""
    g = Gltf("Spot light over a table top with a glass sphere and a mirror ring")
    floor_m = g.material("floor", (0.55, 0.55, 0.55), lambertian=True)
    wall_m = g.material("wall", (0.7, 0.68, 0.64), lambertian=True)
    top_m = g.material("table_top", (0.75, 0.6, 0.45), lambertian=True)
    glass = g.material("glass", (1.0, 1.0, 1.0), roughness=0.0, transmission=1.0, ior=1.5,
                       thickness=1.0)
    metal = g.material("ring_metal", (0.95, 0.93, 0.88), metallic=1.0, roughness=0.0)
    floor = Geometry().quad((-3, 0, 3), (6, 0, 0), (0, 0, -6))        # facing +y
    wall = Geometry().quad((-3, 0, -1.5), (6, 0, 0), (0, 3, 0))       # facing +z
    top = Geometry().quad((-0.8, 0.75, 0.5), (1.6, 0, 0), (0, 0, -1.0))  # facing +y
    g.node("room", mesh=g.mesh("room", [g.primitive(floor, floor_m), g.primitive(wall, wall_m)]))
    g.node("table_top", mesh=g.mesh("table_top", [g.primitive(top, top_m)]))
    g.node("glass_sphere", mesh=g.mesh("glass_sphere", [g.primitive(uv_sphere(), glass)]),
           translation=(-0.3, 0.951, 0.05), scale=(0.2, 0.2, 0.2))
    g.node("ring", mesh=g.mesh("ring", [g.primitive(ring_band(inner=0.22, thickness=0.01, height=0.1), metal)]),
           translation=(0.35, 0.751, 0.0))
    # 6830 cd / 683 lm/W = 10 W/sr; glTF spots shine down their local -Z.
    spot = (0.7, 2.2, -0.9)
    g.node("spot_light", light=g.light({"name": "spot", "type": "spot", "intensity": 6830.0,
                                         "spot": {"innerConeAngle": 0.5, "outerConeAngle": 0.52}}),
           translation=spot, rotation=look_at_quaternion(spot, (0.0, 0.75, 0.0)))
    eye = (0.2, 1.9, 2.6)
    g.node("camera", camera=g.camera("view", 0.75), translation=eye,
           rotation=look_at_quaternion(eye, (0.0, 0.55, 0.0)))
    return g


SUN_DIRECTION = (-1.0, -0.75, 0.15)  # the way sunlight travels, into the window


def sun_room(portal=False):
    """The classic photon-mapping interior (issue 32): a closed room of zero-thickness
    walls (x in [-2, 2], y in [0, 2.6], z in [-2.5, 2.5]) lit only by a directional sun
    through a 1 x 1 m window in the +x wall, a solid glass sphere standing in the beam
    (its caustic falls on the floor behind it) and a block; the camera stands inside.
    Nearly every pixel sees only light that came through the window, and a photon
    emitted over the scene's bounding disc enters it with a probability of a few
    percent: the rest light the outside of the walls.
    portal=True marks the window as a PHOTONFARM_light_portals portal for the sun
    (docs/light_portals.md): the same scene, its photons all through the window."""
    g = Gltf("Sun through a window into a closed room, glass sphere in the beam" +
             (", the window a light portal" if portal else ""))
    walls = g.material("room_walls", (0.7, 0.7, 0.7), lambertian=True)
    floor_m = g.material("room_floor", (0.6, 0.55, 0.5), lambertian=True)
    block_m = g.material("block", (0.45, 0.55, 0.7), lambertian=True)
    glass = g.material("glass", (1.0, 1.0, 1.0), roughness=0.0, transmission=1.0, ior=1.5,
                       thickness=1.0)
    shell = Geometry()
    shell.quad((-2, 2.6, -2.5), (4, 0, 0), (0, 0, 5))     # ceiling, facing -y
    shell.quad((-2, 0, -2.5), (4, 0, 0), (0, 2.6, 0))     # back wall, facing +z
    shell.quad((2, 0, 2.5), (-4, 0, 0), (0, 2.6, 0))      # front wall, facing -z
    shell.quad((-2, 0, 2.5), (0, 0, -5), (0, 2.6, 0))     # left wall, facing +x
    # The +x wall, facing -x, around the window (z in [-0.5, 0.5], y in [1.1, 2.1]).
    shell.quad((2, 0, -2.5), (0, 0, 5), (0, 1.1, 0))
    shell.quad((2, 2.1, -2.5), (0, 0, 5), (0, 0.5, 0))
    shell.quad((2, 1.1, -2.5), (0, 0, 2), (0, 1, 0))
    shell.quad((2, 1.1, 0.5), (0, 0, 2), (0, 1, 0))
    floor = Geometry().quad((-2, 0, 2.5), (4, 0, 0), (0, 0, -5))  # facing +y
    g.node("room", mesh=g.mesh("room", [g.primitive(shell, walls), g.primitive(floor, floor_m)]))
    g.node("block", mesh=g.mesh("block", [g.primitive(unit_cube(), block_m)]),
           translation=(-1.0, 0.35, -1.2), scale=(0.7, 0.7, 0.7))
    g.node("glass_sphere", mesh=g.mesh("glass_sphere", [g.primitive(uv_sphere(), glass)]),
           translation=(0.3, 0.301, 0.25), scale=(0.3, 0.3, 0.3))
    # 2732 lx / 683 lm/W = 4 W/m^2 of sunlight; the light shines down its local -Z.
    g.node("sun", light=g.light({"name": "sun", "type": "directional", "intensity": 2732.0}),
           rotation=look_at_quaternion((0.0, 0.0, 0.0), SUN_DIRECTION))
    if portal:
        # The window's quad (it marks the opening and is not rendered), light 0 the sun.
        window = Geometry().quad((2, 1.1, -0.5), (0, 0, 1), (0, 1, 0))
        g.node("window_portal", mesh=g.mesh("window_portal", [g.primitive(window, walls)]),
               extensions={"PHOTONFARM_light_portals": {"portal": 0}})
        g.root_extensions["PHOTONFARM_light_portals"] = {"portals": [{"name": "window", "lights": [0]}]}
    eye = (-1.7, 1.4, 2.2)
    g.node("camera", camera=g.camera("inside", 1.0), translation=eye,
           rotation=look_at_quaternion(eye, (0.2, 0.4, -0.2)))
    g.extras({"sunIrradiance": 4.0, "windowX": 2.0, "windowYMin": 1.1, "windowYMax": 2.1,
              "windowZMin": -0.5, "windowZMax": 0.5})
    return g


def furnace():
    albedo, emission_factor, strength = 0.5, 0.5, 2.0
    e = emission_factor * strength
    g = Gltf("Furnace: closed diffuse emitting sphere seen from inside; L = e / (1 - a)")
    m = g.material("furnace_wall", (albedo,) * 3, emission=(emission_factor,) * 3,
                   strength=strength, double_sided=True, lambertian=True)
    g.node("sphere", mesh=g.mesh("sphere", [g.primitive(uv_sphere(inward=True), m)]))
    g.node("camera", camera=g.camera("centre", 1.2))
    g.extras({"albedo": albedo, "emission": e, "expectedRadiance": e / (1.0 - albedo)})
    return g


def point_over_plane():
    albedo, height = 0.8, 1.0
    watts_per_sr = math.pi * height * height / albedo   # makes the expected radiance 1
    candela = watts_per_sr * 683.0
    g = Gltf("Point light of I cd at height d over a Lambertian plane of albedo rho")
    m = g.material("plane", (albedo,) * 3, lambertian=True)
    plane = Geometry().quad((-10, 0, 10), (20, 0, 0), (0, 0, -20))
    g.node("plane", mesh=g.mesh("plane", [g.primitive(plane, m)]))
    g.node("point_light", light=g.point_light("point", candela), translation=(0.0, height, 0.0))
    g.node("camera", camera=g.camera("down", 0.3), translation=(0.0, 3.0, 0.0),
           rotation=axis_quaternion((1, 0, 0), -90.0))
    g.extras({"intensityCandela": candela, "intensityWattsPerSr": candela / 683.0,
              "height": height, "albedo": albedo,
              "expectedRadiance": albedo * (candela / 683.0) / (math.pi * height * height)})
    return g


RIPPLES = 8        # normal-map ripples across the tile
RIPPLE_SLOPE = 0.5  # their largest slope dh/du (27 degrees of tilt)
CARD_CELLS = 4     # the alpha card's checker: CARD_CELLS x CARD_CELLS cells, every other cut out


def ripple_normal_png():
    """Tangent-space normals of h(u) = a sin(2 pi k u): n ~ (-h'(u), 0, 1), 64 x 8."""
    def pixel(x, y):
        slope = RIPPLE_SLOPE * math.cos(2 * math.pi * RIPPLES * (x + 0.5) / 64)
        n = (-slope, 0.0, 1.0)
        length = math.sqrt(sum(c * c for c in n))
        return tuple(int(round((c / length * 0.5 + 0.5) * 255)) for c in n)
    return png_rgb(64, 8, pixel)


def card_png():
    """RGBA checker: opaque light grey cells and fully transparent ones."""
    def pixel(x, y):
        solid = (x * CARD_CELLS // 32 + y * CARD_CELLS // 32) % 2 == 0
        return (230, 230, 230, 255 if solid else 0)
    return png_rgb(32, 32, pixel, alpha=True)


def mapped_materials():
    """The Cornell room with what issue 13 added beyond the BRDF: a rough glass sphere
    (transmission 1, roughness 0.2, KHR_materials_volume), a white floor tile with a
    rippled normalTexture (no TANGENT: the loader generates them) and an alphaMode MASK
    card with a checker of cut-out cells casting a checkered shadow."""
    g = Gltf("Cornell box with rough glass, a normal-mapped tile and an alpha-masked card")
    children = cornell_room(g)
    glass = g.material("rough_glass", (1.0, 1.0, 1.0), roughness=0.2, transmission=1.0, ior=1.5,
                       thickness=1.0)
    ripples = g.texture_png("ripples", "mapped_materials_ripples.png", ripple_normal_png())
    tile = g.material("rippled_tile", WHITE, lambertian=True)
    g.doc["materials"][tile]["normalTexture"] = {"index": ripples, "scale": 1.0}
    checker = g.texture_png("card", "mapped_materials_card.png", card_png())
    card = g.material("checker_card", (1.0, 1.0, 1.0), texture=checker, lambertian=True,
                      double_sided=True)
    g.doc["materials"][card]["alphaMode"] = "MASK"
    g.doc["materials"][card]["alphaCutoff"] = 0.5
    sphere = uv_sphere()
    children.append(g.node("glass_sphere", root=False, mesh=g.mesh("glass_sphere", [g.primitive(sphere, glass)]),
                           translation=(-0.45, 0.401, -0.25), scale=(0.4, 0.4, 0.4)))
    tile_geometry = Geometry().quad((0.0, 0.002, 0.9), (0.9, 0, 0), (0, 0, -0.9))
    children.append(g.node("rippled_tile", root=False,
                           mesh=g.mesh("rippled_tile", [g.primitive(tile_geometry, tile, uvs=True)])))
    card_geometry = Geometry().quad((0.15, 0.3, 0.45), (0.6, 0, 0), (0, 0.6, 0))
    children.append(g.node("checker_card", root=False,
                           mesh=g.mesh("checker_card", [g.primitive(card_geometry, card, uvs=True)])))
    g.node("mapped_materials", children=children)
    g.extras({"ripples": RIPPLES, "rippleSlope": RIPPLE_SLOPE, "cardCells": CARD_CELLS})
    write(os.path.join(HERE, "mapped_materials_ripples.png"), ripple_normal_png())
    write(os.path.join(HERE, "mapped_materials_card.png"), card_png())
    return g


CHECKER_DARK = (128, 64, 32)     # texel (0, 0): sRGB, decodes to about (0.216, 0.051, 0.014)
CHECKER_LIGHT = (230, 230, 230)


def checker_png():
    return png_rgb(64, 64, lambda x, y: CHECKER_DARK if (x // 8 + y // 8) % 2 == 0 else CHECKER_LIGHT)


def textured_plane(embed=False):
    g = Gltf("A checker-textured quad under an area light")
    texture = g.texture_png("checker", "textured_plane_checker.png", checker_png(), embed)
    m = g.material("checker", (1.0, 1.0, 1.0), texture=texture, lambertian=True)
    light = g.material("light", (0.78, 0.78, 0.78), emission=(1.0, 1.0, 1.0), strength=10.0,
                       lambertian=True)
    plane = Geometry().quad((-1, 0, 1), (2, 0, 0), (0, 0, -2), uv_scale=2.0)
    lamp = Geometry().quad((-0.3, 1.5, -0.3), (0.6, 0, 0), (0, 0, 0.6))
    g.node("plane", mesh=g.mesh("plane", [g.primitive(plane, m, uvs=True)]))
    g.node("light", mesh=g.mesh("light", [g.primitive(lamp, light)]))
    eye = (0.0, 2.2, 2.2)
    g.node("camera", camera=g.camera("above", 0.8), translation=eye,
           rotation=look_at_quaternion(eye, (0.0, 0.0, 0.0)))
    return g


def thin_glass():
    g = Gltf("A thin-walled glass pane in front of a blue wall")
    white = g.material("floor", (0.73, 0.73, 0.73), lambertian=True)
    blue = g.material("blue_wall", (0.15, 0.25, 0.7), lambertian=True)
    pane = g.material("thin_glass", (1.0, 1.0, 1.0), roughness=0.0, transmission=1.0, ior=1.5,
                      double_sided=True)
    light = g.material("light", (0.78, 0.78, 0.78), emission=(1.0, 1.0, 1.0), strength=8.0,
                       lambertian=True)
    floor = Geometry().quad((-2, 0, 2), (4, 0, 0), (0, 0, -4))
    wall = Geometry().quad((-2, 0, -1), (4, 0, 0), (0, 2.5, 0))
    glass = Geometry().quad((-0.5, 0.1, 0.0), (1.0, 0, 0), (0, 1.2, 0))
    lamp = Geometry().quad((-0.5, 2.5, -0.5), (1.0, 0, 0), (0, 0, 1.0))
    g.node("room", mesh=g.mesh("room", [g.primitive(floor, white), g.primitive(wall, blue)]))
    g.node("pane", mesh=g.mesh("pane", [g.primitive(glass, pane)]))
    g.node("light", mesh=g.mesh("light", [g.primitive(lamp, light)]))
    eye = (0.0, 0.8, 3.5)
    g.node("camera", camera=g.camera("front", 0.7), translation=eye,
           rotation=look_at_quaternion(eye, (0.0, 0.6, 0.0)))
    return g


ANIMATION = {  # animated_box: keyframes at 0 and DURATION s
    "duration": 2.0,
    "boxFrom": [-0.4, 0.3, 0.2], "boxTo": [0.4, 0.3, -0.2],          # LINEAR
    "boxTurnDegrees": 90.0,                                          # LINEAR (slerp) about +y
    "cameraFrom": [0.0, 1.0, 3.9], "cameraTo": [0.0, 1.0, 3.0],      # CUBICSPLINE, zero tangents
}


def animated_box():
    """Frames of an animation: the Cornell room with a box that slides and turns and a
    camera that dollies in, easing in and out."""
    a = ANIMATION
    g = Gltf("Cornell room with an animated box and camera")
    children = cornell_room(g)
    camera = next(i for i, n in enumerate(g.doc["nodes"]) if n["name"] == "camera")
    box = g.mesh("box", [g.primitive(unit_cube(), 0)])
    moving = g.node("moving_box", root=False, mesh=box, translation=a["boxFrom"],
                    scale=(0.6, 0.6, 0.6))
    children.append(moving)
    g.node("room", children=children)
    turn = axis_quaternion((0, 1, 0), a["boxTurnDegrees"])
    zero = [0.0, 0.0, 0.0]
    g.animation("frames", [
        (moving, "translation", [0.0, a["duration"]], a["boxFrom"] + a["boxTo"], "LINEAR"),
        (moving, "rotation", [0.0, a["duration"]], [0.0, 0.0, 0.0, 1.0] + list(turn), "LINEAR"),
        (camera, "translation", [0.0, a["duration"]],
         zero + a["cameraFrom"] + zero + zero + a["cameraTo"] + zero, "CUBICSPLINE"),
    ])
    g.doc["scenes"][0]["extras"] = a
    return g


NEAREST_DARK = (64, 64, 64)      # sRGB, linear 0.0512695
NEAREST_LIGHT = (255, 255, 255)  # linear 1


def nearest_checker():
    """A 2x2 checker texture with NEAREST filtering on a plane seen straight down, lit
    by a directional light of pi W/m^2 from above: the radiance is the texel's linear
    value, four flat quadrants (bilinear filtering would blend them)."""
    g = Gltf("A 2x2 checker, nearest filtered, under a directional light")
    png = png_rgb(2, 2, lambda x, y: NEAREST_DARK if (x + y) % 2 == 0 else NEAREST_LIGHT)
    texture = g.texture_png("checker2x2", "nearest_checker.png", png, wrap=CLAMP_TO_EDGE)
    m = g.material("checker", (1.0, 1.0, 1.0), texture=texture, lambertian=True)
    plane = Geometry().quad((-1, 0, 1), (2, 0, 0), (0, 0, -2))
    g.node("plane", mesh=g.mesh("plane", [g.primitive(plane, m, uvs=True)]))
    sun = g.light({"name": "sun", "type": "directional", "intensity": tidy(683.0 * math.pi)})
    g.node("sun", light=sun, rotation=axis_quaternion((1, 0, 0), -90.0))
    g.node("camera", camera=g.camera("down", 0.3, 32.0 / 24.0), translation=(0.0, 3.0, 0.0),
           rotation=axis_quaternion((1, 0, 0), -90.0))
    g.extras({"darkLinear": 0.0512695, "lightLinear": 1.0, "irradiance": math.pi})
    write(os.path.join(HERE, "nearest_checker.png"), png)
    return g


def feature_mix():
    """A fuzzer seed touching most of what the loader reads: an image in a bufferView,
    a strip and a fan, spot and directional lights, a matrix node, glass, metal."""
    g = Gltf("Fuzzer seed: one of everything")
    texture = g.texture_png("tiny", "", png_rgb(4, 4, lambda x, y: (x * 60, y * 60, 90)),
                            in_buffer=True)
    textured = g.material("textured", (1.0, 1.0, 1.0), texture=texture)
    glass = g.material("glass", (1.0, 1.0, 1.0), roughness=0.0, transmission=1.0, ior=1.4,
                       thickness=0.5)
    metal = g.material("metal", (0.9, 0.9, 0.9), metallic=1.0, roughness=0.1)
    glow = g.material("glow", (0.5, 0.5, 0.5), emission=(1.0, 0.5, 0.25), strength=3.0)
    quad = Geometry().quad((-1, 0, 1), (2, 0, 0), (0, 0, -2))
    square = [(0, 0, 0), (1, 0, 0), (0, 1, 0), (1, 1, 0)]
    g.node("floor", mesh=g.mesh("floor", [g.primitive(quad, textured, uvs=True)]))
    g.node("cube", mesh=g.mesh("cube", [g.primitive(unit_cube(), glass)]),
           translation=(0.0, 0.5, 0.0), scale=(-1.0, 1.0, 1.0))
    g.node("strips", mesh=g.mesh("strips", [g.raw_primitive(square, [0, 1, 2, 3], metal, 5),
                                            g.raw_primitive(square, [0, 1, 3, 2], glow, 6)]))
    g.doc["nodes"][-1]["matrix"] = [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0.5, 1.0, -0.5, 1]
    spot = g.light({"name": "spot", "type": "spot", "intensity": 500.0, "range": 10.0,
                    "spot": {"innerConeAngle": 0.2, "outerConeAngle": 0.6}})
    sun = g.light({"name": "sun", "type": "directional", "intensity": 2.0,
                   "color": [1.0, 0.9, 0.8]})
    g.node("spot", light=spot, translation=(0.0, 2.0, 0.0), rotation=axis_quaternion((1, 0, 0), -90))
    g.node("sun", light=sun, rotation=axis_quaternion((1, 1, 0), -45))
    eye = (1.0, 2.0, 3.0)
    g.node("camera", camera=g.camera("view", 0.9, 1.5), translation=eye,
           rotation=look_at_quaternion(eye, (0.0, 0.0, 0.0)))
    return g


def main():
    cornell_box().write_gltf(HERE, "cornell_box")
    cornell_box().write_glb(os.path.join(HERE, "cornell_box.glb"))
    glass_mirror_box().write_gltf(HERE, "glass_mirror_box")
    rough_materials().write_gltf(HERE, "rough_materials")
    mapped_materials().write_gltf(HERE, "mapped_materials")
    caustic_ring().write_gltf(HERE, "caustic_ring")
    sun_room().write_gltf(HERE, "sun_room")
    sun_room(portal=True).write_gltf(HERE, "sun_room_portal")
    spot_table().write_gltf(HERE, "spot_table")
    furnace().write_gltf(HERE, "furnace")
    point_over_plane().write_gltf(HERE, "point_over_plane")
    write(os.path.join(HERE, "textured_plane_checker.png"), checker_png())
    textured_plane().write_gltf(HERE, "textured_plane")
    thin_glass().write_gltf(HERE, "thin_glass")
    animated_box().write_gltf(HERE, "animated_box")
    nearest_checker().write_gltf(HERE, "nearest_checker")
    for name, t in (("1e3", 1.0e3), ("1e5", 1.0e5), ("1e7", 1.0e7)):
        far_cornell_box(t).write_gltf(HERE, "cornell_box_at_" + name, bin_stem="cornell_box")
    two_rooms_far().write_gltf(HERE, "two_rooms_far", bin_stem="cornell_box")

    # Seeds for tests/fuzz: small, self-contained (the fuzzer loads without a folder).
    cornell_box().write_glb(os.path.join(CORPUS, "cornell_box.glb"))
    point_over_plane().write_embedded_gltf(os.path.join(CORPUS, "point_over_plane_embedded.gltf"))
    textured_plane(embed=True).write_embedded_gltf(os.path.join(CORPUS, "textured_plane_embedded.gltf"))
    thin_glass().write_embedded_gltf(os.path.join(CORPUS, "thin_glass_embedded.gltf"))
    feature_mix().write_glb(os.path.join(CORPUS, "feature_mix.glb"))
    animated_box().write_glb(os.path.join(CORPUS, "animated_box.glb"))


if __name__ == "__main__":
    if len(sys.argv) > 1 and sys.argv[1] == "--heavy":
        import heavy_spheres
        heavy_spheres.main(sys.argv[2:], spheres=64, materials=16)
    else:
        main()
