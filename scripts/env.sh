# Source this file to use the Python module vtolkit from the build tree:
#     source scripts/env.sh            # the release build (build/release)
#     VTOLKIT_BUILD_DIR=build/other source scripts/env.sh
# It prepends <build>/python to PYTHONPATH (the built vtolkit/_core*.so sits there beside the
# package's .py files, copied at build time), exports VTOLKIT_BIN (the CLI) and defines
# VTOLKIT_PYTHON, Debian's interpreter: the python3 first on PATH may lack numpy and matplotlib.
#     "$VTOLKIT_PYTHON" -c 'import vtolkit; print(vtolkit.simulate("scenarios/thesis/fig3_6.yaml"))'
_vtolkit_root="$(cd "$(dirname "${BASH_SOURCE[0]:-$0}")/.." && pwd)"
_vtolkit_build="${VTOLKIT_BUILD_DIR:-$_vtolkit_root/build/release}"
case "$_vtolkit_build" in /*) ;; *) _vtolkit_build="$_vtolkit_root/$_vtolkit_build" ;; esac
if [ ! -d "$_vtolkit_build/python/vtolkit" ]; then
  echo "scripts/env.sh: $_vtolkit_build/python/vtolkit does not exist; build first (make build)" >&2
fi
export PYTHONPATH="$_vtolkit_build/python${PYTHONPATH:+:$PYTHONPATH}"
export VTOLKIT_BIN="$_vtolkit_build/vtolkit"
export VTOLKIT_PYTHON=/usr/bin/python3
unset _vtolkit_root _vtolkit_build
