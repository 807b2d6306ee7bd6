"""Blender.LightsMatchCycles: lights as Cycles renders them (issue 33). A .blend saved by
a Blender session of its own (test_scene.build_lights: a grey floor under a sun, a point
and a spot light, each with a node tree the exporter misreads) is opened, the add-on
installed from its zip, and each light alone (the others disabled in renders):

  1. rendered by Cycles (CPU, the scene's samples, no denoiser) to an EXR;
  2. submitted through the add-on to a real photonfarm-server and `photonfarm worker` on
     loopback: the uploaded .glb carries the light as Cycles renders it (the sun
     2 W/m^2 x Strength 1 = 1366 lx, where the exporter writes 683), and the frame that
     comes back matches Cycles' mean brightness within 3 % (and each channel's);
  3. a node tree that does more than a constant emission (a texture into the point's
     Emission Color) is listed in the submission's notes and the panel.

usage: lights_test.py SERVER_BINARY PHOTONFARM_BINARY ADDON_ZIP WORK_DIR"""

import math
import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import submit_test  # noqa: E402  (the add-on harness: install, submit, pump, images)
from submit_test import CLIENT, WORKER, expect, image_pixels, load_exr  # noqa: E402

TOLERANCE = 0.03  # the issue's: mean brightness within 3 % of Cycles', per light


def alone(scene, name):
    for obj in scene.objects:
        if obj.type == "LIGHT":
            obj.hide_render = obj.name != name


def render_cycles(bpy, scene, path):
    scene.render.image_settings.file_format = "OPEN_EXR"
    scene.render.image_settings.color_depth = "32"
    scene.view_settings.view_transform = "Standard"
    scene.render.filepath = path
    bpy.ops.render.render(write_still=True)
    pixels, size = load_exr(bpy, path)
    expect(size == (64, 48), f"Cycles' frame is {size}")
    return pixels


def exported_light(blender, status, name):
    with open(status.scene_path, "rb") as f:
        document, _ = blender.addon.glb.split(f.read())
    exported = document.get("extensions", {}).get("KHR_lights_punctual", {}).get("lights", [])
    expect([light["name"] for light in exported] == [name], f"exported lights {exported}")
    return exported[0]


def check_light(blender, scene, name, work):
    bpy = blender.bpy
    alone(scene, name)
    cycles = render_cycles(bpy, scene, os.path.join(work, f"cycles-{name}.exr"))
    status = blender.submit()
    expect(status.phase == "finished" and status.state == "done", f"{name}: the job ended {status.line()}")
    light = exported_light(blender, status, name)
    data, note = blender.addon.export.blender_light(bpy.data.lights[name], scene.objects[name])
    expect(note is None, f"{name}: {note}")
    want = blender.addon.lights.punctual(data)
    expect(math.isclose(light["intensity"], want["intensity"], rel_tol=1e-9)
           and all(math.isclose(a, b, rel_tol=1e-6) for a, b in zip(light["color"], want["color"])),
           f"{name}: the .glb says {light}, the light is {want}")
    if name == "sun":  # the lamp: 2 W/m^2, Emission Strength 1
        expect(math.isclose(light["intensity"], 1366.0, rel_tol=1e-9), f"the sun exported at {light['intensity']} lx")
    expect(any(n.startswith(f"light {name!r}: ") and "Blender's exporter wrote" in n for n in status.notes),
           f"{name}: the exporter's own intensity was already right? notes {status.notes}")
    got = image_pixels(bpy, bpy.data.images[status.images[0]])
    ratio = float(got.mean()) / float(cycles.mean())
    channels = got.reshape(-1, 3).mean(axis=0) / cycles.reshape(-1, 3).mean(axis=0)
    print(f"{name}: {light['type']} {light['intensity']:.6g} {'lx' if name == 'sun' else 'cd'}, colour "
          f"{[round(c, 4) for c in light['color']]}; mean photonfarm {got.mean():.5f}, Cycles {cycles.mean():.5f}, "
          f"ratio {ratio:.4f} (channels {', '.join(f'{c:.4f}' for c in channels)})")
    expect(abs(ratio - 1) < TOLERANCE, f"{name}: photonfarm's mean is {ratio:.4f} x Cycles'")
    expect(all(abs(c - 1) < TOLERANCE for c in channels), f"{name}: the channels' ratios {channels}")
    return ratio


def check_textured_light(blender, scene):
    """A node tree that does more than a constant emission: listed, not dropped."""
    bpy = blender.bpy
    alone(scene, "point")
    tree = bpy.data.lights["point"].node_tree
    emission = next(n for n in tree.nodes if n.bl_idname == "ShaderNodeEmission")
    noise = tree.nodes.new("ShaderNodeTexNoise")
    tree.links.new(noise.outputs["Color"], emission.inputs["Color"])
    status = blender.submit()
    tree.nodes.remove(noise)
    expect(status.phase == "finished" and status.state == "done", f"textured: the job ended {status.line()}")
    listed = [n for n in status.notes if n.startswith("light 'point': its Emission Color comes from Noise Texture")]
    expect(listed, f"the textured light is not listed: {status.notes}")
    labels, _ = submit_test.draw_panel(blender)
    expect(listed[0] in labels, f"the panel does not list it: {labels}")
    print("listed:", listed[0])


def main():
    server_bin, photonfarm_bin, zip_path, work = sys.argv[1:5]
    os.makedirs(work, exist_ok=True)
    path = submit_test.saved_blend(work, "lights")
    with submit_test.local_service.running_service(server_bin, photonfarm_bin, work, CLIENT, WORKER,
                                                   "blender-worker") as (url, _):
        import bpy  # noqa: F401  (before addon_utils, which bpy puts on the path)
        blender = submit_test.Blender(zip_path)
        bpy = blender.bpy
        scene = submit_test.open_blend(bpy, path)
        blender.configure(url, CLIENT)
        print(f"Blender {bpy.app.version_string}: {path}, {scene.cycles.samples} samples")
        for name in ("sun", "point", "spot"):
            check_light(blender, scene, name, work)
        check_textured_light(blender, scene)
        print("PASS")


if __name__ == "__main__":
    submit_test.exit_after(main)
