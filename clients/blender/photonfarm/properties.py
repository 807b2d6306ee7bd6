"""photonfarm's own render settings, kept with the scene (they belong to the shot, like
Blender's render settings): what has no Blender counterpart, and whether passes follow
the engine's samples."""

import bpy

ESTIMATORS = [
    ("auto", "Auto", "sppm for a point-lit scene's caustic map, progressive for the rest"),
    ("sppm", "SPPM", "stochastic progressive photon mapping: per-pixel radii that shrink"),
    ("progressive", "Progressive", "one scene-wide radius that shrinks every pass"),
    ("knn", "k nearest", "the k nearest photons"),
    ("radius", "Fixed radius", "a fixed gather radius"),
]


class PhotonfarmSceneSettings(bpy.types.PropertyGroup):
    passes_from_samples: bpy.props.BoolProperty(
        name="Passes from Samples", default=True,
        description="one progressive pass per render sample of the scene's engine (Cycles or EEVEE)")
    passes: bpy.props.IntProperty(name="Passes", default=16, min=1, max=1000000,
                                  description="progressive passes, one sample per pixel each")
    photons_auto: bpy.props.BoolProperty(
        name="Auto Photons", default=True,
        description="grow the photons per pass with the passes, from a quarter of the pixel count")
    photons: bpy.props.IntProperty(name="Photons", default=100000, min=0, max=67108864,
                                   description="photons emitted per pass")
    estimator: bpy.props.EnumProperty(name="Estimator", items=ESTIMATORS, default="auto")
    target_error: bpy.props.FloatProperty(
        name="Target Error", default=0.0, min=0.0, max=1.0, precision=4,
        description="stop when the estimated relative MSE falls below this; 0 renders every pass")
    seed: bpy.props.IntProperty(name="Seed", default=1, min=0)
    max_depth: bpy.props.IntProperty(name="Specular Bounces", default=8, min=1, max=64,
                                     description="mirror and glass bounces an eye path may take")
