"""Blender.AddonSubmitsAndWatches: the add-on, installed from its zip into Blender as a
Python module (bpy), submits a scene built in Blender (test_scene.py: glass, a metal,
emissive panels, an animated cube), saved to a .blend by a Blender session of its own
and opened, to a real photonfarm-server and `photonfarm worker` on loopback, and the
results come back into bpy.data.images:

  1. the current frame as a job: done, its EXR an image of the render size with a sane
     mean, equal to `photonfarm render` of the exported file at the frame's time within
     noise, the preview image painted from the tiles equal to it within half floats;
  2. the same scene again: nothing uploaded (the server's upload byte counter stays);
  3. the frame range as a batch: every frame back as one image sequence, each frame equal
     to `photonfarm render` of the exported file at that frame's time within noise, and
     the cube's frames different from each other;
  4. errors a person can act on: a wrong token, a server that is not there, a scene the
     server refuses (its message shown), a job cancelled from Blender and one cancelled
     through the API while Blender watches.

bpy.app.timers do not fire in a Python-module Blender (no event loop), so the test calls
the add-on's timer callback (watch.tick) itself, as Blender's loop would.

usage: submit_test.py SERVER_BINARY PHOTONFARM_BINARY ADDON_ZIP WORK_DIR"""

import json
import os
import signal
import subprocess
import sys
import time
import urllib.request

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "support"))
import local_service  # noqa: E402

CLIENT, WORKER = "blender-client", "blender-worker"
HERE = os.path.dirname(os.path.abspath(__file__))
SOURCE = os.path.normpath(os.path.join(HERE, "..", ".."))
PASSES, PHOTONS = 4, 20000
TIMEOUT = 300  # seconds per submission on llvmpipe, with a shared machine's margin


def expect(condition, message):
    if not condition:
        raise AssertionError(message)


def wait_for(what, predicate, seconds=60, step=0.2):
    return local_service.wait_for(what, predicate, seconds, step, AssertionError)


def uploaded_bytes(url):
    text = urllib.request.urlopen(url + "/metrics", timeout=10).read().decode()
    for line in text.splitlines():
        if line.startswith("photonfarm_upload_bytes_total"):
            return float(line.split()[-1])
    raise AssertionError("no photonfarm_upload_bytes_total in /metrics")


class Blender:
    """The add-on inside bpy: install, configure, submit, pump its timer."""

    def __init__(self, zip_path):
        import addon_utils
        import bpy
        self.bpy = bpy
        # Blender's own extension validator (what `blender --command extension validate` runs).
        validator = next(os.path.join(p, "bl_pkg", "cli", "blender_ext.py") for p in addon_utils.paths()
                         if os.path.exists(os.path.join(p, "bl_pkg", "cli", "blender_ext.py")))
        checked = subprocess.run([sys.executable, validator, "validate", zip_path], capture_output=True, text=True)
        expect(checked.returncode == 0 and "Success" in checked.stdout, f"the zip: {checked.stdout} {checked.stderr}")
        bpy.ops.extensions.package_install_files(filepath=zip_path, repo="user_default", enable_on_install=True)
        self.package = next(name for name in bpy.context.preferences.addons.keys() if name.endswith("photonfarm"))
        self.addon = sys.modules[self.package]
        print(f"add-on installed as {self.package}")

    def configure(self, url, token):
        prefs = self.bpy.context.preferences.addons[self.package].preferences
        prefs.server_url, prefs.token = url, token

    def submit(self, animation=False, accept=True):
        """Submits and pumps the timer until the submission is over; returns its Status."""
        result = self.bpy.ops.photonfarm.submit(animation=animation)
        expect(result == {"FINISHED"}, f"photonfarm.submit answered {result}")
        return self.pump(accept)

    def pump(self, accept=True, until=None):
        watch = self.addon.watch
        deadline = time.monotonic() + TIMEOUT
        while time.monotonic() < deadline:
            interval = watch.tick()
            status = watch.current
            if until and until(status):
                return status
            if status.phase == "confirm" and accept is True:
                print("scene warnings, accepted:", status.warnings)
                expect(status.line().startswith(f"the scene has {len(status.warnings)} warning"), status.line())
                expect(self.bpy.ops.photonfarm.accept_warnings() == {"FINISHED"}, "accept_warnings")
            if interval is None:
                return status
            time.sleep(interval)
        raise AssertionError(f"the submission did not end in {TIMEOUT} s: {watch.current.line()}")


class LayoutProbe:
    """Blender's UILayout exists only while Blender draws a window, which a Python-module
    Blender never does. This stands in for it while the add-on's panel and status bar
    draw, and checks that every property, operator and icon they name exists in bpy
    (a misspelt one would fail only in front of an artist). Keeps the labels drawn."""

    def __init__(self, bpy):
        self.bpy, self.labels, self.operators = bpy, [], []
        self.icons = set(bpy.types.UILayout.bl_rna.functions["label"].parameters["icon"].enum_items.keys())

    def _icon(self, icon):
        expect(icon in self.icons, f"no icon {icon!r}")

    def box(self):
        return self

    def row(self, align=False):
        return self

    def column(self, align=False):
        return self

    def label(self, text="", icon="NONE"):
        self._icon(icon)
        self.labels.append(text)

    def prop(self, data, name, **options):
        expect(name in data.bl_rna.properties.keys(), f"{type(data).__name__} has no property {name!r}")

    def operator(self, idname, text="", icon="NONE"):
        self._icon(icon)
        module, name = idname.split(".")
        properties = getattr(getattr(self.bpy.ops, module), name).get_rna_type().properties.keys()
        self.operators.append(idname)

        class Properties:
            def __setattr__(self, key, value):
                expect(key in properties, f"{idname} has no property {key!r}")

        return Properties()


def draw_panel(blender):
    """The Render properties panel and the status bar as they draw now: (labels, operators)."""
    bpy = blender.bpy
    panel_class = bpy.types.PHOTONFARM_PT_render
    probe = LayoutProbe(bpy)
    panel = type("Drawn", (), {"layout": probe, "draw_status": panel_class.draw_status})()
    panel_class.draw(panel, bpy.context)
    bar = type("Bar", (), {"layout": probe})()
    blender.addon.watch.draw_status_bar(bar, bpy.context)
    return probe.labels, probe.operators


def image_pixels(bpy, image):
    import numpy as np
    width, height = image.size
    pixels = np.empty(width * height * 4, dtype=np.float32)
    image.pixels.foreach_get(pixels)
    return pixels.reshape(height, width, 4)[..., :3]


def load_exr(bpy, path):
    import numpy as np
    image = bpy.data.images.load(path, check_existing=False)
    try:
        return np.array(image_pixels(bpy, image)), tuple(image.size)
    finally:
        bpy.data.images.remove(image)


def relative_difference(a, b):
    return float(abs(a - b).mean() / max(1e-6, float(b.mean())))


class Paused:
    """The worker stopped (SIGSTOP) while a submission uploads and queues, so that the
    server's upload byte counter (scenes, and the worker's tiles and results) counts the
    scene alone."""

    def __init__(self, worker):
        self.worker = worker

    def __enter__(self):
        os.killpg(self.worker.pid, signal.SIGSTOP)

    def __exit__(self, *_):
        os.killpg(self.worker.pid, signal.SIGCONT)


def submit_counting_upload(blender, url, worker):
    """Submits, and measures the bytes the server accepted until the job is queued."""
    with Paused(worker):
        before = uploaded_bytes(url)
        expect(blender.bpy.ops.photonfarm.submit() == {"FINISHED"}, "photonfarm.submit")
        blender.pump(until=lambda s: s.link is not None or not s.active)
        counted = uploaded_bytes(url) - before
    return blender.pump(), counted


def compare_with_render(bpy, photonfarm, work, status, got, frame, extra):
    """The same exported file, settings and frame time through `photonfarm render`: the
    frame that came back into Blender equals it within noise."""
    settings = dict(status.settings, time=frame / 24.0, **extra)
    settings_path = os.path.join(work, f"settings-{status.submission.id}-{frame}.json")
    with open(settings_path, "w") as f:
        json.dump(settings, f)
    reference = os.path.join(work, f"reference-{status.submission.id}-{frame}.exr")
    subprocess.run([photonfarm, "render", status.scene_path, "--settings", settings_path, "-o", reference,
                    "--quiet"], check=True, timeout=TIMEOUT)
    want, _ = load_exr(bpy, reference)
    difference = relative_difference(got, want)
    print(f"{status.submission.id} frame {frame}: mean {got.mean():.4f}, `photonfarm render` {want.mean():.4f}, "
          f"mean relative difference {difference:.5f}")
    expect(difference < 0.02, f"frame {frame} differs from `photonfarm render` by {difference}")


def check_job(blender, url, worker, photonfarm, work):
    bpy = blender.bpy
    status, counted = submit_counting_upload(blender, url, worker)
    expect(status.phase == "finished" and status.state == "done", f"the job ended {status.line()} {status.messages}")
    expect(status.uploaded > 0, "the first submission uploads the scene")
    expect(counted == status.uploaded == os.path.getsize(status.scene_path), f"the server counted {counted} bytes")
    expect(status.passes == PASSES and status.passes_total == PASSES, f"progress {status.passes}/{status.passes_total}")
    expect(status.link and status.link.endswith("#job=" + status.submission.id), f"browser link {status.link}")
    expect(len(status.images) == 1, f"images {status.images}")
    image = bpy.data.images[status.images[0]]
    expect(tuple(image.size) == (64, 48), f"the image is {tuple(image.size)}")
    result = image_pixels(bpy, image)
    mean = float(result.mean())
    expect(0.01 < mean < 50 and bool((result >= 0).all()), f"the image's mean {mean}")
    preview = image_pixels(bpy, bpy.data.images[blender.addon.watch.PREVIEW_IMAGE])
    expect(relative_difference(preview, result) < 2e-3, "the preview (tiles) adds up to the EXR")
    expect(status.settings.get("time") == 1 / 24.0, f"the current frame's time {status.settings.get('time')}")
    compare_with_render(bpy, photonfarm, work, status, result, 1, {})
    print(f"job {status.submission.id}: {status.line()}, mean {mean:.4f}, uploaded {status.uploaded} bytes")
    labels, operators = draw_panel(blender)
    expect(status.line() in labels and "photonfarm.open_browser" in operators, f"the panel: {labels} {operators}")
    expect(any("solid glass" in text for text in labels), f"the panel lists the add-on's notes: {labels}")

    # The unchanged scene again: the server has it, so nothing is uploaded.
    again, counted = submit_counting_upload(blender, url, worker)
    expect(again.phase == "finished" and again.state == "done", f"the second job ended {again.line()}")
    expect(again.uploaded == 0 and counted == 0, f"the second submission uploaded {counted} bytes")
    expect(again.submission.scene_id == status.submission.scene_id, "the same export, the same hash")
    print(f"second job {again.submission.id}: uploaded nothing, scene {again.submission.scene_id[:12]}")


FRESH_SESSION = """
import os, runpy, sys
import bpy
bpy.ops.wm.open_mainfile(filepath=sys.argv[1])
scene = bpy.context.scene
bpy.ops.extensions.package_install_files(filepath=sys.argv[2], repo="user_default", enable_on_install=True)
scene.eevee.taa_render_samples = int(sys.argv[5])
scene.photonfarm.photons_auto, scene.photonfarm.photons = False, int(sys.argv[6])
sys.argv = ["blender", "--", "--server", sys.argv[3], "--token", sys.argv[4], "--accept-warnings"]
try:
    runpy.run_path(os.environ["SUBMIT_HEADLESS"], run_name="__main__")
    code = 0
except SystemExit as e:
    code = e.code if isinstance(e.code, int) else 2
sys.stdout.flush()
os._exit(code)
"""


def check_fresh_session(zip_path, work, url, blend):
    """Blender opened again, the add-on installed afresh (new user folders), the same
    .blend opened, and submitted the way the README says for a headless Blender
    (clients/blender/submit_headless.py): the job is done and nothing is uploaded — the
    exporter's triangle order alone varies between sessions, and the add-on fixes it."""
    user = os.path.join(work, "fresh-user")
    env = dict(os.environ, SUBMIT_HEADLESS=os.path.join(SOURCE, "clients", "blender", "submit_headless.py"),
               BLENDER_USER_RESOURCES=user, BLENDER_USER_CONFIG=os.path.join(user, "config"),
               BLENDER_USER_SCRIPTS=os.path.join(user, "scripts"),
               BLENDER_USER_EXTENSIONS=os.path.join(user, "extensions"),
               BLENDER_USER_DATAFILES=os.path.join(user, "datafiles"))
    run = subprocess.run([sys.executable, "-c", FRESH_SESSION, blend, zip_path,
                          url, CLIENT, str(PASSES), str(PHOTONS)],
                         capture_output=True, text=True, timeout=TIMEOUT, env=env, cwd=work)
    lines = [line for line in run.stdout.splitlines() if line.startswith("photonfarm: ")]
    expect(run.returncode == 0, f"submit_headless.py exited {run.returncode}: {lines} {run.stderr[-3000:]}")
    expect("photonfarm: the server has this scene already: nothing uploaded" in lines, f"uploaded: {lines}")
    expect(any(line.startswith("photonfarm: frame 1 ") for line in lines), f"no frame: {lines}")
    print("a fresh Blender session, headless: " + "; ".join(line[12:] for line in lines[-3:]))


def check_batch(blender, photonfarm, work):
    bpy = blender.bpy
    status = blender.addon.headless.run(animation=True, accept_warnings=True)
    expect(status.phase == "finished" and status.state == "done", f"the batch ended {status.line()} {status.messages}")
    frames = status.submission.plan["frames"]
    expect(frames == [1, 2, 3] and sorted(status.frames_done) == frames, f"frames {status.frames_done}")
    sequence = bpy.data.images[status.images[0]]
    expect(len(status.images) == 1 and sequence.source == "SEQUENCE", "the frames are one image sequence")
    folder = os.path.dirname(status.submission.frame_path(frames[0]))
    expect(os.path.dirname(bpy.path.abspath(sequence.filepath)) == folder, f"the sequence reads {sequence.filepath}")
    renders = []
    for frame in frames:
        path = status.submission.frame_path(frame)
        got, size = load_exr(bpy, path)
        expect(size == (64, 48), f"frame {frame} is {size}")
        compare_with_render(bpy, photonfarm, work, status, got, frame, dict(animation=-1))
        renders.append(got)
    moved = relative_difference(renders[0], renders[-1])
    expect(moved > 0.01, f"the cube's first and last frames differ by only {moved}")
    print(f"batch {status.submission.id}: {status.line()}; first and last frames differ by {moved:.4f}")


def check_errors(blender, url, port_file_of_nothing):
    scene = blender.bpy.context.scene
    blender.configure(url, "not-the-token")
    status = blender.submit()
    expect(status.phase == "error" and "client token" in status.messages[-1], f"wrong token: {status.messages}")
    print("wrong token:", status.messages[-1])

    blender.configure("http://127.0.0.1:" + port_file_of_nothing, CLIENT)
    status = blender.submit()
    expect(status.phase == "error" and "unreachable" in status.messages[-1], f"no server: {status.messages}")
    print("no server:", status.messages[-1])

    # A scene the server refuses: every mesh disabled in renders, so the export (which
    # takes only what renders) has no triangles.
    blender.configure(url, CLIENT)
    meshes = [obj for obj in scene.objects if obj.type == "MESH"]
    for obj in meshes:
        obj.hide_render = True
    status = blender.submit()
    for obj in meshes:
        obj.hide_render = False
    expect(status.phase == "error" and "refused the scene" in status.messages[-1]
           and "no triangles" in status.messages[-1], f"refused: {status.messages}")
    print("refused scene:", status.messages[-1])

    # Cancelled from Blender while it renders.
    scene.photonfarm.passes_from_samples = False
    scene.photonfarm.passes = 100000
    expect(blender.bpy.ops.photonfarm.submit() == {"FINISHED"}, "submit")
    blender.pump(until=lambda s: s.passes >= 1)
    expect(blender.bpy.ops.photonfarm.cancel() == {"FINISHED"}, "cancel")
    status = blender.pump()
    expect(status.phase == "finished" and status.state == "cancelled", f"cancelled: {status.line()}")
    expect(any("cancelled" in m for m in status.messages), f"cancel messages {status.messages}")
    print("cancelled:", status.line())

    # Cancelled elsewhere (the browser client, the API) while Blender watches: said too.
    expect(blender.bpy.ops.photonfarm.submit() == {"FINISHED"}, "submit")
    status = blender.pump(until=lambda s: s.passes >= 1)
    request = urllib.request.Request(f"{url}/api/v1/jobs/{status.submission.id}/cancel", data=b"{}", method="POST",
                                     headers={"Authorization": "Bearer " + CLIENT,
                                              "Content-Type": "application/json"})
    urllib.request.urlopen(request, timeout=10).read()
    status = blender.pump()
    expect(status.phase == "finished" and status.state == "cancelled", f"cancelled elsewhere: {status.line()}")
    expect("the render was cancelled" in status.messages, f"cancelled elsewhere: {status.messages}")
    print("cancelled through the API:", status.line(), status.messages[-1])
    scene.photonfarm.passes_from_samples = True


def check_warnings(blender):
    """A scene the renderer will not carry whole: Blender's coat becomes
    KHR_materials_clearcoat, which photonfarm ignores and says so. The add-on shows the
    server's warning and waits; declined, nothing is queued; accepted, it renders, and the
    same scene is not asked about again."""
    bpy = blender.bpy
    bpy.data.materials["blue"].node_tree.nodes["Principled BSDF"].inputs["Coat Weight"].default_value = 0.5
    expect(bpy.ops.photonfarm.submit() == {"FINISHED"}, "submit")
    status = blender.pump(accept=False, until=lambda s: s.phase == "confirm" or not s.active)
    expect(status.phase == "confirm", f"no confirmation asked: {status.line()}")
    expect(any("clearcoat" in w for w in status.warnings), f"the server's warnings {status.warnings}")
    print("warnings shown:", status.warnings)
    labels, operators = draw_panel(blender)
    expect(status.warnings[0] in labels and "photonfarm.accept_warnings" in operators, f"the panel: {labels}")
    expect("photonfarm: " + status.line() in labels, f"the status bar: {labels}")
    expect(bpy.ops.photonfarm.cancel() == {"FINISHED"}, "cancel (decline)")
    status = blender.pump(accept=False)
    expect(status.phase == "finished" and status.state == "discarded" and status.link is None,
           f"declined: {status.line()}")
    status = blender.submit(accept=True)
    expect(status.state == "done", f"accepted: {status.line()} {status.messages}")
    expect(bpy.ops.photonfarm.submit() == {"FINISHED"}, "submit")
    status = blender.pump(accept=False, until=lambda s: s.phase == "confirm")
    expect(status.phase == "finished" and status.state == "done", f"asked again: {status.line()}")
    print("accepted warnings are not asked about again for the same scene")


def check_token_not_saved(blender, work):
    """The token is an add-on preference: a .blend saved now (uncompressed) holds the
    scene's photonfarm settings but not the token."""
    path = os.path.join(work, "shot.blend")
    expect(blender.bpy.ops.wm.save_as_mainfile(filepath=path, compress=False) == {"FINISHED"}, "save the .blend")
    with open(path, "rb") as f:
        data = f.read()
    expect(CLIENT.encode() not in data, "the client token is in the saved .blend")
    expect(b"photonfarm" in data, "the scene's photonfarm settings are saved with it")
    print(f"the saved .blend ({len(data)} bytes) holds the scene's settings, not the token")


def saved_blend(work, what):
    """A .blend of test_scene.py's scene `what` (shot, lights), built and saved by a
    Blender session of its own (this bpy), as artists' files arrive."""
    path = os.path.join(work, what + ".blend")
    run = subprocess.run([sys.executable, os.path.join(HERE, "test_scene.py"), what, path],
                         capture_output=True, text=True, timeout=TIMEOUT)
    expect(run.returncode == 0 and os.path.exists(path), f"saving {path}: {run.stdout[-1000:]} {run.stderr[-2000:]}")
    return path


def open_blend(bpy, path):
    expect(bpy.ops.wm.open_mainfile(filepath=path) == {"FINISHED"}, f"open {path}")
    return bpy.context.scene


def main():
    server_bin, photonfarm_bin, zip_path, work = sys.argv[1:5]
    os.makedirs(work, exist_ok=True)
    blend = saved_blend(work, "shot")
    # 3 x 2 tiles of 64 x 48, the last column cut
    with local_service.running_service(server_bin, photonfarm_bin, work, CLIENT, WORKER, "blender-worker",
                                       worker_args=("--tile-size", "24")) as (url, worker):
        import bpy  # noqa: F401  (before addon_utils, which bpy puts on the path)
        blender = Blender(zip_path)
        scene = open_blend(blender.bpy, blend)
        scene.eevee.taa_render_samples = PASSES  # passes follow the engine's samples
        blender.configure(url, CLIENT)
        scene.photonfarm.photons_auto = False
        scene.photonfarm.photons = PHOTONS
        check_job(blender, url, worker, photonfarm_bin, work)
        check_fresh_session(zip_path, work, url, blend)
        check_batch(blender, photonfarm_bin, work)
        check_errors(blender, url, "9")  # port 9 (discard): nothing listens on loopback
        check_warnings(blender)
        check_token_not_saved(blender, work)
        print("PASS")

def exit_after(run):
    """Runs a bpy test's main and leaves with its status, skipping bpy's teardown: the
    module build can crash in it after the glTF exporter ran (seen with bpy 4.2.23)."""
    code = 0
    try:
        run()
    except BaseException:
        import traceback
        traceback.print_exc()
        code = 1
    sys.stdout.flush()
    sys.stderr.flush()
    os._exit(code)


if __name__ == "__main__":
    exit_after(main)
