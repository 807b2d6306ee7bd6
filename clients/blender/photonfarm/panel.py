"""The panel in Properties > Render: the server and token (the add-on's preferences),
the settings as photonfarm will read them, Submit, and the submission's progress,
warnings and errors."""

import bpy

from . import preferences, render_settings, watch


class PHOTONFARM_PT_render(bpy.types.Panel):
    bl_label = "photonfarm"
    bl_space_type = "PROPERTIES"
    bl_region_type = "WINDOW"
    bl_context = "render"

    def draw(self, context):
        layout = self.layout
        scene = context.scene
        own = scene.photonfarm
        prefs = preferences.get(context)

        box = layout.box()
        box.label(text="Server (add-on preferences, not saved in the .blend)")
        box.prop(prefs, "server_url")
        box.prop(prefs, "token")

        col = layout.column(align=True)
        width, height = render_settings.resolution(scene)
        col.label(text=f"{width} x {height} px, camera {scene.camera.name if scene.camera else '(none)'}, "
                       f"frames {scene.frame_start}-{scene.frame_end}")
        row = col.row(align=True)
        row.prop(own, "passes_from_samples")
        if own.passes_from_samples:
            row.label(text=f"{render_settings.blender_samples(scene)} passes")
        else:
            row.prop(own, "passes")
        row = col.row(align=True)
        row.prop(own, "photons_auto")
        if not own.photons_auto:
            row.prop(own, "photons")
        col.prop(own, "estimator")
        col.prop(own, "target_error")
        col.prop(own, "max_depth")
        col.prop(own, "seed")

        row = layout.row(align=True)
        row.operator("photonfarm.submit", text="Render Frame", icon="RENDER_STILL").animation = False
        row.operator("photonfarm.submit", text="Render Animation", icon="RENDER_ANIMATION").animation = True
        self.draw_status(layout, watch.current)

    def draw_status(self, layout, status):
        if status is None:
            return
        box = layout.box()
        box.label(text=status.line(), icon="ERROR" if status.phase == "error" else "INFO")
        for text in status.notes + status.warnings:
            box.label(text=text, icon="ERROR")
        for text in status.messages[-4:]:
            box.label(text=text)
        row = box.row(align=True)
        if status.phase == "confirm":
            row.operator("photonfarm.accept_warnings", icon="CHECKMARK")
        if status.active:
            row.operator("photonfarm.cancel", icon="CANCEL")
        if status.link:
            row.operator("photonfarm.open_browser", icon="URL")
