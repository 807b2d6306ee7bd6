#!/usr/bin/env bash
# api/openapi.yaml is valid OpenAPI 3.1: openapi-spec-validator (PyPI, pinned in
# tests/support/python-venv.sh, the venv the schemathesis test uses).
#   usage: validate.sh SOURCE_DIR BUILD_DIR
set -euo pipefail
source=$1 build=$2
venv=$(bash "$source/tests/support/python-venv.sh" "$build")
"$venv/bin/python" - "$source/api/openapi.yaml" <<'PY'
import sys
from openapi_spec_validator import validate
from openapi_spec_validator.readers import read_from_filename
from openapi_spec_validator.validation import OpenAPIV31SpecValidator

spec, base = read_from_filename(sys.argv[1])
if spec.get("openapi", "").split(".")[:2] != ["3", "1"]:
    sys.exit(f"{sys.argv[1]}: openapi is {spec.get('openapi')!r}, not 3.1")
validate(spec, base_uri=base, cls=OpenAPIV31SpecValidator)
# Binary bodies the 3.1 way: contentMediaType, not 3.0's format: binary.
def walk(node, path):
    if isinstance(node, dict):
        if node.get("format") == "binary":
            sys.exit(f"{'/'.join(path)}: format: binary is OpenAPI 3.0; use contentMediaType")
        for k, v in node.items():
            walk(v, path + [str(k)])
    elif isinstance(node, list):
        for i, v in enumerate(node):
            walk(v, path + [str(i)])
walk(spec, ["#"])
print(f"{sys.argv[1]}: valid OpenAPI {spec['openapi']}")
PY
