"""Blender's render settings mapped to photonfarm's RenderSettings
(api/render_settings.schema.json) where they mean the same, and photonfarm's own beside
them (the scene's photonfarm properties, properties.py). Main thread: reads bpy data."""


def resolution(scene):
    r = scene.render
    scale = r.resolution_percentage / 100.0
    return max(1, int(r.resolution_x * scale)), max(1, int(r.resolution_y * scale))


def fps(scene):
    return scene.render.fps / scene.render.fps_base


def blender_samples(scene):
    """The render samples of the scene's engine: Cycles' samples, else EEVEE's."""
    if scene.render.engine == "CYCLES" and hasattr(scene, "cycles"):
        return scene.cycles.samples
    return scene.eevee.taa_render_samples


def settings(scene, camera_index):
    """RenderSettings of one frame without its time."""
    own = scene.photonfarm
    width, height = resolution(scene)
    out = {
        "width": width,
        "height": height,
        "passes": blender_samples(scene) if own.passes_from_samples else own.passes,
        "seed": own.seed,
        "maxDepth": own.max_depth,
        "exposure": min(20.0, max(-20.0, scene.view_settings.exposure)),  # the schema's range
        "photons": "auto" if own.photons_auto else own.photons,
        "estimator": own.estimator,
        "targetError": own.target_error,
    }
    if camera_index >= 0:
        out["camera"] = camera_index
    if scene.render.engine == "CYCLES" and hasattr(scene, "cycles") and scene.cycles.time_limit > 0:
        out["timeLimit"] = scene.cycles.time_limit
    return out


def frame_time(scene, frame):
    """The glTF time of a Blender frame: the exporter keys frame f at f / fps seconds."""
    return frame / fps(scene)


def animation_frames(scene):
    """The batch's frames (start, start + step, ... end) and its animation request."""
    step = max(1, scene.frame_step)
    frames = list(range(scene.frame_start, scene.frame_end + 1, step))
    rate = fps(scene)
    request = {"fps": rate / step, "start": frames[0] / rate, "end": frames[-1] / rate, "index": -1}
    return frames, request
