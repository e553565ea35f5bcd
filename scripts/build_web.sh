#!/usr/bin/env bash
# Builds the browser version of trackturn into dist/ (a static site), the
# way egui's own demo is built:
#
#   1. cargo build --lib --release --target wasm32-unknown-unknown
#   2. wasm-bindgen --target web (wasm-bindgen-cli at exactly the version of
#      the wasm-bindgen crate in Cargo.lock)
#   3. wasm-opt -O2 (binaryen; the npm package `binaryen` at 132 works,
#      Debian's binaryen 108 has produced a module that fails at start)
#   4. index.html, icons and the web manifest from assets/
#
# Needs: the wasm32-unknown-unknown target (added if rustup is there),
# wasm-bindgen-cli (`cargo install wasm-bindgen-cli --version X`), and
# wasm-opt: $WASM_OPT, else scripts/node_modules/.bin/wasm-opt (from
# `npm install --prefix scripts binaryen@132`), else wasm-opt on PATH.
# Serve with: python3 -m http.server -d dist
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."

target_dir="${CARGO_TARGET_DIR:-target}"
want="$(grep -A1 '^name = "wasm-bindgen"$' Cargo.lock | sed -n 's/^version = "\(.*\)"$/\1/p')"
have="$(wasm-bindgen --version 2>/dev/null | awk '{print $2}' || true)"
if [[ "${have}" != "${want}" ]]; then
    echo "error: wasm-bindgen-cli ${want} is needed (found: ${have:-none})." >&2
    echo "       cargo install wasm-bindgen-cli --version ${want}" >&2
    exit 1
fi

wasm_opt="${WASM_OPT:-}"
if [[ -z "${wasm_opt}" && -x scripts/node_modules/.bin/wasm-opt ]]; then
    wasm_opt="scripts/node_modules/.bin/wasm-opt"
fi
if [[ -z "${wasm_opt}" ]] && command -v wasm-opt >/dev/null 2>&1; then
    wasm_opt="$(command -v wasm-opt)"
fi
if [[ -z "${wasm_opt}" ]]; then
    echo "error: wasm-opt not found: npm install --prefix scripts binaryen@132 (or set WASM_OPT)" >&2
    exit 1
fi

if command -v rustup >/dev/null 2>&1 && ! rustup target list --installed | grep -q '^wasm32-unknown-unknown$'; then
    rustup target add wasm32-unknown-unknown
fi

echo "==> cargo build (wasm32, release)"
cargo build --lib --release --target wasm32-unknown-unknown

echo "==> wasm-bindgen ${want}"
rm -rf dist
mkdir -p dist/assets
wasm-bindgen "${target_dir}/wasm32-unknown-unknown/release/trackturn.wasm" \
    --out-dir dist --out-name trackturn --target web --no-typescript

echo "==> wasm-opt ($("${wasm_opt}" --version))"
before=$(stat -c %s dist/trackturn_bg.wasm)
"${wasm_opt}" dist/trackturn_bg.wasm -O2 --fast-math -o dist/trackturn_bg.wasm
after=$(stat -c %s dist/trackturn_bg.wasm)

cp assets/index.html dist/
cp assets/manifest.json assets/icon-192.png assets/icon-256.png assets/favicon.png dist/assets/

gz=$(gzip -9 -c dist/trackturn_bg.wasm | wc -c)
echo "==> dist/ ready: trackturn_bg.wasm ${after} bytes (${before} before wasm-opt, ${gz} gzipped)"
echo "    serve: python3 -m http.server -d dist"
