#!/usr/bin/env bash
# Blender.AddonSubmitsAndWatches (submit_test.py): the add-on's zip installed into bpy
# (bpy-venv.sh; skipped, exit 77, where PyPI has no bpy wheel for this platform) against
# a real server and worker on loopback. Blender's user folders point into the run's own
# folder, so nothing lands in ~/.config/blender.
#   usage: run.sh SERVER_BINARY PHOTONFARM_BINARY SOURCE_DIR BUILD_DIR
set -euo pipefail
server=$1 photonfarm=$2 source=$3 build=$4
venv=$(bash "$source/tests/blender/bpy-venv.sh" "$build") || exit $?
work=$(mktemp -d "$build/blender-run.XXXXXX")
trap 'rm -rf "$work"' EXIT
python3 "$source/clients/blender/build_zip.py" "$work/photonfarm-blender.zip" >/dev/null
export BLENDER_USER_RESOURCES=$work/blender-user
export BLENDER_USER_CONFIG=$work/blender-user/config BLENDER_USER_SCRIPTS=$work/blender-user/scripts
export BLENDER_USER_EXTENSIONS=$work/blender-user/extensions BLENDER_USER_DATAFILES=$work/blender-user/datafiles
export TMPDIR=$work
unset PHOTONFARM_CLIENT_TOKEN
"$venv/bin/python" "$source/tests/blender/submit_test.py" "$server" "$photonfarm" "$work/photonfarm-blender.zip" "$work/run"
