#!/usr/bin/env bash
# The browser test of the web build, in one command (what .ci/run runs):
#
#     scripts/test_web.sh [--no-build] [SCREENSHOT.png]
#
# Builds dist/ (scripts/build_web.sh, which installs what it lacks; skipped
# with --no-build), takes the expected values from the native CLI (built
# optimised, core only), serves dist/ on a free port of 127.0.0.1 and runs
# scripts/browser_test.mjs in headless Chromium ($CHROMIUM, else
# /usr/bin/chromium). Screenshots go to SCREENSHOT.png and beside it
# (default /tmp/trackturn-browser.png). Honours CARGO_TARGET_DIR.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."

build=1
shot=/tmp/trackturn-browser.png
for arg in "$@"; do
    case "${arg}" in
        --no-build) build=0 ;;
        -*)
            echo "usage: scripts/test_web.sh [--no-build] [SCREENSHOT.png]" >&2
            exit 2
            ;;
        *) shot="${arg}" ;;
    esac
done

if ((build)); then
    scripts/build_web.sh
elif [[ ! -f dist/index.html ]]; then
    echo "error: no dist/ yet: run without --no-build (or scripts/build_web.sh) first" >&2
    exit 1
fi
for tool in python3 node curl; do
    if ! command -v "${tool}" >/dev/null 2>&1; then
        echo "error: ${tool} is needed (Debian: apt-get install python3 nodejs curl)" >&2
        exit 1
    fi
done
if [[ ! -x "${CHROMIUM:-/usr/bin/chromium}" ]]; then
    echo "error: no Chromium at ${CHROMIUM:-/usr/bin/chromium} (Debian: apt-get install chromium, or set CHROMIUM)" >&2
    exit 1
fi
if [[ ! -d scripts/node_modules/playwright-core ]]; then
    echo "==> installing playwright-core (drives Chromium) and binaryen into scripts/node_modules: npm ci --prefix scripts"
    npm ci --prefix scripts --no-audit --no-fund
fi

# Expected values and the native side of the solver ratio come from the
# CLI, built optimised (core only, no GUI crates: quick).
echo "==> cargo build --release --no-default-features --bin trackturn (the expected values)"
cargo build --release --no-default-features --bin trackturn
bin="${CARGO_TARGET_DIR:-target}/release/trackturn"
# A directory of this run's own (two runs at once must not share the
# measurements file: one's cleanup would delete it under the other).
work="$(mktemp -d)"
expect="${work}/expect.json"
server=""
cleanup() {
    [[ -n "${server}" ]] && kill "${server}" 2>/dev/null || true
    rm -rf "${work}"
}
trap cleanup EXIT
python3 - "${bin}" "${expect}" <<'PY'
import json, os, subprocess, sys, re
bin, out = sys.argv[1], sys.argv[2]
def solve(*args):
    o = subprocess.run([bin, "solve", "--format", "json", *args], check=True, capture_output=True, text=True)
    return json.loads(o.stdout)["turning_radius_cm"]
link = subprocess.run([bin, "link", "--steering-ratio", "2.2", "--outer-slip", "0.3"], check=True, capture_output=True, text=True).stdout.strip()
# A case with no steady turn (the paper's bulldozer on a clayey soil): the
# app says so in words.
failing = subprocess.run([bin, "link", "--vehicle", "model_bulldozer", "--soil", "clayey_soil_38"], check=True, capture_output=True, text=True).stdout.strip()
bench = subprocess.run([bin, "bench-curve"], check=True, capture_output=True, text=True).stdout
# Model-made rows enough for the fit to run a second or two in the browser
# (its progress is seen while it runs; the 30 rows of the worked example fit
# in 0.2 s there since issue 22).
measurements = os.path.join(os.path.dirname(out), "trackturn_browser_measurements.csv")
subprocess.run([bin, "bench-fit", "--rows", "400", "--write-data", measurements], check=True)
rows = sum(1 for l in open(measurements) if l.strip()) - 1
fit = json.loads(subprocess.run([bin, "fit", "--data", measurements, "--free",
    "soil.k1,soil.shear_long.friction,soil.shear_lat.friction", "--format", "json"],
    check=True, capture_output=True, text=True).stdout)
# The example soil tests, and the soil the native soil-fit makes of them
# for the default vehicle (the app's Soil from tests must give the same).
here = os.getcwd()
plates = os.path.join(here, "tests/data/lete_sand_plates.csv")
shear = os.path.join(here, "tests/data/lete_sand_shear.csv")
soil = json.loads(subprocess.run([bin, "soil-fit", "--plates", plates, "--shear", shear, "--format", "json"],
    check=True, capture_output=True, text=True).stdout)
readings = lambda f: sum(1 for l in open(f) if l.strip() and not l.startswith("#")) - 1
json.dump({
    "bin": os.path.abspath(bin),
    "soil_plates": plates,
    "soil_shear": shear,
    "soil_plate_readings": readings(plates),
    "soil_shear_readings": readings(shear),
    "soil_k1": soil["soil"]["k1"],
    "default_radius_cm": solve(),
    "link": link,
    "link_radius_cm": solve("--steering-ratio", "2.2", "--outer-slip", "0.3"),
    "link_steering_ratio": 2.2,
    "failing_link": failing,
    "native_curve_ms": float(re.match(r"([0-9.]+) ms", bench).group(1)),
    "measurements": measurements,
    "measurement_rows": rows,
    "fit": fit,
}, open(out, "w"))
print(open(out).read()[:200], "...")
PY

port="$(python3 -c 'import socket; s = socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])')"
python3 -m http.server "${port}" --bind 127.0.0.1 -d dist >/dev/null 2>&1 &
server=$!
for _ in $(seq 1 50); do
    curl -sf "http://127.0.0.1:${port}/" >/dev/null && break
    sleep 0.2
done
echo "==> browser test (headless Chromium on dist/, served at http://127.0.0.1:${port}/)"
node scripts/browser_test.mjs "http://127.0.0.1:${port}/" "${expect}" "${shot}"
