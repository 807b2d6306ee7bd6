#!/usr/bin/env bash
# A client made from api/openapi.yaml alone drives one whole job (client_job.py, with
# the spec-driven client spec_client.py) against the real server and a real worker on
# loopback. Python from the venv of tests/support/python-venv.sh (pinned there: the
# client needs PyYAML and jsonschema, which the pinned openapi-spec-validator brings).
#   usage: client_job.sh SERVER_BINARY PHOTONFARM_BINARY SOURCE_DIR BUILD_DIR
set -euo pipefail
server=$1 photonfarm=$2 source=$3 build=$4
venv=$(bash "$source/tests/support/python-venv.sh" "$build")
work=$(mktemp -d "$build/openapi-client-run.XXXXXX")
trap 'rm -rf "$work"' EXIT
"$venv/bin/python" "$source/tests/integration/openapi/client_job.py" "$server" "$photonfarm" "$source" "$work"
