"""The main-thread side of a submission: a bpy.app.timers callback drains the
submission's queue and turns its messages into Blender state — the progress the panel
and the status bar show, the preview image the Image Editor shows, the finished EXRs
as images (frames as an image sequence). The network runs on the submission's thread;
this side never waits on it."""

import bpy

PREVIEW_IMAGE = "photonfarm preview"
TICK_SECONDS = 0.25


class Status:
    """What the panel and the status bar draw. Plain Python: not saved in the .blend."""

    def __init__(self, submission, notes):
        self.submission = submission
        self.phase = "uploading"  # uploading, confirm, queued, running, finished, error
        self.state = None  # the server's job or batch state
        self.notes = list(notes)  # the add-on's own warnings
        self.warnings = []  # the server's warnings about the scene
        self.messages = []  # errors and notes a person can act on
        self.uploaded = None  # bytes uploaded for this submission (0: the server had the scene)
        self.passes = self.passes_total = 0
        self.error_estimate = self.eta = None
        self.counts = {}
        self.link = None
        self.images = []  # names in bpy.data.images, in frame order
        self.frames_done = []
        self.settings = None  # the RenderSettings sent (each frame's time added by the server)
        self.scene_path = None  # the .glb uploaded, kept beside the frames

    @property
    def active(self):
        return self.phase in ("uploading", "confirm", "queued", "running")

    def line(self):
        """One line for the status bar and the panel's header."""
        if self.phase == "uploading":
            return "uploading the scene"
        if self.phase == "confirm":
            return f"the scene has {len(self.warnings)} warning(s): Submit Anyway or Cancel"
        if self.phase == "error":
            return "error: " + (self.messages[-1] if self.messages else "?")
        text = f"{self.state or self.phase}"
        if self.passes_total:
            text += f", pass {self.passes}/{self.passes_total}"
        if self.error_estimate is not None:
            text += f", error {self.error_estimate:.4f}"
        if self.eta is not None and self.active:
            text += f", ETA {self.eta:.0f} s"
        if self.counts and self.submission.plan["kind"] == "batch":
            done = self.counts.get("done", 0)
            text += f", {done}/{len(self.submission.plan['frames'])} frames"
        return text


current = None  # the Status of the latest submission


def start(status):
    global current
    current = status
    status.submission.start()
    if not bpy.app.timers.is_registered(tick):
        bpy.app.timers.register(tick, first_interval=0.1, persistent=True)  # on across File > Open


def tick():
    """The timer: applies every waiting message; returns the next interval, or None to
    stop once the submission's thread has ended and its queue is empty."""
    status = current
    if status is None:
        return None
    for kind, data in status.submission.drain():
        _apply(status, kind, data)
    _redraw()
    if status.submission.alive() or not status.submission.messages.empty():
        return TICK_SECONDS
    if status.active:  # the thread ended without a last word: say so
        status.phase = "error"
        status.messages.append("the submission stopped unexpectedly")
    return None


def _apply(status, kind, data):
    if kind == "scene":
        status.warnings = data["warnings"]
        status.uploaded = data["bytes"]
        status.messages.append(f"uploaded the scene ({data['bytes']} bytes)" if data["bytes"]
                               else "the server has this scene already: nothing uploaded")
    elif kind == "confirm":
        status.phase = "confirm"
    elif kind == "queued":
        status.phase, status.state, status.link = "queued", "queued", data["link"]
    elif kind == "state":
        status.state = data["state"]
        status.phase = "running"
    elif kind == "progress":
        status.phase = "running"
        status.passes, status.passes_total = data["passes"], data["passes_total"]
        status.error_estimate, status.eta = data["error_estimate"], data["eta"]
        status.counts = data.get("counts", status.counts)
        status.state = data.get("state") or status.state  # a batch's progress carries its state
    elif kind == "preview":
        _show_preview(data["pixels"])
    elif kind == "frame":
        _load_frame(status, data["frame"], data["path"])
    elif kind == "note":
        status.messages.append(data["message"])
    elif kind == "finished":
        status.phase, status.state = "finished", data["state"]
        if data.get("message"):
            status.messages.append(data["message"])
        if data["state"] == "cancelled":
            status.messages.append("the render was cancelled")
    elif kind == "error":
        status.phase = "error"
        status.messages.append(data["message"])


def _show_preview(pixels):
    height, width = pixels.shape[:2]
    image = bpy.data.images.get(PREVIEW_IMAGE)
    if image is None:
        image = bpy.data.images.new(PREVIEW_IMAGE, width, height, float_buffer=True)
    elif tuple(image.size) != (width, height):
        image.scale(width, height)
    image.pixels.foreach_set(pixels.ravel())
    image.update()
    _show_in_image_editor(image)


def _load_frame(status, frame, path):
    """A job's EXR as its own image; a batch's frames as one image sequence that grows
    as frames arrive (Blender reads each frame's file when it is shown)."""
    submission = status.submission
    status.frames_done.append(frame)
    if submission.plan["kind"] == "job":
        image = bpy.data.images.load(path, check_existing=False)
        image.name = f"photonfarm {submission.id} frame {frame}"
        status.images.append(image.name)
        _show_in_image_editor(image)
        return
    name = f"photonfarm {submission.id}"
    image = bpy.data.images.get(name)
    if image is None:
        image = bpy.data.images.load(path, check_existing=False)
        image.name = name
        image.source = "SEQUENCE"
        status.images.append(image.name)
    else:
        image.reload()
    _show_in_image_editor(image, frames=submission.plan["frames"])


def _show_in_image_editor(image, frames=None):
    """In every Image Editor that shows nothing or an earlier photonfarm image."""
    wm = bpy.context.window_manager
    for window in (wm.windows if wm else []):
        for area in window.screen.areas:
            if area.type != "IMAGE_EDITOR":
                continue
            space = area.spaces.active
            if space.image is None or space.image.name.startswith("photonfarm"):
                space.image = image
                if frames:
                    user = space.image_user
                    user.frame_start, user.frame_offset = 1, 0  # file number = scene frame
                    user.frame_duration = frames[-1]
                    user.use_auto_refresh = True
            area.tag_redraw()


def _redraw():
    wm = bpy.context.window_manager
    for window in (wm.windows if wm else []):
        for area in window.screen.areas:
            if area.type in ("PROPERTIES", "STATUSBAR"):
                area.tag_redraw()


def draw_status_bar(self, context):
    if current is not None and (current.active or current.phase == "error"):
        self.layout.label(text="photonfarm: " + current.line(), icon="RENDER_STILL")
