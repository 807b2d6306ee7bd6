"""photonfarm for Blender: submit the open scene to a photonfarm render service and
watch it converge (clients/blender/README.md).

An extension for Blender 4.2 and later (blender_manifest.toml); bl_info lets older
"Install legacy add-on" paths take the same zip."""

bl_info = {
    "name": "photonfarm",
    "author": "photonfarm",
    "version": (0, 1, 0),
    "blender": (4, 2, 0),
    "location": "Properties > Render > photonfarm",
    "description": "Render on a photonfarm server (GPU photon mapping) and watch the frames converge",
    "category": "Render",
}

import bpy  # noqa: E402

from . import headless, operators, panel, preferences, properties, watch  # noqa: E402, F401

_CLASSES = (preferences.PhotonfarmPreferences, properties.PhotonfarmSceneSettings,
            *operators.CLASSES, panel.PHOTONFARM_PT_render)


def register():
    for cls in _CLASSES:
        bpy.utils.register_class(cls)
    bpy.types.Scene.photonfarm = bpy.props.PointerProperty(type=properties.PhotonfarmSceneSettings)
    bpy.types.STATUSBAR_HT_header.append(watch.draw_status_bar)


def unregister():
    if bpy.app.timers.is_registered(watch.tick):
        bpy.app.timers.unregister(watch.tick)
    if watch.current is not None and watch.current.active:
        watch.current.submission.cancel()
    bpy.types.STATUSBAR_HT_header.remove(watch.draw_status_bar)
    del bpy.types.Scene.photonfarm
    for cls in reversed(_CLASSES):
        bpy.utils.unregister_class(cls)
