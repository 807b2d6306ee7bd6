#!/usr/bin/env bash
# The test command's Python tools, pinned, from PyPI into one venv under the build
# folder (tests/support/pinned-venv.sh):
#   schemathesis          the live server against api/openapi.yaml
#   openapi-spec-validator  api/openapi.yaml is valid OpenAPI 3.1; what it brings (PyYAML,
#                           openapi-schema-validator) is also all the spec-driven client of
#                           OpenApi.ClientFromSpecDrivesAJob needs (tests/integration/openapi)
#   usage: python-venv.sh BUILD_DIR   (prints the venv's folder)
set -euo pipefail
exec bash "$(dirname "${BASH_SOURCE[0]}")/pinned-venv.sh" "$1" schemathesis-venv \
  schemathesis==4.32.5 openapi-spec-validator==0.9.0
