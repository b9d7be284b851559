#!/usr/bin/env bash
# The Python package in CI: a fresh virtual environment, the package built from this checkout
# by pip (maturin from PyPI, build isolation), numpy and pytest from PyPI, then the pytest
# suite. Nothing preinstalled is assumed but python3 with venv. The extension builds in the
# workspace's target folder (CARGO_TARGET_DIR if set), so the crates the test command built
# are reused; the tests compare with the release CLI built there.
set -euo pipefail
cd "$(dirname "$0")/../.."
target="${CARGO_TARGET_DIR:-$PWD/target}"
venv="$target/python-ci-venv"
rm -rf "$venv"
python3 -m venv "$venv"
"$venv/bin/python" -m pip install -q "./crates/python[test]"
# From another folder, so `import shapeplan` is the installed package.
cd "$target" && "$venv/bin/python" -m pytest -q "$OLDPWD/crates/python/tests"
