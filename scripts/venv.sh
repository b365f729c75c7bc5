#!/usr/bin/env bash
# Make (or bring up to date) the Python venv .venv with the pinned test requirements,
# and the study package python/ installed editable (command drivetrain-study).
set -euo pipefail
cd "$(dirname "$0")/.."
if [ ! -x .venv/bin/python ]; then
  python3 -m venv .venv
fi
if ! cmp -s tests/python/requirements.txt .venv/.requirements; then
  .venv/bin/pip install -q --disable-pip-version-check -r tests/python/requirements.txt
  cp tests/python/requirements.txt .venv/.requirements
fi
if [ ! -x .venv/bin/drivetrain-study ]; then
  .venv/bin/pip install -q --disable-pip-version-check --no-deps -e python
fi
