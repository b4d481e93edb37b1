#!/usr/bin/env bash
# Every test (README's test command): the suite as built by a plain
# `cargo test` (the binary's test hooks compiled out, as in a release build,
# and a test that proves they are ignored), then the GPU-loss recovery tests,
# which need the hooks (`--features test-hooks`). Extra arguments go to both.
set -euo pipefail
cd "$(dirname "$0")"
cargo test "$@"
cargo test --features test-hooks --test gpu_recovery "$@"
