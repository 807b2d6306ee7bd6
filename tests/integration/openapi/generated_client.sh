#!/usr/bin/env bash
# A Python client generated from api/openapi.yaml by openapi-python-client (PyPI,
# pinned in tests/support/openapi-client-venv.sh) drives a job and a batch against the
# real server and a real worker on loopback (generated_client_job.py). The client is
# generated afresh on every run into BUILD_DIR/openapi-python-client/photonfarm_client,
# with the generator's defaults (a user's first try), and never checked in.
#   usage: generated_client.sh SERVER_BINARY PHOTONFARM_BINARY SOURCE_DIR BUILD_DIR
set -euo pipefail
server=$1 photonfarm=$2 source=$3 build=$4
venv=$(realpath "$(bash "$source/tests/support/openapi-client-venv.sh" "$build")")  # absolute: the hooks run in the output
out=$build/openapi-python-client
rm -rf "$out"
mkdir -p "$out"
# --meta none: the package alone (no pyproject); its post-hooks run ruff, from the venv.
PATH="$venv/bin:$PATH" "$venv/bin/openapi-python-client" generate --path "$source/api/openapi.yaml" \
  --output-path "$out/photonfarm_client" --meta none >"$out/generate.log" 2>&1 || {
  cat "$out/generate.log"
  exit 1
}
work=$(mktemp -d "$build/generated-client-run.XXXXXX")
trap 'rm -rf "$work"' EXIT
"$venv/bin/python" "$source/tests/integration/openapi/generated_client_job.py" "$server" "$photonfarm" \
  "$source" "$work" "$out" "$out/generate.log"
