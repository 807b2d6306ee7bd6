"""Blender.LightPortals: the add-on's light portals (clients/blender/photonfarm/portals.py)
without Blender. An area light's rectangle, placed by its object's matrix, becomes the
right quad in glTF's frame; and the sun room (scenes/sun_room.gltf) with a portal added
by add_portals where its window is loads in `photonfarm info` as the scene generated
with that portal does (scenes/sun_room_portal.gltf): the portal passes the sun, and the
sun emits 3.177 W through it. Plain python3: portals.py imports neither bpy nor numpy.

usage: portals_test.py PHOTONFARM_BINARY SOURCE_DIR"""

import importlib.util
import json
import math
import os
import subprocess
import sys
import tempfile
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
_spec = importlib.util.spec_from_file_location(
    "photonfarm_portals", os.path.join(HERE, "..", "..", "clients", "blender", "photonfarm", "portals.py"))
portals = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(portals)

PHOTONFARM, SOURCE = None, None


def translate_rotate_z(t, degrees):
    c, s = math.cos(math.radians(degrees)), math.sin(math.radians(degrees))
    return [[c, -s, 0, t[0]], [s, c, 0, t[1]], [0, 0, 1, t[2]], [0, 0, 0, 1]]


class Corners(unittest.TestCase):
    def close(self, got, want):
        for a, b in zip(got, want):
            for x, y in zip(a, b):
                self.assertAlmostEqual(x, y, places=6)

    def test_rectangle_in_the_gltf_frame(self):
        # A 2 x 1 rectangle at Blender (1, 2, 3): glTF's (x, z, -y).
        corners = portals.area_light_corners("RECTANGLE", 2.0, 1.0, translate_rotate_z((1, 2, 3), 0))
        self.close(corners, [(0, 3, -1.5), (2, 3, -1.5), (2, 3, -2.5), (0, 3, -2.5)])

    def test_square_and_disk_use_size_for_both_sides_and_follow_the_rotation(self):
        # Turned 90 degrees about Blender's Z: the local x edge runs along Blender's y.
        for shape in ("SQUARE", "DISK"):
            corners = portals.area_light_corners(shape, 2.0, 5.0, translate_rotate_z((0, 0, 0), 90))
            self.close(corners, [(1, 0, 1), (1, 0, -1), (-1, 0, -1), (-1, 0, 1)])

    def test_ellipse_gives_the_rectangle_around_it(self):
        corners = portals.area_light_corners("ELLIPSE", 2.0, 4.0, translate_rotate_z((0, 0, 0), 0))
        self.close(corners, [(-1, 0, 2), (1, 0, 2), (1, 0, -2), (-1, 0, -2)])


def info(path):
    out = subprocess.run([PHOTONFARM, "info", path, "--json", "--emission-guide", "off"], capture_output=True,
                         text=True, check=True).stdout
    return json.loads(out[out.index("{\n"):])


class SunRoomWindow(unittest.TestCase):
    def test_an_added_portal_loads_as_the_generated_one(self):
        scenes = os.path.join(SOURCE, "scenes")
        with open(os.path.join(scenes, "sun_room.gltf")) as f:
            document = json.load(f)
        with open(os.path.join(scenes, "sun_room.bin"), "rb") as f:
            binary = f.read()
        # The window: x = 2, y in [1.1, 2.1], z in [-0.5, 0.5] (glTF frame).
        window = portals.Portal("Window", ((2, 1.1, -0.5), (2, 1.1, 0.5), (2, 2.1, 0.5), (2, 2.1, -0.5)))
        binary = portals.add_portals(document, binary, [window])
        self.assertEqual(len(binary) % 4, 0)
        self.assertIn(portals.EXTENSION, document["extensionsUsed"])
        with tempfile.TemporaryDirectory() as work:
            document["buffers"][0]["uri"] = "room.bin"
            with open(os.path.join(work, "room.bin"), "wb") as f:
                f.write(binary)
            with open(os.path.join(work, "room.gltf"), "w") as f:
                json.dump(document, f)
            added = info(os.path.join(work, "room.gltf"))
        generated = info(os.path.join(scenes, "sun_room_portal.gltf"))
        self.assertEqual(added["warnings"], [])
        self.assertEqual(added["triangles"], generated["triangles"])  # the quad is no geometry
        portal = added["lights"]["portals"]
        self.assertEqual([p["name"] for p in portal], ["Window"])
        self.assertEqual(portal[0]["lights"], ["sun"])
        self.assertAlmostEqual(portal[0]["area"], 1.0, places=5)
        sun, want = added["plan"]["lightEmission"][0], generated["plan"]["lightEmission"][0]
        self.assertEqual(sun["portals"], ["Window"])
        self.assertAlmostEqual(sun["power"], want["power"], places=4)
        self.assertAlmostEqual(sun["power"], 3.177, places=3)

    def test_the_extension_objects_follow_the_schema(self):
        try:
            import jsonschema
        except ImportError:
            self.skipTest("python3 has no jsonschema")
        with open(os.path.join(SOURCE, "docs", "light_portals.schema.json")) as f:
            schema = json.load(f)
        with open(os.path.join(SOURCE, "scenes", "sun_room_portal.gltf")) as f:
            generated = json.load(f)
        document = {"asset": {"version": "2.0"}}
        portals.add_portals(document, b"", [portals.Portal("w", ((0, 0, 0), (1, 0, 0), (1, 1, 0), (0, 1, 0)))])
        for doc in (generated, document):
            jsonschema.validate(doc["extensions"][portals.EXTENSION], schema)
            shown = [n["extensions"][portals.EXTENSION] for n in doc["nodes"] if portals.EXTENSION in
                     n.get("extensions", {})]
            self.assertEqual(len(shown), 1)
            jsonschema.validate(shown[0], schema)
        for bad in ({"portals": []}, {"portals": [{"lights": []}]}, {"portals": [{"size": 1}]},
                    {"portal": -1}, {"portals": [{"lights": [0.5]}]}):
            with self.assertRaises(jsonschema.ValidationError, msg=json.dumps(bad)):
                jsonschema.validate(bad, schema)

    def test_no_portals_changes_nothing(self):
        document = {"asset": {"version": "2.0"}}
        self.assertEqual(portals.add_portals(document, b"abc", []), b"abc")
        self.assertEqual(document, {"asset": {"version": "2.0"}})


if __name__ == "__main__":
    PHOTONFARM, SOURCE = sys.argv[1], sys.argv[2]
    unittest.main(argv=sys.argv[:1])
