#!/usr/bin/env bash
# One of the add-on's bpy tests (submit_test.py: Blender.AddonSubmitsAndWatches,
# lights_test.py: Blender.LightsMatchCycles) in one bpy (bpy-venv.sh; skipped, exit 77,
# where this machine cannot install it): the add-on's zip installed into it against a
# real server and worker on loopback. Blender's user folders point into the run's own
# folder, so nothing lands in ~/.config/blender.
#   usage: run.sh SERVER_BINARY PHOTONFARM_BINARY SOURCE_DIR BUILD_DIR [BPY_VERSION [SCRIPT]]
set -euo pipefail
server=$1 photonfarm=$2 source=$3 build=$4 version=${5:-4.2.23} script=${6:-submit_test.py}
venv=$(bash "$source/tests/blender/bpy-venv.sh" "$build" "$version") || exit $?
work=$(mktemp -d "$build/blender-run.XXXXXX")
trap 'rm -rf "$work"' EXIT
python3 "$source/clients/blender/build_zip.py" "$work/photonfarm-blender.zip" >/dev/null
export BLENDER_USER_RESOURCES=$work/blender-user
export BLENDER_USER_CONFIG=$work/blender-user/config BLENDER_USER_SCRIPTS=$work/blender-user/scripts
export BLENDER_USER_EXTENSIONS=$work/blender-user/extensions BLENDER_USER_DATAFILES=$work/blender-user/datafiles
export TMPDIR=$work
unset PHOTONFARM_CLIENT_TOKEN
echo "bpy $version ($venv)"
"$venv/bin/python" "$source/tests/blender/$script" "$server" "$photonfarm" "$work/photonfarm-blender.zip" "$work/run"
