#!/usr/bin/env bash
# Every test (README's test command): the suite as built by a plain
# `cargo test` (the binary's test hooks compiled out, as in a release build,
# and a test that proves they are ignored), then the GPU-loss recovery tests,
# which need the hooks (`--features test-hooks`), then the library's build
# for the browser (wasm32), then the Python package: built as a wheel into a
# fresh virtual environment (`pip install ./python`) and tested with pytest,
# against the CLI among others, then the release wheel as a user installs it
# (python/check_wheel.sh), then the browser package (web/build.sh) in
# headless Chromium against the CLI, and its npm tarball. Extra arguments go
# to the cargo test runs. PYTHON picks the interpreter (default python3,
# >= 3.9); OPTCORNER_SKIP_PYTHON=1 leaves the Python parts out,
# OPTCORNER_SKIP_WEB=1 the browser's.
set -euo pipefail
cd "$(dirname "$0")"
cargo test "$@"
cargo test --features test-hooks --test gpu_recovery "$@"
# The library alone builds for the browser.
cargo check --lib --target wasm32-unknown-unknown --no-default-features

# The CLI binary the Python and browser tests compare with (built by the
# runs above; this makes sure of it).
cargo build --bin optcorner
export OPTCORNER_CLI="$PWD/target/debug/optcorner"

if [[ "${OPTCORNER_SKIP_WEB:-0}" == 1 ]]; then
  echo "test.sh: OPTCORNER_SKIP_WEB=1, browser tests skipped" >&2
else
  web/build.sh
  [[ -d web/node_modules ]] || (cd web && npm ci --no-audit --no-fund)
  (cd web && node --test tests/)
fi

if [[ "${OPTCORNER_SKIP_PYTHON:-0}" == 1 ]]; then
  echo "test.sh: OPTCORNER_SKIP_PYTHON=1, Python tests skipped" >&2
  exit 0
fi

python="${PYTHON:-python3}"
venv="$PWD/target/pyenv"
rm -rf "$venv"
"$python" -m venv "$venv"
# The wheel is built as `pip install ./python` builds it, but with the dev
# profile into the root target directory, so that it reuses the
# dependencies `cargo test` just built (a release build of wgpu and naga
# from nothing takes minutes more); the tests check results, not speed.
# The `test` extra (python/pyproject.toml) is the one list of what the tests
# need beyond the package: pytest, dask[distributed] for the Dask example's
# test, and pillow, which writes the JPEG, WebP and TIFF files they read.
CARGO_TARGET_DIR="$PWD/target" MATURIN_PEP517_ARGS="--profile dev" \
  "$venv/bin/python" -m pip install --quiet --disable-pip-version-check "./python[test]"
# Run from the tests' folder, so `import optcorner` is the installed wheel,
# not the source tree. Exit code 5 (no tests collected) fails too.
(cd python/tests && "$venv/bin/python" -m pytest -q -p no:cacheprovider .)
python/check_wheel.sh
