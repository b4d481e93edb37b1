#!/usr/bin/env bash
# Builds the browser package: web/pkg/optcorner.js (an ES module), beside
# optcorner_bg.wasm and optcorner.d.ts. Needs the wasm32 target and
# wasm-bindgen-cli at the version web/Cargo.toml pins:
#   rustup target add wasm32-unknown-unknown
#   cargo install wasm-bindgen-cli --version <that version>
# OPTCORNER_WEB_PROFILE=dev builds faster and runs slower (default: release).
set -euo pipefail
cd "$(dirname "$0")"

version=$(sed -n 's/^wasm-bindgen = "=\([0-9.]*\)".*/\1/p' Cargo.toml)
if ! command -v wasm-bindgen >/dev/null; then
  echo "web/build.sh: wasm-bindgen not found; run: cargo install wasm-bindgen-cli --version $version" >&2
  exit 1
fi
have=$(wasm-bindgen --version | awk '{print $2}')
if [[ "$have" != "$version" ]]; then
  echo "web/build.sh: wasm-bindgen $have found, web/Cargo.toml pins $version; run: cargo install wasm-bindgen-cli --version $version" >&2
  exit 1
fi
if command -v rustup >/dev/null && ! rustup target list --installed | grep -qx wasm32-unknown-unknown; then
  rustup target add wasm32-unknown-unknown
fi

profile="${OPTCORNER_WEB_PROFILE:-release}"
cargo build --target wasm32-unknown-unknown --profile "$profile"
dir=$([[ "$profile" == dev ]] && echo debug || echo "$profile")
wasm-bindgen --target web --out-dir pkg --out-name optcorner \
  "target/wasm32-unknown-unknown/$dir/optcorner_web.wasm"
echo "web/build.sh: built web/pkg ($profile)" >&2
