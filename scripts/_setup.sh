# Shared set-up for demo.sh and test.sh (sourced, not run).
# Makes .venv, installs the project with its test extra, and installs Debian's
# libosmesa6 (offscreen GL for later renders) when it is missing and we are root.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
PY=${PYTHON:-python3.11}
command -v "$PY" >/dev/null 2>&1 || PY=python3
if command -v dpkg >/dev/null 2>&1 && ! dpkg -s libosmesa6 >/dev/null 2>&1; then
  if [ "$(id -u)" = "0" ] && command -v apt-get >/dev/null 2>&1; then
    (apt-get update -qq && apt-get install -y -qq libosmesa6 >/dev/null) \
      || echo "setup: could not install libosmesa6 (offscreen rendering will be unavailable)" >&2
  fi
fi
if [ ! -x .venv/bin/python ]; then
  "$PY" -m venv .venv
fi
stamp=.venv/.installed-$(cat pyproject.toml | sha1sum | cut -c1-12)
if [ ! -f "$stamp" ]; then
  .venv/bin/python -m pip install -q --upgrade pip >/dev/null
  .venv/bin/python -m pip install -q -e ".[test]"
  rm -f .venv/.installed-*; touch "$stamp"
fi
export MUJOCO_GL=${MUJOCO_GL:-osmesa}
export PATH="$PWD/.venv/bin:$PATH"
