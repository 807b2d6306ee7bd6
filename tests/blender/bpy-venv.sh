#!/usr/bin/env bash
# Blender as a Python module (bpy, pinned) in a venv under the build folder, for the
# Blender add-on's tests. The wheels (bpy is about 350 MB) are downloaded once into
# ${PHOTONFARM_WHEELS:-~/.cache/photonfarm/wheels} and installed from there offline
# afterwards; the venv is made once, under a lock so that parallel tests share it.
# bpy 4.2 LTS is built for CPython 3.11 only (Debian 12's python3) on x86_64 Linux,
# macOS and Windows: elsewhere this prints why and exits 77, which CTest counts as a skip.
#   usage: bpy-venv.sh BUILD_DIR   (prints the venv's folder)
set -euo pipefail
build=$1
bpy=4.2.23
# What bpy 4.2 requires, pinned to the versions Blender 4.2 bundles (numpy 1.x: its
# modules are built against the 1.x ABI).
deps=(numpy==1.26.4 cython==3.0.11 requests==2.32.3 zstandard==0.23.0 idna==3.7 urllib3==2.2.2
      charset-normalizer==3.3.2 certifi==2024.7.4)
wheels=${PHOTONFARM_WHEELS:-$HOME/.cache/photonfarm/wheels}
venv=$build/bpy-venv
skip() { echo "SKIP: $*" >&2; exit 77; }

python=$(command -v python3.11 || command -v python3 || true)
[[ -n $python ]] || skip "no python3 to run bpy $bpy (it needs CPython 3.11)"
version=$("$python" -c 'import sys; print("%d.%d" % sys.version_info[:2])' 2>/dev/null || echo unknown)
[[ $version == 3.11 ]] || skip "bpy $bpy is built for CPython 3.11 only; $python is $version"
"$python" -c 'import venv, ensurepip' 2>/dev/null || skip "$python has no venv module (apt install python3-venv)"

mkdir -p "$build" "$wheels"
exec 9>"$build/bpy-venv.lock"
flock 9
if "$venv/bin/python" -c "import importlib.metadata as m, sys; sys.exit(m.version('bpy') != '$bpy')" 2>/dev/null; then
  echo "$venv"
  exit 0
fi
rm -rf "$venv"
"$python" -m venv "$venv"
install() {
  "$venv/bin/pip" install --disable-pip-version-check --quiet --no-index --find-links "$wheels" "bpy==$bpy" "${deps[@]}"
}
if ! install 2>/dev/null; then
  echo "bpy-venv: downloading bpy $bpy and what it needs into $wheels (once)" >&2
  # The venv's own pip (ensurepip): Debian's python3 has no pip without python3-pip.
  if ! log=$("$venv/bin/python" -m pip download --disable-pip-version-check --quiet --only-binary=:all: --no-deps \
               --index-url https://pypi.org/simple --dest "$wheels" "bpy==$bpy" "${deps[@]}" 2>&1); then
    # Offline, pip says "no matching distribution" too: a network failure is an error, not a skip.
    if grep -qiE "NewConnectionError|ConnectTimeout|ProxyError|Max retries exceeded|name resolution|Network is unreachable" <<<"$log"; then
      echo "$log" >&2
      echo "bpy-venv: could not download bpy $bpy from PyPI (no network?); the Blender test needs it once" >&2
      exit 1
    fi
    if grep -qiE "no matching distribution|could not find a version" <<<"$log"; then
      skip "PyPI has no bpy $bpy wheel for this platform ($(uname -sm), Python $version)"
    fi
    echo "$log" >&2
    exit 1
  fi
  install >&2
fi
echo "$venv"
