"""Submit a .blend to photonfarm from a shell, with Blender in the background and the
add-on installed (README.md):

    blender -b shot.blend --python clients/blender/submit_headless.py -- \\
        --server http://127.0.0.1:8080 [--token T] [--animation] [--accept-warnings]

The token may come from $PHOTONFARM_CLIENT_TOKEN instead. The frames land in
//photonfarm/<scene>/<job or batch id>/frame_####.exr beside the .blend. Exit status 0 when every frame
is done, 1 otherwise, 2 for bad arguments or a missing add-on."""

import argparse
import sys

import bpy


def addon_module():
    for name in bpy.context.preferences.addons.keys():
        if name == "photonfarm" or name.endswith(".photonfarm"):
            return name, sys.modules[name]
    sys.exit("photonfarm add-on not enabled: install clients/blender's zip first (README.md)")


def main():
    argv = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else []
    parser = argparse.ArgumentParser(prog="submit_headless.py")
    parser.add_argument("--server", help="server URL (default: the add-on preferences')")
    parser.add_argument("--token", help="client token (default: the preferences' or $PHOTONFARM_CLIENT_TOKEN)")
    parser.add_argument("--animation", action="store_true", help="the frame range as a batch")
    parser.add_argument("--accept-warnings", action="store_true", help="submit a scene with warnings anyway")
    args = parser.parse_args(argv)
    name, module = addon_module()
    prefs = bpy.context.preferences.addons[name].preferences
    if args.server:
        prefs.server_url = args.server
    if args.token:
        prefs.token = args.token
    from importlib import import_module
    headless = import_module(name + ".headless")
    status = headless.run(animation=args.animation, accept_warnings=args.accept_warnings)
    ok = status is not None and status.state == "done"
    if ok:
        for frame in status.frames_done:
            print("photonfarm: frame", frame, status.submission.frame_path(frame))
    sys.stdout.flush()
    sys.exit(0 if ok else 1)


if __name__ == "__main__":
    main()
