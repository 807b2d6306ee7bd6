"""Blender's lights as Cycles renders them, in KHR_lights_punctual's units, without bpy.

Blender's glTF exporter reads a light's power from its node tree when it has one, and
there it writes the Emission node's Strength *instead of* the light's energy for a sun
(so a 2 W/m^2 sun with Strength 1, as every light saved from Blender 5 carries, comes
out at 683 lx where Cycles renders 1366), and the Emission node's Color instead of the
light's colour (Blender 4.2-5.0). Cycles multiplies them all: what a light emits is

    colour x temperature colour x node Color  times  energy x 2^exposure x node Strength

(x the light's area where Normalize is off, Blender 5.0 and later). The add-on
rewrites each exported light's colour and intensity from that, in the exporter's
units (punctual() below, the exporter's own rules for each lighting mode):

    SPEC ("Standard", the add-on's): sun W/m^2 x 683 lm/W -> lux;
                                     point, spot W / 4 pi sr x 683 -> candela
    COMPAT ("Unitless"):             sun W/m^2; point, spot W / 4 pi
    RAW:                             the strength as it is

photonfarm's loader divides lux and candela by 683 (scene/gltf_lights_cameras.h),
so a SPEC light loads as W/m^2 and W/sr: Cycles' irradiance and intensity. A spot is
specified "as if it were a point" (Cycles emits P / 4 pi W/sr inside the cone); its cone
is spot_size / 2, as the exporter writes, but not its inner cone (spot_cones()).
glTF's colour stays within [0, 1]: a brighter colour moves its scale into the intensity."""

import math
from dataclasses import dataclass

PBR_WATTS_TO_LUMENS = 683.0
MODES = ("SPEC", "COMPAT", "RAW")
GLTF_TYPES = {"SUN": "directional", "POINT": "point", "SPOT": "spot"}


@dataclass(frozen=True)
class Emission:
    """A light node tree's constant emission: the Emission node that feeds the active
    Light Output, its Strength and Color unlinked (light_nodes in export.py finds it)."""
    strength: float = 1.0
    color: tuple = (1.0, 1.0, 1.0)


@dataclass(frozen=True)
class BlenderLight:
    """What Cycles reads of one light (bpy.types.Light), as plain numbers."""
    type: str  # "SUN", "POINT" or "SPOT" (Light.type; area lights are not punctual)
    energy: float  # Light.energy: W/m^2 for a sun, W for point and spot
    color: tuple = (1.0, 1.0, 1.0)  # Light.color, times temperature_color where use_temperature
    exposure: float = 0.0  # Light.exposure (Blender 5.0 and later): energy x 2^exposure
    area: float = 1.0  # Light.area() where Normalize is off (5.0 and later), else 1
    emission: Emission = None  # the node tree's constant emission; None: no node tree
    spot_size: float = math.radians(45)  # SpotLight.spot_size, the cone's full angle
    spot_blend: float = 0.15  # SpotLight.spot_blend


def strength(light):
    """The light's power as Cycles renders it: W/m^2 (sun) or W (point, spot)."""
    power = light.energy * 2.0 ** light.exposure * light.area
    if light.emission is not None:
        power *= light.emission.strength
    return power


def intensity(light, mode="SPEC"):
    """The exporter's unit conversion of strength(light) for one lighting mode."""
    if mode not in MODES:
        raise ValueError(f"lighting mode {mode!r} is not one of {MODES}")
    if light.type not in GLTF_TYPES:
        raise ValueError(f"a {light.type} light is not a glTF punctual light")
    power = strength(light)
    if mode == "RAW":
        return power
    luminous = power if light.type == "SUN" else power / (4.0 * math.pi)
    return luminous * PBR_WATTS_TO_LUMENS if mode == "SPEC" else luminous


def punctual(light, mode="SPEC"):
    """The KHR_lights_punctual light for a Blender light: {"type", "color",
    "intensity"} and, for a spot, "spot" with its cone angles."""
    color = [float(c) for c in light.color[:3]]
    if light.emission is not None:
        color = [c * float(e) for c, e in zip(color, light.emission.color[:3])]
    if min(color) < 0:
        raise ValueError(f"a negative light colour {color}")
    value = intensity(light, mode)
    brightest = max(color)
    if brightest > 1.0:
        color = [c / brightest for c in color]
        value *= brightest
    out = {"type": GLTF_TYPES[light.type], "color": color, "intensity": value}
    if light.type == "SPOT":
        inner, outer = spot_cones(light.spot_size, light.spot_blend)
        out["spot"] = {"innerConeAngle": inner, "outerConeAngle": outer}
    return out


def spot_cones(spot_size, spot_blend):
    """(innerConeAngle, outerConeAngle) of a Blender spot (its full angle, its blend).

    Cycles fades a spot with a smoothstep in cos(angle) over the width
    w = (1 - cos(size / 2)) x blend inside the cone's edge; glTF (and photonfarm) with
    t^2, t linear in cos from the outer to the inner cone. The exporter's inner cone,
    size / 2 x (1 - blend), loses light: 12 % of a 50-degree spot of blend 0.15 (measured
    with Cycles, Blender.LightsMatchCycles). A smoothstep over w carries w / 2 of the
    light a hard edge would, and t^2 over w' carries w' / 3, losing w / 2 and 2 w' / 3:
    so the inner cone's cos is cos(outer) + 0.75 w, and the spot the same light.
    glTF wants inner < outer; a blend of 0 gives 0.999 x outer."""
    outer = min(max(spot_size, 0.0), math.pi) / 2.0
    blend = min(max(spot_blend, 0.0), 1.0)
    cos_outer = math.cos(outer)
    cos_inner = cos_outer + 0.75 * (1.0 - cos_outer) * blend
    return min(math.acos(cos_inner), 0.999 * outer), outer


def correct(document, lights, mode="SPEC"):
    """Sets each of the document's KHR_lights_punctual lights named in lights (glTF light
    name -> BlenderLight; the exporter names a glTF light after its Blender light) to
    punctual(); a light of another type is left alone. Returns [(name, exported
    intensity, corrected intensity)] of the lights set."""
    changed = []
    exported = document.get("extensions", {}).get("KHR_lights_punctual", {}).get("lights", [])
    for gltf in exported:
        light = lights.get(gltf.get("name"))
        if light is None:
            continue
        want = punctual(light, mode)
        if gltf.get("type") != want["type"]:
            continue
        before = gltf.get("intensity", 1.0)
        gltf["color"], gltf["intensity"] = want["color"], want["intensity"]
        if "spot" in want:
            gltf["spot"] = want["spot"]
        changed.append((gltf.get("name"), before, want["intensity"]))
    return changed
