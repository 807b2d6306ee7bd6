"""Submit (the current frame as a job, or the frame range as a batch), accept the
scene's warnings, cancel, open the browser client. Submit exports on the main thread
(the exporter is bpy) and hands everything else to a Submission's thread."""

import os
import tempfile
import urllib.parse

import bpy

from . import api_client, export, glb, preferences, render_settings, submission, watch

_accepted_scenes = set()  # scene hashes whose warnings were accepted in this session


def output_dir(scene_name):
    """Next to the .blend when it is saved (//photonfarm/), else the temporary folder."""
    if bpy.data.filepath:
        base = bpy.path.abspath("//photonfarm")
    else:
        base = os.path.join(tempfile.gettempdir(), "photonfarm")
    return os.path.join(base, bpy.path.clean_name(scene_name))


def plan(scene, document, animation):
    """The request (without the scene id), the Blender frames it renders, the size."""
    camera = glb.camera_index(document, scene.camera.name) if scene.camera else -1
    settings = render_settings.settings(scene, camera)
    width, height = settings["width"], settings["height"]
    animated = glb.has_animations(document)
    labels = {"client": "blender", "blend": bpy.path.basename(bpy.data.filepath)[:256] or "unsaved"}
    name = f"{bpy.path.basename(bpy.data.filepath) or 'unsaved'} {scene.name}"[:200]
    if not animation:
        frame = scene.frame_current
        if animated:
            settings["time"] = render_settings.frame_time(scene, frame)
        return {"kind": "job", "frames": [frame], "width": width, "height": height,
                "request": {"settings": settings, "name": f"{name} frame {frame}", "labels": labels}}
    if not animated:
        raise ValueError("the frame range needs an animation the exporter writes (keyframed objects, "
                         "lights or cameras); render the current frame instead")
    frames, request = render_settings.animation_frames(scene)
    return {"kind": "batch", "frames": frames, "width": width, "height": height,
            "request": {"settings": settings, "frames": {"animation": request},
                        "name": f"{name} frames {frames[0]}-{frames[-1]}", "labels": labels}}


def check_online_access(url):
    """Blender's "Allow Online Access" (Preferences > System) governs what extensions may
    reach; a server on this machine is not online."""
    host = urllib.parse.urlsplit(url).hostname or ""
    if not bpy.app.online_access and host not in ("127.0.0.1", "localhost", "::1"):
        raise api_client.FarmError("unreachable", f"Blender's Allow Online Access is off, so the add-on may not "
                                                  f"reach {host}: turn it on in Preferences > System > Network")


class PHOTONFARM_OT_submit(bpy.types.Operator):
    bl_idname = "photonfarm.submit"
    bl_label = "Submit to photonfarm"
    bl_description = "Export the scene (glTF), upload it unless the server has it, and queue it"

    animation: bpy.props.BoolProperty(name="Animation", default=False,
                                      description="the frame range as a batch instead of the current frame")

    @classmethod
    def poll(cls, context):
        return context.scene is not None and not (watch.current and watch.current.active)

    def execute(self, context):
        scene = context.scene
        prefs = preferences.get(context)
        try:
            client = api_client.Client(prefs.server_url, preferences.token(prefs))
            check_online_access(client.url)
            out = output_dir(scene.name)
            data, document, notes = export.export_scene(scene, os.path.join(out, "scene.glb"))
            what = plan(scene, document, self.animation)
            if scene.camera and "camera" not in what["request"]["settings"]:
                notes.append(f"the scene camera {scene.camera.name!r} was not exported (disabled in renders?): "
                             "photonfarm takes the file's first camera or frames the scene itself")
        except (api_client.FarmError, ValueError, RuntimeError) as e:
            self.report({"ERROR"}, str(e))
            return {"CANCELLED"}
        for note in notes:
            self.report({"WARNING"}, note)
        job = submission.Submission(client, data, what, out, "frame", prefs.confirm_warnings, _accepted_scenes)
        status = watch.Status(job, notes)
        status.settings, status.scene_path = what["request"]["settings"], os.path.join(out, "scene.glb")
        watch.start(status)
        self.report({"INFO"}, f"photonfarm: submitting {len(what['frames'])} frame(s) to {prefs.server_url}")
        return {"FINISHED"}


class PHOTONFARM_OT_accept_warnings(bpy.types.Operator):
    bl_idname = "photonfarm.accept_warnings"
    bl_label = "Submit Anyway"
    bl_description = "Queue the scene although photonfarm or the exporter will not carry everything in it"

    @classmethod
    def poll(cls, context):
        return watch.current is not None and watch.current.phase == "confirm"

    def execute(self, context):
        status = watch.current
        _accepted_scenes.add(status.submission.scene_id)
        status.phase = "uploading"
        status.submission.accept_warnings()
        return {"FINISHED"}


class PHOTONFARM_OT_cancel(bpy.types.Operator):
    bl_idname = "photonfarm.cancel"
    bl_label = "Cancel"
    bl_description = "Cancel the job or batch on the server (or drop the submission before it is queued)"

    @classmethod
    def poll(cls, context):
        return watch.current is not None and watch.current.active

    def execute(self, context):
        watch.current.submission.cancel()
        self.report({"INFO"}, "photonfarm: cancelling")
        return {"FINISHED"}


class PHOTONFARM_OT_open_browser(bpy.types.Operator):
    bl_idname = "photonfarm.open_browser"
    bl_label = "Open in Browser"
    bl_description = "Open photonfarm's browser client on this job"

    @classmethod
    def poll(cls, context):
        return watch.current is not None and watch.current.link is not None

    def execute(self, context):
        bpy.ops.wm.url_open(url=watch.current.link)
        return {"FINISHED"}


CLASSES = (PHOTONFARM_OT_submit, PHOTONFARM_OT_accept_warnings, PHOTONFARM_OT_cancel, PHOTONFARM_OT_open_browser)
