#!/usr/bin/env bash
# The generator of OpenApi.GeneratedPythonClientDrivesAJobAndABatch, pinned, from PyPI
# into a venv of its own under the build folder (installed the first time, under a lock
# so that parallel tests share it; like python-venv.sh, whose schemathesis pins other
# versions of the same libraries):
#   openapi-python-client  writes a Python client from api/openapi.yaml; what it brings
#                          (httpx, attrs) is all the generated client needs to run
#   usage: openapi-client-venv.sh BUILD_DIR   (prints the venv's folder)
set -euo pipefail
build=$1
generator=0.29.1
venv=$build/openapi-client-venv
mkdir -p "$build"
exec 9>"$build/openapi-client-venv.lock"
flock 9
if ! "$venv/bin/python" -c "import importlib.metadata as m, sys; sys.exit(m.version('openapi-python-client') != '$generator')" 2>/dev/null; then
  python3 -m venv "$venv"
  "$venv/bin/pip" install --quiet --disable-pip-version-check --index-url https://pypi.org/simple \
    "openapi-python-client==$generator" >&2
fi
echo "$venv"
