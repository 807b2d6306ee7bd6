#!/usr/bin/env bash
# schemathesis (PyPI, pinned below) against the live server from api/openapi.yaml: the
# client and public routes with a client token, the worker routes with a worker token.
# Installs into a venv under the build folder (PyPI only) the first time
# (tests/support/python-venv.sh, which pins the version).
#   usage: run.sh SERVER_BINARY SOURCE_DIR BUILD_DIR
# Excluded, and why:
#   GET /api/v1/jobs/{id}/events  an event stream that lasts until its job ends (no
#                                 worker here): it would hold every generated call open;
#                                 the service and load tests cover it.
# Checks excluded, and why:
#   positive_data_acceptance  a schema-valid request may name a scene or worker that does
#                             not exist, or carry bytes that are no glTF or zip: those are
#                             rightly refused (422), and a schema cannot say "exists".
#   missing_required_header   the token is given with -H, which schemathesis adds to every
#                             request, also to those this check sends without one; 401
#                             without a token is tested in service_test and trust_test.
#   unsupported_method        cpp-httplib refuses methods it does not know (QUERY) in its
#                             request-line parser with 400, before any route is matched;
#                             methods it knows (TRACE, PATCH...) get 405 with Allow.
# Phase excluded: coverage. Among its cases are undeclared methods carrying a body
# (TRACE with a PNG): cpp-httplib 0.11 reads no body for them, and although the server
# closes such a connection after its 405 (connection_guard.h), the client can see the
# close race its answer. The examples and fuzzing phases cover every declared operation.
set -euo pipefail
server=$1 source=$2 build=$3
venv=$(bash "$source/tests/support/python-venv.sh" "$build")

work=$(mktemp -d "$build/schemathesis-run.XXXXXX")
trap 'kill "$pid" 2>/dev/null || true; wait "$pid" 2>/dev/null || true; rm -rf "$work"' EXIT
"$server" --data "$work/data" --port 0 --port-file "$work/port" --client-token schema-client \
  --worker-token schema-worker --max-upload-mb 2 >"$work/server.log" 2>&1 &
pid=$!
for _ in $(seq 100); do [[ -s $work/port ]] && break; sleep 0.1; done
url=http://127.0.0.1:$(cat "$work/port")
# One real scene, so generated job submissions can name it (examples in the spec).
python3 - "$url" "$source/scenes/cornell_box.glb" <<'PY'
import sys, urllib.request
request = urllib.request.Request(sys.argv[1] + "/api/v1/scenes", data=open(sys.argv[2], "rb").read(), method="POST",
                                 headers={"Authorization": "Bearer schema-client", "Content-Type": "model/gltf-binary"})
urllib.request.urlopen(request).read()
PY

common=(--checks all --exclude-checks positive_data_acceptance,missing_required_header,unsupported_method --max-examples 25 --workers 1 --phases examples,fuzzing --seed 1
        --suppress-health-check all --warnings off)
status=0
cd "$work"  # schemathesis keeps a .schemathesis/ cache in the working directory: the scratch one
"$venv/bin/schemathesis" run "$source/api/openapi.yaml" --url "$url" -H "Authorization: Bearer schema-client" \
  "${common[@]}" --exclude-tag workers --exclude-path /api/v1/jobs/{id}/events || status=1
"$venv/bin/schemathesis" run "$source/api/openapi.yaml" --url "$url" -H "Authorization: Bearer schema-worker" \
  "${common[@]}" --include-tag workers || status=1
if ((status)); then tail -n 50 "$work/server.log"; fi
exit $status
