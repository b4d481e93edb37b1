#!/usr/bin/env bash
# The release wheel as a user gets it: `maturin build --release` (through
# pip's build of ./python), installed into a fresh virtual environment with
# no Rust toolchain on PATH, where README's Python example runs
# (tests/test_readme.py) and the wheel is abi3 (one wheel for CPython >= 3.9).
# PYTHON picks the interpreter (default python3).
set -euo pipefail
cd "$(dirname "$0")/.."
python="${PYTHON:-python3}"
work="$PWD/target/wheel-check"
rm -rf "$work/dist" "$work/venv"
mkdir -p "$work"
# Its own target folder: the release build shares nothing with the dev one.
CARGO_TARGET_DIR="$work/target" "$python" -m pip wheel --quiet --disable-pip-version-check \
  --no-deps --wheel-dir "$work/dist" ./python
wheel=$(ls "$work"/dist/optcorner-*.whl)
case "$wheel" in
  *-abi3-*) ;;
  *) echo "check_wheel.sh: $wheel is not an abi3 wheel" >&2; exit 1 ;;
esac
"$python" -m venv "$work/venv"
# PATH without cargo or rustc: the wheel must need neither.
bare_path="$work/venv/bin:/usr/local/bin:/usr/bin:/bin"
if PATH="$bare_path" command -v cargo >/dev/null || PATH="$bare_path" command -v rustc >/dev/null; then
  echo "check_wheel.sh: cargo or rustc is on $bare_path; the check needs a PATH without them" >&2
  exit 1
fi
PATH="$bare_path" "$work/venv/bin/python" -m pip install --quiet --disable-pip-version-check \
  "$wheel" pytest
(cd python/tests && PATH="$bare_path" "$work/venv/bin/python" -m pytest -q -p no:cacheprovider test_readme.py)
echo "check_wheel.sh: $(basename "$wheel") installs without Rust and runs README's example" >&2
