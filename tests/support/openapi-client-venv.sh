#!/usr/bin/env bash
# The generator of OpenApi.GeneratedPythonClientDrivesAJobAndABatch, pinned, from PyPI
# into a venv of its own under the build folder (tests/support/pinned-venv.sh; not
# python-venv.sh's, whose schemathesis pins other versions of the same libraries):
#   openapi-python-client  writes a Python client from api/openapi.yaml; what it brings
#                          (httpx, attrs) is all the generated client needs to run
#   usage: openapi-client-venv.sh BUILD_DIR   (prints the venv's folder)
set -euo pipefail
exec bash "$(dirname "${BASH_SOURCE[0]}")/pinned-venv.sh" "$1" openapi-client-venv openapi-python-client==0.29.1
