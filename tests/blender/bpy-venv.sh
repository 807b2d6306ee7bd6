#!/usr/bin/env bash
# Blender as a Python module (bpy, pinned) in a venv under the build folder, for the
# Blender add-on's tests, one venv per Blender the tests run on (BPY_VERSIONS below).
# The wheels (bpy is 350-400 MB) are downloaded once into
# ${PHOTONFARM_WHEELS:-~/.cache/photonfarm/wheels} and installed from there offline
# afterwards; each venv is made once, under a lock so that parallel tests share it.
# Each bpy is built for one CPython minor version, on x86_64 Linux, macOS and Windows:
#   4.2 LTS and 5.0: CPython 3.11 (Debian 12's python3);
#   5.1 and later:   CPython 3.13, which Debian 12 does not package. It is taken from
#                    $PHOTONFARM_PYTHON3_13, else python3.13 on PATH, else a pyenv
#                    build of 3.13 on this machine. None of the package registries this
#                    project reaches brings one to Debian 12: PyPI ships no interpreters,
#                    npm's portable-python downloads its build from GitHub when it
#                    installs, and Debian 13's python3.13 is built for a newer glibc.
# Where the Python or the wheel is missing this prints why and exits 77, which CTest
# counts as a skip.
#   usage: bpy-venv.sh BUILD_DIR VERSION   (prints the venv's folder)
#          bpy-venv.sh BUILD_DIR           (every version; prints nothing; 77 only if
#                                           every one was skipped)
set -euo pipefail
build=$1
BPY_VERSIONS=(4.2.23 5.0.1 5.2.6)

if (($# < 2)); then
  ran=0
  for version in "${BPY_VERSIONS[@]}"; do
    rc=0
    bash "$0" "$build" "$version" >/dev/null || rc=$?
    if ((rc == 0)); then ran=1; elif ((rc != 77)); then exit "$rc"; fi
  done
  ((ran)) || exit 77
  exit 0
fi

bpy=$2
case $bpy in
  4.2.23|5.0.1)
    # What bpy 4.2 and 5.0 require, pinned to the versions Blender 4.2 bundles (numpy
    # 1.x: their modules are built against the 1.x ABI).
    want=3.11 venv=$build/bpy-venv
    [[ $bpy == 4.2.23 ]] || venv=$build/bpy-venv-$bpy
    deps=(numpy==1.26.4 cython==3.0.11 requests==2.32.3 zstandard==0.23.0 idna==3.7 urllib3==2.2.2
          charset-normalizer==3.3.2 certifi==2024.7.4) ;;
  5.2.6)
    # bpy 5.2 asks for numpy >= 2.2 and cattrs besides.
    want=3.13 venv=$build/bpy-venv-$bpy
    deps=(numpy==2.2.6 cython==3.3.2 requests==2.34.2 zstandard==0.26.0 cattrs==26.2.1 attrs==26.1.0
          typing-extensions==4.16.0 idna==3.22 urllib3==2.8.1 charset-normalizer==3.5.3
          certifi==2026.10.19.post1) ;;
  *) echo "bpy-venv: no pins for bpy $bpy (known: ${BPY_VERSIONS[*]})" >&2; exit 2 ;;
esac
wheels=${PHOTONFARM_WHEELS:-$HOME/.cache/photonfarm/wheels}
skip() { echo "SKIP: $*" >&2; exit 77; }

minor() { "$1" -c 'import sys; print("%d.%d" % sys.version_info[:2])' 2>/dev/null || true; }
find_python() {  # a CPython of version $want that runs, or nothing
  local candidates=()
  if [[ $want == 3.11 ]]; then
    candidates=(/usr/bin/python3.11 "$(command -v python3.11 || true)" "$(command -v python3 || true)")
  else
    candidates=("${PHOTONFARM_PYTHON3_13:-}" "$(command -v python3.13 || true)" /usr/bin/python3.13
                /usr/local/bin/python3.13)
    local root
    root=$(pyenv root 2>/dev/null || echo "$HOME/.pyenv")
    for p in "$root"/versions/3.13*/bin/python3.13; do [[ -x $p ]] && candidates+=("$p"); done
  fi
  for p in "${candidates[@]}"; do
    [[ -n $p && -x $p && $(minor "$p") == "$want" ]] && { echo "$p"; return 0; }
  done
  return 0
}
python=$(find_python)
if [[ -z $python ]]; then
  [[ $want == 3.11 ]] && skip "bpy $bpy is built for CPython 3.11 only, and this machine has none"
  skip "bpy $bpy is built for CPython 3.13 only, and this machine has none (Debian 12 packages 3.11;" \
       "PyPI ships no interpreters); set PHOTONFARM_PYTHON3_13 to a CPython 3.13 to run it"
fi
"$python" -c 'import venv, ensurepip' 2>/dev/null || skip "$python has no venv module (apt install python3-venv)"

mkdir -p "$build" "$wheels"
exec 9>"$venv.lock"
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
      echo "bpy-venv: could not download bpy $bpy from PyPI (no network?); the Blender tests need it once" >&2
      exit 1
    fi
    if grep -qiE "no matching distribution|could not find a version" <<<"$log"; then
      skip "PyPI has no bpy $bpy wheel for this platform ($(uname -sm), Python $want)"
    fi
    echo "$log" >&2
    exit 1
  fi
  install >&2
fi
echo "$venv"
