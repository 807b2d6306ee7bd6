"""One submission's network side, on its own thread: look the scene up by its hash and
upload it only when the server lacks it, wait for the person to accept the scene's
warnings, queue the job or batch, follow its event stream (reconnecting with
Last-Event-ID), paint the tiles, download each finished frame's EXR.

The thread never touches bpy. It takes plain data and hands plain data back through
`messages`, a queue the add-on's timer drains on Blender's main thread (watch.py)."""

import hashlib
import os
import queue
import threading
import time
import uuid

from . import api_client, event_stream, tile_set

FINISHED_JOB = ("done", "failed", "cancelled")
FINISHED_BATCH = ("done", "failed", "cancelled", "partial")


class Submission:
    """plan: {"kind": "job"|"batch", "request": the JobCreate/BatchCreate body without its
    scene, "frames": Blender frame numbers in frame order, "width", "height"};
    out_dir: where the EXRs go, as <job or batch id>/<stem>_<frame:04d>.exr (an image
    sequence of its own for each submission)."""

    def __init__(self, client, glb, plan, out_dir, stem, confirm_warnings, accepted_scenes):
        self.client, self.glb, self.plan = client, glb, plan
        self.out_dir, self.stem = out_dir, stem
        self.confirm_warnings = confirm_warnings
        self.accepted_scenes = accepted_scenes  # scene ids whose warnings were accepted before
        self.scene_id = hashlib.sha256(glb).hexdigest()
        self.kind = "jobs" if plan["kind"] == "job" else "batches"
        self.messages = queue.Queue()
        self.id = None  # the job or batch, once queued
        self._go, self._stop = threading.Event(), threading.Event()
        self._queued = threading.Lock()  # one of cancel() and _queue() asks the server to cancel
        self._thread = threading.Thread(target=self._run, name="photonfarm submission", daemon=True)

    # ---- Called from the main thread ----

    def start(self):
        self._thread.start()

    def alive(self):
        return self._thread.is_alive()

    def accept_warnings(self):
        self._go.set()

    def cancel(self):
        """Before queueing: stop here. After: ask the server (its own short thread, so the
        UI does not wait); the event stream then says cancelled."""
        with self._queued:
            self._stop.set()
            self._go.set()
            queued = self.id is not None
        if queued:
            threading.Thread(target=self._cancel_on_server, daemon=True).start()

    def drain(self):
        while True:
            try:
                yield self.messages.get_nowait()
            except queue.Empty:
                return

    def frame_path(self, frame):
        """Known once queued (the id names the folder)."""
        return os.path.join(self.out_dir, self.id, f"{self.stem}_{frame:04d}.exr")

    # ---- The thread ----

    def _post(self, what, /, **data):
        self.messages.put((what, data))

    def _run(self):
        try:
            scene = self._scene()
            if not self._accepted(scene):
                self._post("finished", state="discarded", message="not submitted: cancelled before it was queued")
                return
            queued = self._queue(scene["id"])
            if self.plan["kind"] == "job":
                self._watch_job(queued["id"], self.plan["frames"][0])
            else:
                self._watch_batch(queued)
        except api_client.FarmError as e:
            self._post("error", kind=e.kind, message=str(e))
        except Exception as e:  # a bug: said, never a silent dead thread
            self._post("error", kind="internal", message=f"{type(e).__name__}: {e}")

    def _scene(self):
        scene = self.client.scene(self.scene_id)
        uploaded = scene is None
        if uploaded:
            scene = self.client.upload_scene(self.glb)
        self._post("scene", scene=scene, warnings=self.relevant_warnings(scene),
                   bytes=len(self.glb) if uploaded else 0)
        return scene

    def relevant_warnings(self, scene):
        """The scene's warnings that hold for this request. The server loads a scene at rest,
        so an animated one warns that its animations are not applied; a request that gives
        each frame its time (scene/gltf_loader.cpp's "no time given") applies them."""
        timed = self.plan["kind"] == "batch" or "time" in self.plan["request"].get("settings", {})
        return [w for w in scene.get("warnings") or [] if not (timed and "no time given" in w)]

    def _accepted(self, scene):
        warnings = self.relevant_warnings(scene)
        if not warnings or not self.confirm_warnings or scene["id"] in self.accepted_scenes:
            return not self._stop.is_set()
        self._post("confirm", warnings=warnings)
        self._go.wait()
        return not self._stop.is_set()

    def _queue(self, scene_id):
        body = dict(self.plan["request"], scene=scene_id)
        key = "blender-" + uuid.uuid4().hex  # guards retries of this one request only
        if self.plan["kind"] == "job":
            queued = self.client.create_job(body, key)
        else:
            queued = self.client.create_batch(body, key)
        jobs = [queued["id"]] if self.plan["kind"] == "job" else queued.get("jobs", [])
        self._post("queued", id=queued["id"], jobs=jobs, link=self.client.browser_link(jobs[0]) if jobs else None)
        with self._queued:
            self.id = queued["id"]
            stopped = self._stop.is_set()
        if stopped:  # cancelled while the request was on its way
            self._cancel_on_server()
        return queued

    def _cancel_on_server(self):
        try:
            self.client.cancel(self.kind, self.id)
        except api_client.FarmError as e:
            if e.status == 409:
                self._post("note", message="nothing to cancel: it had already finished")
            else:
                self._post("note", message=f"cancel failed: {e}")

    def _follow(self, kind, some_id, on_event, is_over):
        """Reads the event stream until on_event says it is over, reconnecting after a
        dropped connection with the last event id (a few tries, backing off). A stream
        that ends without the last event is asked after with is_over (the server closes
        a finished job's stream)."""
        last, failures = 0, 0
        while True:
            try:
                with self.client.events(kind, some_id, last) as stream:
                    for event_id, name, data in event_stream.read_events(stream):
                        last = event_id if event_id is not None else last
                        failures = 0
                        if on_event(name, data):
                            return
                if is_over():
                    return
            except api_client.FarmError as e:
                if e.kind != "unreachable" or failures >= 5:
                    raise
            except OSError as e:  # the connection dropped mid-stream
                if failures >= 5:
                    raise api_client.FarmError("unreachable", f"lost the server's event stream: {e}") from None
            failures += 1
            time.sleep(min(8.0, 0.5 * 2 ** failures))

    def _watch_job(self, job_id, frame):
        canvas = tile_set.new_canvas(self.plan["width"], self.plan["height"])
        pace = _Pace()
        version = [0]
        state = [None]

        def on_event(name, data):
            if name == "progress":
                self._post("progress", passes=data.get("passes", 0), passes_total=data.get("passesTotal", 0),
                           error_estimate=data.get("errorEstimate"), eta=pace.eta(data))
            elif name == "tiles":
                self._paint(job_id, canvas, version)
            elif name == "state":
                state[0] = data.get("state")
                self._post("state", state=state[0])
                return state[0] in FINISHED_JOB
            return False

        self._follow("jobs", job_id, on_event, lambda: self.client.job(job_id)["state"] in FINISHED_JOB)
        self._finish_frame(job_id, frame)
        job = self.client.job(job_id)
        self._post("finished", state=job["state"], message=job.get("error") or "")

    def _paint(self, job_id, canvas, version):
        body = self.client.tiles(job_id, version[0])
        pass_, version[0], count = tile_set.paint(canvas, body)
        if count:
            self._post("preview", job=job_id, passes=pass_, pixels=canvas.copy())

    def _finish_frame(self, job_id, frame):
        job = self.client.job(job_id)
        if job["state"] != "done":
            if job["state"] == "failed":
                self._post("note", message=f"frame {frame} failed: {job.get('error') or 'no reason given'}")
            return
        path = self.frame_path(frame)
        os.makedirs(os.path.dirname(path), exist_ok=True)
        with open(path + ".part", "wb") as f:
            f.write(self.client.result_exr(job_id))
        os.replace(path + ".part", path)
        self._post("frame", frame=frame, job=job_id, path=path)

    def _watch_batch(self, batch):
        frames = self.plan["frames"]
        jobs = batch.get("jobs") or []
        canvases, versions, running = {}, {}, [None]
        pace = _Pace()

        def on_event(name, data):
            if name == "frame":
                index, state = data.get("frame"), data.get("state")
                if state == "running":
                    running[0] = data.get("job")
                if state in FINISHED_JOB:
                    self._finish_frame(data["job"], frames[index])
            elif name == "progress":
                self._post("progress", passes=data.get("passes", 0), passes_total=data.get("passesTotal", 0),
                           error_estimate=None, eta=pace.eta(data),
                           counts=data.get("counts", {}), state=data.get("state"))
                job = running[0]
                if job:  # the live frame's tiles
                    canvas = canvases.setdefault(job, tile_set.new_canvas(self.plan["width"], self.plan["height"]))
                    self._paint(job, canvas, versions.setdefault(job, [0]))
                return data.get("state") in FINISHED_BATCH
            return False

        self._follow("batches", batch["id"], on_event,
                     lambda: self.client.batch(batch["id"])["state"] in FINISHED_BATCH)
        final = self.client.batch(batch["id"])
        counts = final.get("counts", {})
        summary = ", ".join(f"{n} {s}" for s, n in sorted(counts.items()) if n)
        self._post("finished", state=final["state"], message=f"{len(jobs)} frames: {summary}")


class _Pace:
    """ETA from the passes seen so far on this client's clock."""

    def __init__(self):
        self.start = None

    def eta(self, progress):
        passes, total = progress.get("passes", 0), progress.get("passesTotal", 0)
        now = time.monotonic()
        if self.start is None or passes < self.start[1]:
            self.start = (now, passes)
            return None
        done = passes - self.start[1]
        if done <= 0 or total <= passes:
            return 0.0 if total and total <= passes else None
        return (now - self.start[0]) / done * (total - passes)
