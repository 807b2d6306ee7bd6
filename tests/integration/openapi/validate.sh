#!/usr/bin/env bash
# api/openapi.yaml is one self-contained, strictly valid OpenAPI 3.1 document
# (validate_spec.py: duplicate YAML keys refused, openapi-spec-validator, local $refs
# only, the settings copy, binary bodies, operation ids, tags and typed 2xx answers).
# openapi-spec-validator from PyPI, pinned in tests/support/python-venv.sh (the venv the
# schemathesis test uses; it brings PyYAML).
#   usage: validate.sh SOURCE_DIR BUILD_DIR
set -euo pipefail
source=$1 build=$2
venv=$(bash "$source/tests/support/python-venv.sh" "$build")
"$venv/bin/python" "$source/tests/integration/openapi/validate_spec.py" "$source/api/openapi.yaml" \
  "$source/api/render_settings.schema.json" "$source/scripts/sync-openapi-settings"
