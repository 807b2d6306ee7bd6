"""Issue 13's acceptance check: a scene built in Blender, written by Blender's own glTF
exporter, rendered by photonfarm and held against Cycles' render of the same scene.

The scene is the issue's: a closed room (white walls, a floor with a checker
baseColorTexture, a back wall with a normalTexture), two emissive panels under the
ceiling, a rough gold sphere (metallic 1, roughness 0.35), a red plastic one
(roughness 0.3) and a rough glass one (transmission 1, roughness 0.15). Nobody here
wrote the .glb: Blender's exporter did, from Principled BSDF nodes.

Cycles is set to what photonfarm models, so that the comparison measures photonfarm and
not a setting: single-scattering GGX (photonfarm does not compensate multiple
scattering, docs/materials.md), no clamping, no glossy filter, no denoiser, a black
world, 16 bounces, the Standard view (the EXR is scene-linear either way).

Run with the bpy venv's python (tests/blender/bpy-venv.sh BUILD_DIR prints it):
  BUILD/bpy-venv/bin/python bench/peer/cycles_acceptance.py --photonfarm BUILD/worker/photonfarm \\
      --out DIR [--size 256] [--cycles-samples 1024] [--passes 64]
Writes DIR/scene.glb, DIR/cycles.exr, DIR/photonfarm.exr, DIR/side_by_side.png and
DIR/acceptance.json: relMSE after 4x4 block averaging (the issue asks below 0.005), the
means (within 3 %), and the worst blocks with where they are.
"""

import argparse
import json
import math
import os
import subprocess
import sys
import time

import bpy
import numpy as np


HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "..", "tests", "blender"))
import test_scene  # noqa: E402  (the add-on test's Principled BSDF helper)


def material(*args, **kwargs):
    """A Principled BSDF material (tests/blender/test_scene.py) with single-scattering
    GGX, as photonfarm models it."""
    m = test_scene.material(*args, **kwargs)
    m.node_tree.nodes["Principled BSDF"].distribution = "GGX"
    return m


def image(name, pixels, non_color, out_dir):
    """A PNG written next to the scene and used by an Image Texture node (the exporter
    embeds it in the .glb)."""
    h, w, _ = pixels.shape
    img = bpy.data.images.new(name, width=w, height=h, alpha=False, float_buffer=False)
    rgba = np.concatenate([pixels, np.ones((h, w, 1))], axis=2).astype(np.float32)
    img.pixels.foreach_set(rgba.ravel())
    img.filepath_raw = os.path.join(out_dir, name + ".png")
    img.file_format = "PNG"
    img.save()
    if non_color:
        img.colorspace_settings.name = "Non-Color"
    return img


def set_thickness(mat, thickness):
    """The glTF Material Output group Blender's exporter reads KHR_materials_volume's
    thickness from (its add-on makes the same group from its Add menu): a solid glass
    sphere, not a thin wall."""
    from io_scene_gltf2.blender.com.gltf2_blender_material_helpers import create_settings_group, get_gltf_node_name
    name = get_gltf_node_name()
    group = bpy.data.node_groups.get(name) or create_settings_group(name)
    node = mat.node_tree.nodes.new("ShaderNodeGroup")
    node.node_tree = group
    node.inputs["Thickness"].default_value = thickness


def checker_material(out_dir):
    n, cells = 256, 8
    y, x = np.mgrid[0:n, 0:n]
    on = ((x * cells // n) + (y * cells // n)) % 2 == 0
    # sRGB texel values; the image is sRGB, as a baseColorTexture is.
    rgb = np.where(on[..., None], np.array([0.85, 0.85, 0.85]), np.array([0.25, 0.3, 0.4]))
    m = material("checker floor", (1, 1, 1), roughness=0.9)
    nodes, links = m.node_tree.nodes, m.node_tree.links
    tex = nodes.new("ShaderNodeTexImage")
    tex.image = image("checker", rgb, False, out_dir)
    links.new(tex.outputs["Color"], nodes["Principled BSDF"].inputs["Base Color"])
    return m


def bumpy_material(out_dir):
    """Tangent-space ripples: a normal map whose bumps are visible under grazing light."""
    n = 256
    y, x = np.mgrid[0:n, 0:n] / n
    k = 2 * math.pi * 6
    dx = 0.5 * np.cos(k * x) * np.sin(k * y)
    dy = 0.5 * np.sin(k * x) * np.cos(k * y)
    normal = np.stack([-dx, -dy, np.ones_like(dx)], axis=2)
    normal /= np.linalg.norm(normal, axis=2, keepdims=True)
    m = material("bumpy wall", (0.75, 0.75, 0.75), roughness=0.9)
    nodes, links = m.node_tree.nodes, m.node_tree.links
    tex = nodes.new("ShaderNodeTexImage")
    tex.image = image("ripples", 0.5 * normal + 0.5, True, out_dir)
    nmap = nodes.new("ShaderNodeNormalMap")
    nmap.space = "TANGENT"
    links.new(tex.outputs["Color"], nmap.inputs["Color"])
    links.new(nmap.outputs["Normal"], nodes["Principled BSDF"].inputs["Normal"])
    return m


def plane(name, location, rotation, size, mat):
    bpy.ops.mesh.primitive_plane_add(size=size, location=location, rotation=rotation)
    obj = bpy.context.active_object
    obj.name = name
    obj.data.materials.append(mat)
    return obj


def sphere(name, location, radius, mat):
    bpy.ops.mesh.primitive_uv_sphere_add(radius=radius, location=location, segments=64, ring_count=32)
    obj = bpy.context.active_object
    obj.name = name
    obj.data.materials.append(mat)
    bpy.ops.object.shade_smooth()
    return obj


def build(out_dir, size):
    bpy.ops.wm.read_factory_settings(use_empty=True)
    scene = bpy.context.scene
    white = material("white", (0.75, 0.75, 0.75), roughness=0.9)
    panel = material("panel", (0.0, 0.0, 0.0), roughness=1.0, emission=(1.0, 0.95, 0.9), strength=8.0)
    gold = material("rough gold", (1.0, 0.78, 0.34), metallic=1.0, roughness=0.35)
    plastic = material("red plastic", (0.7, 0.06, 0.05), roughness=0.3)
    glass = material("rough glass", (1.0, 1.0, 1.0), roughness=0.15, transmission=1.0, ior=1.5)
    set_thickness(glass, 1.2)

    # A room, Z up, open towards the camera (no front wall), lit only by the panels.
    plane("floor", (0, 0, 0), (0, 0, 0), 4, checker_material(out_dir))
    plane("ceiling", (0, 0, 4), (math.pi, 0, 0), 4, white)
    plane("back", (0, 2, 2), (math.pi / 2, 0, 0), 4, bumpy_material(out_dir))
    plane("left", (-2, 0, 2), (0, math.pi / 2, 0), 4, white)
    plane("right", (2, 0, 2), (0, -math.pi / 2, 0), 4, white)
    plane("panel.left", (-0.8, 0.0, 3.98), (math.pi, 0, 0), 0.9, panel)
    plane("panel.right", (0.8, 0.0, 3.98), (math.pi, 0, 0), 0.9, panel)
    sphere("gold.sphere", (-1.05, 0.6, 0.6), 0.6, gold)
    sphere("plastic.sphere", (0.3, 1.0, 0.55), 0.55, plastic)
    sphere("glass.sphere", (1.0, -0.3, 0.6), 0.6, glass)

    bpy.ops.object.camera_add(location=(0.0, -5.6, 2.0), rotation=(math.pi / 2, 0.0, 0.0))
    cam = bpy.context.active_object
    cam.data.angle = math.radians(50)
    scene.camera = cam

    world = bpy.data.worlds.new("black")
    world.use_nodes = True
    world.node_tree.nodes["Background"].inputs["Strength"].default_value = 0.0
    scene.world = world

    scene.render.resolution_x = scene.render.resolution_y = size
    scene.render.resolution_percentage = 100
    return scene


def render_cycles(scene, path, samples):
    scene.render.engine = "CYCLES"
    c = scene.cycles
    c.device = "CPU"
    c.samples = samples
    c.use_adaptive_sampling = False
    c.use_denoising = False
    c.sample_clamp_direct = 0.0
    c.sample_clamp_indirect = 0.0
    c.blur_glossy = 0.0
    c.caustics_reflective = True
    c.caustics_refractive = True
    c.max_bounces = c.diffuse_bounces = c.glossy_bounces = c.transmission_bounces = 16
    c.transparent_max_bounces = 16
    c.volume_bounces = 0
    c.filter_width = 1.0
    scene.view_settings.view_transform = "Standard"
    scene.render.image_settings.file_format = "OPEN_EXR"
    scene.render.image_settings.color_depth = "32"
    scene.render.filepath = path
    t0 = time.time()
    bpy.ops.render.render(write_still=True)
    return time.time() - t0


def read_exr(path):
    img = bpy.data.images.load(path, check_existing=False)
    w, h = img.size
    px = np.empty(w * h * 4, dtype=np.float32)
    img.pixels.foreach_get(px)
    bpy.data.images.remove(img)
    return px.reshape(h, w, 4)[::-1, :, :3].astype(np.float64)  # top row first


def blocks(a, b=4):
    h, w, c = a.shape
    return a[: h - h % b, : w - w % b].reshape(h // b, b, w // b, b, c).mean(axis=(1, 3))


def compare(mine, ref):
    bm, br = blocks(mine), blocks(ref)
    rel = (bm - br) ** 2 / (br ** 2 + 1e-2)
    per_block = rel.mean(axis=2)
    worst = np.argsort(per_block.ravel())[::-1][:5]
    return {
        "relMSE_4x4": float(rel.mean()),
        "relMSE_pixels": float(((mine - ref) ** 2 / (ref ** 2 + 1e-2)).mean()),
        "mean_photonfarm": mine.mean(axis=(0, 1)).tolist(),
        "mean_cycles": ref.mean(axis=(0, 1)).tolist(),
        "mean_ratio": float(mine.mean() / ref.mean()),
        "worst_blocks": [{"row": int(i // per_block.shape[1]) * 4, "col": int(i % per_block.shape[1]) * 4,
                          "relMSE": float(per_block.ravel()[i])} for i in worst],
    }


def side_by_side(mine, ref, path):
    tone = lambda a: np.clip(a / (1 + a), 0, 1) ** (1 / 2.2)
    row = np.concatenate([tone(mine), tone(ref), np.clip(np.abs(mine - ref) * 4, 0, 1)], axis=1)
    h, w, _ = row.shape
    img = bpy.data.images.new("side_by_side", width=w, height=h, alpha=False)
    rgba = np.concatenate([row[::-1], np.ones((h, w, 1))], axis=2).astype(np.float32)
    img.pixels.foreach_set(rgba.ravel())
    img.filepath_raw = path
    img.file_format = "PNG"
    img.save()


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--photonfarm", required=True, help="the photonfarm executable")
    ap.add_argument("--out", required=True)
    ap.add_argument("--size", type=int, default=256)
    ap.add_argument("--cycles-samples", type=int, default=1024)
    ap.add_argument("--passes", type=int, default=64)
    ap.add_argument("--reuse-cycles", action="store_true", help="keep DIR/cycles.exr if it exists")
    args = ap.parse_args(sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else sys.argv[1:])
    out = os.path.abspath(args.out)
    os.makedirs(out, exist_ok=True)
    scene = build(out, args.size)
    glb = os.path.join(out, "scene.glb")
    bpy.ops.export_scene.gltf(filepath=glb, export_format="GLB", export_cameras=True, export_lights=True,
                              export_yup=True, export_apply=True)
    cycles_exr = os.path.join(out, "cycles.exr")
    cycles_s = None
    if not (args.reuse_cycles and os.path.exists(cycles_exr)):
        cycles_s = render_cycles(scene, cycles_exr, args.cycles_samples)
        print(f"cycles: {args.cycles_samples} samples in {cycles_s:.1f} s", flush=True)
    mine_exr = os.path.join(out, "photonfarm.exr")
    t0 = time.time()
    run = subprocess.run([args.photonfarm, "render", glb, "-o", mine_exr, "--width", str(args.size),
                          "--height", str(args.size), "--passes", str(args.passes), "--json"],
                         capture_output=True, text=True)
    pf_s = time.time() - t0
    if run.returncode != 0:
        sys.exit(f"photonfarm render failed ({run.returncode}):\n{run.stderr}")
    warnings = [l for l in run.stderr.splitlines() if "[warn]" in l]
    mine, cycles = read_exr(mine_exr), read_exr(cycles_exr)
    result = compare(mine, cycles)
    result.update({"size": args.size, "passes": args.passes, "cycles_samples": args.cycles_samples,
                   "cycles_seconds": cycles_s, "photonfarm_seconds": pf_s, "photonfarm_warnings": warnings,
                   "cycles_noise_note": "Cycles' own noise is part of relMSE_4x4; see the worst blocks"})
    side_by_side(mine, cycles, os.path.join(out, "side_by_side.png"))
    with open(os.path.join(out, "acceptance.json"), "w") as f:
        json.dump(result, f, indent=2)
    print(json.dumps(result, indent=2))


if __name__ == "__main__":
    main()
