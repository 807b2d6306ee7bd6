#!/usr/bin/env bash
# The test command's Python tools, pinned, from PyPI into one venv under the build
# folder (installed the first time, under a lock so that parallel tests share it):
#   schemathesis          the live server against api/openapi.yaml
#   openapi-spec-validator  api/openapi.yaml is valid OpenAPI 3.1; what it brings (PyYAML,
#                           openapi-schema-validator) is also all the spec-driven client of
#                           OpenApi.ClientFromSpecDrivesAJob needs (tests/integration/openapi)
#   usage: python-venv.sh BUILD_DIR   (prints the venv's folder)
set -euo pipefail
build=$1
schemathesis=4.32.5
validator=0.9.0
venv=$build/schemathesis-venv
mkdir -p "$build"
exec 9>"$build/schemathesis-venv.lock"
flock 9
if ! "$venv/bin/schemathesis" --version 2>/dev/null | grep -q "$schemathesis" ||
   ! "$venv/bin/python" -c "import importlib.metadata as m, sys; sys.exit(m.version('openapi-spec-validator') != '$validator')" 2>/dev/null; then
  python3 -m venv "$venv"
  "$venv/bin/pip" install --quiet --disable-pip-version-check --index-url https://pypi.org/simple \
    "schemathesis==$schemathesis" "openapi-spec-validator==$validator" >&2
fi
echo "$venv"
