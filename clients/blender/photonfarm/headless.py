"""Submit and wait without Blender's event loop: in `blender -b` (and in Blender as a
Python module) a script runs before the loop would, and timers do not fire, so this
calls the add-on's timer callback (watch.tick) itself until the submission is over.
submit_headless.py is the command line around it."""

import time

import bpy

from . import watch


def run(animation=False, accept_warnings=False, report=print):
    """Submits the context's scene; returns the final watch.Status (None when Submit
    refused before starting, e.g. a bad server URL: it reported why). The scene's
    warnings are accepted only with accept_warnings; else they stop the submission."""
    if bpy.ops.photonfarm.submit(animation=animation) != {"FINISHED"}:
        return None
    said = None
    while True:
        interval = watch.tick()
        status = watch.current
        if status.line() != said:
            said = status.line()
            report("photonfarm: " + said)
        if status.phase == "confirm":
            for warning in status.warnings:
                report("photonfarm: warning: " + warning)
            if accept_warnings:
                bpy.ops.photonfarm.accept_warnings()
            else:
                report("photonfarm: not submitted; accept the warnings with --accept-warnings")
                bpy.ops.photonfarm.cancel()
        if interval is None:
            for message in status.messages:
                report("photonfarm: " + message)
            return status
        time.sleep(interval)
