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
#     scripts/build_web.sh          # → dist/
#     scripts/serve_web.sh [PORT]   # the same, then serves dist/ locally
#     scripts/test_web.sh           # the same, then the browser test
#
# It installs what it lacks, saying what and why (once; kept afterwards):
#   - the wasm32-unknown-unknown target (rustup target add);
#   - wasm-bindgen-cli at the Cargo.lock version (cargo install, ~13 min on
#     2 cores, into ~/.cargo/bin; the same command as .ci/run), if the one
#     found (on PATH, else in ~/.cargo/bin) is missing or another version;
#   - wasm-opt: $WASM_OPT if set, else scripts/node_modules/.bin/wasm-opt,
#     installed by `npm ci --prefix scripts` (binaryen 132 and
#     playwright-core, pinned in scripts/package-lock.json) if absent.
#     A wasm-opt on PATH is not used: Debian's is binaryen 108.
# Honours CARGO_TARGET_DIR.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."

target_dir="${CARGO_TARGET_DIR:-target}"
cargo_bin="${CARGO_HOME:-${HOME}/.cargo}/bin"

# 1. The wasm32 target (without rustup, e.g. a distro's toolchain, cargo
#    says below if it lacks it).
if command -v rustup >/dev/null 2>&1 \
    && ! grep -qx wasm32-unknown-unknown <<<"$(rustup target list --installed)"; then
    echo "==> installing the wasm32-unknown-unknown target (the browser build compiles to it)"
    rustup target add wasm32-unknown-unknown
fi

# 2. wasm-bindgen-cli at the version of the wasm-bindgen crate in Cargo.lock
#    (the CLI and the crate must match exactly).
want="$(grep -A1 '^name = "wasm-bindgen"$' Cargo.lock | sed -n 's/^version = "\(.*\)"$/\1/p')"
if [[ -z "${want}" ]]; then
    echo "error: no wasm-bindgen crate in Cargo.lock" >&2
    exit 1
fi
find_wasm_bindgen() {
    local c
    for c in "$(command -v wasm-bindgen 2>/dev/null || true)" "${cargo_bin}/wasm-bindgen"; do
        [[ -n "${c}" && -x "${c}" ]] || continue
        if [[ "$("${c}" --version 2>/dev/null | awk '{print $2}')" == "${want}" ]]; then
            echo "${c}"
            return 0
        fi
    done
    return 1
}
if ! wasm_bindgen="$(find_wasm_bindgen)"; then
    have="$(wasm-bindgen --version 2>/dev/null | awk '{print $2}' || true)"
    echo "==> installing wasm-bindgen-cli ${want} (found: ${have:-none}): the CLI must be the version"
    echo "    of the wasm-bindgen crate in Cargo.lock. This builds it from source, once:"
    echo "    about 13 min on 2 cores; it is kept in ${cargo_bin}."
    echo "    cargo install wasm-bindgen-cli --version ${want}"
    cargo install wasm-bindgen-cli --version "${want}"
    if ! wasm_bindgen="$(find_wasm_bindgen)"; then
        echo "error: wasm-bindgen ${want} still not found after cargo install" >&2
        exit 1
    fi
fi

# 3. wasm-opt from the npm package binaryen (132).
wasm_opt="${WASM_OPT:-}"
if [[ -z "${wasm_opt}" ]]; then
    wasm_opt="scripts/node_modules/.bin/wasm-opt"
    if [[ ! -x "${wasm_opt}" ]]; then
        if ! command -v npm >/dev/null 2>&1; then
            echo "error: wasm-opt is needed (binaryen 132, from npm; Debian's binaryen 108 breaks the" >&2
            echo "       module) and npm is missing: apt-get install npm, or set WASM_OPT=/path/to/wasm-opt" >&2
            exit 1
        fi
        echo "==> installing wasm-opt (npm package binaryen 132; it shrinks and speeds up the module)"
        echo "    and playwright-core (the browser test) into scripts/node_modules: npm ci --prefix scripts"
        npm ci --prefix scripts --no-audit --no-fund
    fi
fi

echo "==> cargo build (wasm32, release)"
cargo build --lib --release --target wasm32-unknown-unknown

echo "==> wasm-bindgen ${want} (${wasm_bindgen})"
rm -rf dist
mkdir -p dist/assets
"${wasm_bindgen}" "${target_dir}/wasm32-unknown-unknown/release/trackturn.wasm" \
    --out-dir dist --out-name trackturn --target web --no-typescript

echo "==> wasm-opt ($("${wasm_opt}" --version))"
before=$(stat -c %s dist/trackturn_bg.wasm)
"${wasm_opt}" dist/trackturn_bg.wasm -O2 --fast-math -o dist/trackturn_bg.wasm
after=$(stat -c %s dist/trackturn_bg.wasm)

cp assets/index.html assets/worker.js dist/
cp assets/manifest.json assets/icon-192.png assets/icon-256.png assets/favicon.png dist/assets/

gz=$(gzip -9 -c dist/trackturn_bg.wasm | wc -c)
echo "==> dist/ ready: trackturn_bg.wasm ${after} bytes (${before} before wasm-opt, ${gz} gzipped)"
echo "    serve: scripts/serve_web.sh --no-build (or python3 -m http.server -d dist)"
