#!/usr/bin/env bash
# Set up a fresh machine (venv, pip install, libosmesa6) and run the tests.
source "$(dirname "$0")/_setup.sh"
exec python -m pytest -q "$@"
