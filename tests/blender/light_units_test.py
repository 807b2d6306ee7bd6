"""Blender.LightUnits: the add-on's light conversion (clients/blender/photonfarm/lights.py)
without Blender: every light type, with and without a node tree's emission, in each of
the exporter's lighting modes, against values worked out by hand (683 lm/W; a point or
spot of P watts is P / 4 pi W/sr). Plain python3: lights.py imports no bpy.

usage: light_units_test.py"""

import importlib.util
import math
import os
import sys
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
_spec = importlib.util.spec_from_file_location(
    "photonfarm_lights", os.path.join(HERE, "..", "..", "clients", "blender", "photonfarm", "lights.py"))
lights = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(lights)

Light, Emission = lights.BlenderLight, lights.Emission
FOUR_PI = 12.566370614359172


class Intensity(unittest.TestCase):
    def check(self, light, spec, compat, raw):
        self.assertAlmostEqual(lights.intensity(light, "SPEC"), spec, places=6)
        self.assertAlmostEqual(lights.intensity(light, "COMPAT"), compat, places=9)
        self.assertAlmostEqual(lights.intensity(light, "RAW"), raw, places=9)

    def test_sun_without_a_node_tree(self):
        self.check(Light("SUN", 2.0), spec=1366.0, compat=2.0, raw=2.0)

    def test_sun_with_the_node_tree_blender_5_saves(self):
        # The lamp: energy 2 W/m^2, Emission Strength 1. The exporter writes 683.
        self.check(Light("SUN", 2.0, emission=Emission(1.0)), spec=1366.0, compat=2.0, raw=2.0)

    def test_sun_with_an_emission_strength(self):
        self.check(Light("SUN", 2.0, emission=Emission(1.5)), spec=2049.0, compat=3.0, raw=3.0)

    def test_point_without_a_node_tree(self):
        # 40 W: 40 / 4 pi = 3.18310 W/sr; x 683 = 2174.06 cd.
        self.check(Light("POINT", 40.0), spec=2174.0565226352905, compat=3.183098861837907, raw=40.0)

    def test_point_with_an_emission_strength(self):
        self.check(Light("POINT", 40.0, emission=Emission(0.5)), spec=1087.0282613176452,
                   compat=1.5915494309189535, raw=20.0)

    def test_spot_is_specified_as_a_point(self):
        # Cycles emits P / 4 pi W/sr inside a spot's cone, whatever its size.
        for size in (math.radians(10), math.radians(60), math.pi):
            self.check(Light("SPOT", 25.0, spot_size=size, emission=Emission(1.5)), spec=2038.1779899705848,
                       compat=25.0 * 1.5 / FOUR_PI, raw=37.5)
            self.check(Light("SPOT", 25.0, spot_size=size), spec=1358.7853266470566,
                       compat=25.0 / FOUR_PI, raw=25.0)

    def test_exposure_and_area(self):
        # Blender 5: energy x 2^exposure, x the area where Normalize is off.
        self.check(Light("SUN", 2.0, exposure=1.0), spec=2732.0, compat=4.0, raw=4.0)
        self.check(Light("POINT", 10.0, exposure=-1.0, area=2.0, emission=Emission(2.0)),
                   spec=20 * 683 / FOUR_PI, compat=20 / FOUR_PI, raw=20.0)

    def test_refuses_what_is_not_punctual_or_a_mode(self):
        with self.assertRaises(ValueError):
            lights.intensity(Light("AREA", 10.0))
        with self.assertRaises(ValueError):
            lights.intensity(Light("SUN", 1.0), "STANDARD")


class Punctual(unittest.TestCase):
    def test_types(self):
        self.assertEqual(lights.punctual(Light("SUN", 1.0))["type"], "directional")
        self.assertEqual(lights.punctual(Light("POINT", 1.0))["type"], "point")
        self.assertEqual(lights.punctual(Light("SPOT", 1.0))["type"], "spot")
        self.assertNotIn("spot", lights.punctual(Light("POINT", 1.0)))

    def test_colour_is_the_lights_times_the_emissions(self):
        # The exporter writes the Emission Color alone (4.2-5.0); Cycles multiplies.
        got = lights.punctual(Light("SUN", 2.0, color=(0.8, 0.8, 1.0), emission=Emission(1.5, (1.0, 0.5, 0.25))))
        for a, b in zip(got["color"], (0.8, 0.4, 0.25)):
            self.assertAlmostEqual(a, b)
        self.assertAlmostEqual(got["intensity"], 2049.0)
        plain = lights.punctual(Light("POINT", 40.0, color=(1.0, 0.9, 0.7)))
        self.assertEqual(plain["color"], [1.0, 0.9, 0.7])

    def test_a_colour_brighter_than_one_moves_into_the_intensity(self):
        got = lights.punctual(Light("SUN", 2.0, emission=Emission(1.0, (2.0, 1.0, 0.5))))
        self.assertEqual(got["color"], [1.0, 0.5, 0.25])
        self.assertAlmostEqual(got["intensity"], 2732.0)
        with self.assertRaises(ValueError):
            lights.punctual(Light("SUN", 2.0, color=(-1.0, 0.0, 0.0)))

    def test_spot_cones(self):
        got = lights.punctual(Light("SPOT", 25.0, spot_size=math.radians(60), spot_blend=0.2))
        self.assertAlmostEqual(got["spot"]["outerConeAngle"], 0.5235987755982988)
        # cos(inner) = cos 30 deg + 0.75 x (1 - cos 30 deg) x 0.2 = 0.886121593
        self.assertAlmostEqual(math.cos(got["spot"]["innerConeAngle"]), 0.8861215932167728)
        sharp = lights.punctual(Light("SPOT", 25.0, spot_size=math.radians(60), spot_blend=0.0))
        self.assertAlmostEqual(sharp["spot"]["innerConeAngle"], 0.999 * sharp["spot"]["outerConeAngle"])
        self.assertLess(sharp["spot"]["innerConeAngle"], sharp["spot"]["outerConeAngle"])
        wide = lights.punctual(Light("SPOT", 25.0, spot_size=math.pi, spot_blend=1.0))
        self.assertAlmostEqual(wide["spot"]["outerConeAngle"], math.pi / 2)
        self.assertAlmostEqual(math.cos(wide["spot"]["innerConeAngle"]), 0.75)

    def test_the_cone_carries_the_light_of_cycles_blend(self):
        # Power through the cone, a sum over cos(angle) (the solid angle is 2 pi d cos):
        # Cycles' smoothstep over (1 - cos(outer)) x blend, against glTF's t^2 between
        # the cones written. The exporter's inner cone (outer x (1 - blend)) is 12 % short
        # for a 50-degree spot of blend 0.15.
        def power(falloff, cos_outer, steps=200000):
            dc = (1.0 - cos_outer) / steps
            return sum(falloff(cos_outer + (i + 0.5) * dc) for i in range(steps)) * dc

        def smoothstep(x):
            x = min(max(x, 0.0), 1.0)
            return x * x * (3 - 2 * x)

        for size, blend in ((50, 0.15), (50, 0.5), (90, 0.3), (20, 0.05)):
            inner, outer = lights.spot_cones(math.radians(size), blend)
            co, ci = math.cos(outer), math.cos(inner)
            width = (1 - co) * blend
            cycles = power(lambda c: smoothstep((c - co) / width), co)
            gltf = power(lambda c: min(max((c - co) / (ci - co), 0.0), 1.0) ** 2, co)
            self.assertAlmostEqual(gltf / cycles, 1.0, delta=1e-4, msg=f"{size} deg, blend {blend}")
        co, ci = math.cos(math.radians(25)), math.cos(math.radians(25 * 0.85))
        exporter = power(lambda c: min(max((c - co) / (ci - co), 0.0), 1.0) ** 2, co)
        cycles = power(lambda c: smoothstep((c - co) / ((1 - co) * 0.15)), co)
        self.assertAlmostEqual(exporter / cycles, 0.883, delta=0.002)


class Correct(unittest.TestCase):
    def document(self):
        return {"extensions": {"KHR_lights_punctual": {"lights": [
            {"name": "Sun", "type": "directional", "color": [1, 1, 1], "intensity": 683.0},
            {"name": "Lamp", "type": "point", "color": [1, 0.5, 0.25], "intensity": 2174.0565},
            {"name": "Cone", "type": "spot", "color": [1, 1, 1], "intensity": 10.0,
             "spot": {"innerConeAngle": 0.1, "outerConeAngle": 0.2}},
            {"name": "Other", "type": "point", "intensity": 5.0},
        ]}}}

    def test_sets_the_named_lights(self):
        document = self.document()
        changed = lights.correct(document, {
            "Sun": Light("SUN", 2.0, emission=Emission(1.0)),
            "Lamp": Light("POINT", 40.0, color=(0.5, 0.5, 0.5), emission=Emission(1.5, (1.0, 0.5, 0.25))),
            "Cone": Light("SPOT", 25.0, spot_size=math.radians(60), spot_blend=0.2),
        })
        sun, lamp, cone, other = document["extensions"]["KHR_lights_punctual"]["lights"]
        self.assertEqual([c[0] for c in changed], ["Sun", "Lamp", "Cone"])
        self.assertAlmostEqual(changed[0][1], 683.0)
        self.assertAlmostEqual(sun["intensity"], 1366.0)
        self.assertAlmostEqual(lamp["intensity"], 2174.0565226352905 * 1.5)
        self.assertEqual(lamp["color"], [0.5, 0.25, 0.125])
        self.assertAlmostEqual(cone["intensity"], 1358.7853266470566)
        self.assertAlmostEqual(cone["spot"]["outerConeAngle"], 0.5235987755982988)
        self.assertEqual(other, {"name": "Other", "type": "point", "intensity": 5.0})

    def test_leaves_a_light_of_another_type(self):
        document = self.document()
        changed = lights.correct(document, {"Sun": Light("POINT", 40.0)})
        self.assertEqual(changed, [])
        self.assertEqual(document["extensions"]["KHR_lights_punctual"]["lights"][0]["intensity"], 683.0)

    def test_a_document_without_lights(self):
        self.assertEqual(lights.correct({}, {"Sun": Light("SUN", 1.0)}), [])


if __name__ == "__main__":
    result = unittest.main(exit=False, verbosity=2).result
    sys.exit(0 if result.wasSuccessful() else 1)
