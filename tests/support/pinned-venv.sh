#!/usr/bin/env bash
# A venv of pinned PyPI packages under the build folder, made the first time and again
# whenever a pin changes, under a lock so that parallel tests share it. The test
# command's tools name their pins in the scripts that call this one (python-venv.sh,
# openapi-client-venv.sh); each gets a venv of its own, since they pin different
# versions of the same libraries.
#   usage: pinned-venv.sh BUILD_DIR NAME PACKAGE==VERSION...   (prints the venv's folder)
set -euo pipefail
build=$1
name=$2
shift 2
venv=$build/$name
mkdir -p "$build"
exec 9>"$build/$name.lock"
flock 9
if ! "$venv/bin/python" - "$@" 2>/dev/null <<'PY'; then
import importlib.metadata as m, sys
sys.exit(any(m.version(p.split("==")[0]) != p.split("==")[1] for p in sys.argv[1:]))
PY
  python3 -m venv "$venv"
  "$venv/bin/pip" install --quiet --disable-pip-version-check --index-url https://pypi.org/simple "$@" >&2
fi
echo "$venv"
