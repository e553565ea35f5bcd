// Browser test of the web build (run by .ci/run; see README "Web build").
//
//   node scripts/browser_test.mjs URL EXPECT.json [SCREENSHOT.png]
//
// URL: where dist/ is served. EXPECT.json (written by .ci/run from the
// native CLI): { "default_radius_cm": R0, "link": "#p=…", "link_radius_cm": R1,
// "native_curve_ms": T }.
//
// Drives Debian's chromium (headless) with playwright-core and fails on a
// panic, a console error or a page error; checks that the app starts, the
// canvas is not blank, a solve happened (data-turning-radius-cm), the curves
// finish without freezing the tab, the app writes a share link that opens
// the same case in a new tab, a given link opens its case, a malformed link
// falls back to the default preset with an error, and a CSV export
// downloads. Prints the load time and the browser/native solver ratio.

import { chromium } from "playwright-core";
import { readFileSync, writeFileSync, mkdtempSync } from "node:fs";
import { tmpdir } from "node:os";
import { join } from "node:path";

const [url, expectPath, shotPath] = process.argv.slice(2);
if (!url || !expectPath) {
  console.error("usage: node scripts/browser_test.mjs URL EXPECT.json [SCREENSHOT.png]");
  process.exit(2);
}
const expect = JSON.parse(readFileSync(expectPath, "utf8"));
const TIMEOUT = 180_000; // software rendering (SwiftShader) on 2 cores is slow

// A fresh profile directory per run (playwright passes it as --user-data-dir).
const context = await chromium.launchPersistentContext(mkdtempSync(join(tmpdir(), "trackturn-chromium-")), {
  executablePath: process.env.CHROMIUM ?? "/usr/bin/chromium",
  headless: true,
  viewport: { width: 1280, height: 720 },
  acceptDownloads: true,
  args: [
    "--headless=new",
    "--no-sandbox",
    "--enable-unsafe-swiftshader",
    "--disable-gpu",
    "--no-first-run",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
  ],
});
const browser = context;

let failures = 0;
function check(ok, what) {
  console.log(`${ok ? "ok  " : "FAIL"} ${what}`);
  if (!ok) failures++;
}


/** Open a page, collecting console errors and page errors. */
async function open(address) {
  const page = await context.newPage();
  const errors = [];
  page.on("console", (m) => {
    if (m.type() === "error") errors.push(`console: ${m.text()}`);
  });
  page.on("pageerror", (e) => errors.push(`page error: ${e.message}`));
  const t0 = Date.now();
  await page.goto(address);
  await page.waitForFunction(
    () => document.body.dataset.appStarted === "true" || document.body.dataset.startError,
    null,
    { timeout: TIMEOUT },
  );
  const startError = await page.evaluate(() => document.body.dataset.startError ?? "");
  const started = Date.now() - t0;
  if (startError) {
    return { page, errors, started, solved: NaN, startError };
  }
  await page.waitForFunction(() => (document.body.dataset.solverStatus ?? "") !== "", null, {
    timeout: TIMEOUT,
  });
  const solved = Date.now() - t0;
  return { page, errors, started, solved, startError };
}

// The solved radius, NaN when the solve did not converge (empty attribute).
const radius = (page) =>
  page.evaluate(() => {
    const r = document.body.dataset.turningRadiusCm ?? "";
    return r === "" ? NaN : Number(r);
  });
const attr = (page, name) => page.evaluate((n) => document.body.dataset[n] ?? "", name);

// 1. The default case.
const first = await open(url);
check(!first.startError, `app starts (${first.startError || `${first.started} ms to start`})`);
if (first.startError) {
  await browser.close();
  process.exit(1);
}
console.log(`     page load: app running after ${first.started} ms, first solve shown after ${first.solved} ms`);
const r0 = await radius(first.page);
check(Math.abs(r0 - expect.default_radius_cm) < 0.01, `solved turning radius ${r0} cm = native ${expect.default_radius_cm} cm`);
check((await attr(first.page, "solverStatus")) === "converged", "solver status converged");

// The curves finish while the tab stays responsive (sweeps spread over frames).
const tCurves = Date.now();
let longest = 0;
for (;;) {
  const t = Date.now();
  const done = await first.page.evaluate(() => Number(document.body.dataset.curvesDone ?? 0));
  longest = Math.max(longest, Date.now() - t);
  if (done >= 3) break;
  if (Date.now() - tCurves > TIMEOUT) break;
  await first.page.waitForTimeout(100);
}
const curvesMs = Date.now() - tCurves;
check((await attr(first.page, "curvesDone")) === "3", `3 curves finished (${curvesMs} ms after the first solve)`);
check(longest < 2000, `the page answered every poll during the sweep (slowest ${longest} ms)`);

// Not blank: the screenshot's pixels vary.
const shot = await first.page.screenshot();
if (shotPath) writeFileSync(shotPath, shot);
const spread = await first.page.evaluate(async (b64) => {
  const img = new Image();
  img.src = `data:image/png;base64,${b64}`;
  await img.decode();
  const c = document.createElement("canvas");
  c.width = img.width;
  c.height = img.height;
  const g = c.getContext("2d");
  g.drawImage(img, 0, 0);
  const d = g.getImageData(0, 0, c.width, c.height).data;
  const seen = new Set();
  let sum = 0, sum2 = 0, n = 0;
  for (let i = 0; i < d.length; i += 4 * 7) {
    const v = d[i] + d[i + 1] + d[i + 2];
    sum += v; sum2 += v * v; n++;
    seen.add((d[i] << 16) | (d[i + 1] << 8) | d[i + 2]);
  }
  const mean = sum / n;
  return { colors: seen.size, std: Math.sqrt(sum2 / n - mean * mean) };
}, shot.toString("base64"));
check(spread.colors > 50 && spread.std > 10, `canvas not blank (${spread.colors} colours, std ${spread.std.toFixed(1)})`);

// Solver speed in the browser vs native: the same reference curve.
const browserMs = await first.page.evaluate(() => window.trackturn_bench_curve_ms());
const ratio = browserMs / expect.native_curve_ms;
console.log(`     reference curve (K = 1.6, 45 points): browser ${browserMs.toFixed(0)} ms, native ${expect.native_curve_ms} ms, ratio ${ratio.toFixed(2)}`);
check(Number.isFinite(browserMs) && browserMs > 0, "browser benchmark ran");

// Dragging the steering-ratio slider re-solves and the curves follow.
{
  const page = first.page;
  const k0 = Number(await attr(page, "steeringRatio"));
  // Wall-clock frame intervals during the drag (requestAnimationFrame): our
  // work, the browser's and the drawing (software GL in CI) together.
  await page.evaluate(() => {
    window.__frames = [];
    const tick = (t) => {
      window.__frames.push(t);
      if (window.__frames.length < 100000) requestAnimationFrame(tick);
    };
    requestAnimationFrame(tick);
  });
  await page.mouse.move(27, 116);
  await page.mouse.down();
  // The slider spans K = 1…5 over ~100 px: x = 37 is about K = 2.
  for (let x = 28; x <= 37; x += 1) {
    await page.mouse.move(x, 116);
    await page.waitForTimeout(30);
  }
  await page.mouse.up();
  const frames = await page.evaluate(() => window.__frames.slice());
  const gaps = frames.slice(1).map((t, i) => t - frames[i]);
  const gapMean = gaps.reduce((a, b) => a + b, 0) / Math.max(gaps.length, 1);
  const gapWorst = Math.max(0, ...gaps);
  const [fm, fw, sm, sw] = await Promise.all(
    ["frameMsMean", "frameMsWorst", "solverMsMean", "solverMsWorst"].map((n) => attr(page, n)),
  );
  console.log(
    `     K drag: ${gaps.length} frames, wall-clock interval mean ${gapMean.toFixed(1)} ms, worst ${gapWorst.toFixed(0)} ms ` +
      `(drawing with software GL included); our work per frame (last 30 frames: the drag) mean ${fm} ms, worst ${fw} ms, ` +
      `of which the solver mean ${sm} ms, worst ${sw} ms`,
  );
  check(fm !== "" && sm !== "" && Number(sw) <= Number(fw), "the page reports our work per frame and the solver's part");
  await page.waitForFunction((k) => Number(document.body.dataset.steeringRatio) > k, k0, { timeout: 30_000 }).catch(() => {});
  const k1 = Number(await attr(page, "steeringRatio"));
  const r1 = await radius(page);
  const converged = (await attr(page, "solverStatus")) === "converged";
  check(k1 > k0 && converged && r1 < r0, `dragging K: ${k0} -> ${k1}, R ${r0} -> ${r1} cm (${await attr(page, "solverStatus")})`);
  const allDone = () => document.body.dataset.curvesDone === document.body.dataset.curvesWanted;
  await page.waitForFunction(allDone, null, { timeout: TIMEOUT }).catch(() => {});
  check(await page.evaluate(allDone), `the curves of the new K finish (${await attr(page, "curvesDone")} of ${await attr(page, "curvesWanted")})`);
  if (shotPath) writeFileSync(shotPath.replace(/\.png$/, "_dragged.png"), await page.screenshot());
}

// 2. The app keeps the case in the address: the same URL in a new tab opens it.
const own = first.page.url();
check(own.includes("#p="), "the app writes a share link into the address");
const again = await open(own);
const rOwn = await radius(first.page);
const rAgain = await radius(again.page);
check(Math.abs(rAgain - rOwn) < 1e-6, `the copied link opens the same case in a new tab (R = ${rAgain} vs ${rOwn} cm)`);

// 3. A given link opens its case.
const linked = await open(url + expect.link);
const r1 = await radius(linked.page);
check(Math.abs(r1 - expect.link_radius_cm) < 0.01, `link opens its case: R = ${r1} cm = native ${expect.link_radius_cm} cm`);
check(Number(await attr(linked.page, "steeringRatio")) === expect.link_steering_ratio, "link's steering ratio");

// 4. A malformed link: an error and the default preset.
const broken = await open(url + "#p=this-is-not-a-preset");
check((await attr(broken.page, "shareError")) !== "", `malformed link reported: ${await attr(broken.page, "shareError")}`);
check(Math.abs((await radius(broken.page)) - expect.default_radius_cm) < 0.01, "malformed link falls back to the default preset");

// 5. CSV export downloads (File ▸ Export curves (CSV)…, then rfd's download link).
const page = first.page;
await page.mouse.click(19, 12);
await page.waitForTimeout(500);
const menuShot = await page.screenshot();
if (shotPath) writeFileSync(shotPath.replace(/\.png$/, "_menu.png"), menuShot);
// "Export curves (CSV)…" in the File menu (layout as in the README screenshot).
await page.mouse.click(79, 93);
let downloaded = "";
try {
  const link = page.getByText("click here to download your file");
  await link.waitFor({ timeout: 20_000 });
  const [download] = await Promise.all([page.waitForEvent("download", { timeout: 20_000 }), link.click()]);
  const path = await download.path();
  downloaded = readFileSync(path, "utf8");
  console.log(`     downloaded ${download.suggestedFilename()}: ${downloaded.split("\n").length - 1} lines`);
} catch (e) {
  console.log(`     download failed: ${e.message.split("\n")[0]}`);
}
check(downloaded.startsWith("steering_ratio,given,converged"), "curves CSV downloads");

// And a PNG of the view (File ▸ Save screenshot (PNG)…), once rfd's card of
// the CSV is gone; the menu is tried up to three times (a first click may only focus
// the canvas again).
await page.getByText("click here to download your file").waitFor({ state: "detached", timeout: 10_000 }).catch(() => {});
let png = null;
for (let attempt = 1; attempt <= 3 && png === null; attempt++) {
  await page.waitForTimeout(500);
  await page.mouse.click(19, 12);
  await page.waitForTimeout(700);
  await page.mouse.click(88, 140);
  try {
    const link = page.getByText("click here to download your file");
    await link.waitFor({ timeout: 20_000 });
    const [download] = await Promise.all([page.waitForEvent("download", { timeout: 20_000 }), link.click()]);
    png = readFileSync(await download.path());
    console.log(`     downloaded ${download.suggestedFilename()}: ${png.length} bytes (attempt ${attempt})`);
  } catch (e) {
    console.log(`     PNG download attempt ${attempt} failed: ${e.message.split("\n")[0]}`);
    if (shotPath) writeFileSync(shotPath.replace(/\.png$/, `_png_attempt${attempt}.png`), await page.screenshot());
  }
}
check(png !== null && png.subarray(1, 4).toString() === "PNG" && png.length > 10_000, "PNG screenshot downloads");

// 6. Without WebGL the page says so instead of failing silently.
{
  const noGl = await chromium.launchPersistentContext(mkdtempSync(join(tmpdir(), "trackturn-chromium-")), {
    executablePath: process.env.CHROMIUM ?? "/usr/bin/chromium",
    headless: true,
    args: ["--headless=new", "--no-sandbox", "--disable-gpu", "--disable-webgl", "--disable-3d-apis",
           "--no-first-run", "--disable-background-networking", "--disable-component-update", "--disable-sync"],
  });
  const page = await noGl.newPage();
  await page.goto(url);
  await page.waitForFunction(() => document.body.dataset.startError || document.body.dataset.appStarted, null, { timeout: 60_000 });
  const message = await page.evaluate(() => document.body.dataset.startError ?? "");
  check(message.includes("no WebGL"), `without WebGL the page explains: "${message}"`);
  await noGl.close();
}

for (const p of [first, again, linked, broken]) {
  check(p.errors.length === 0, `no console or page errors (${p.errors.join(" | ") || "none"})`);
}

await browser.close();
console.log(failures === 0 ? "browser test passed" : `browser test: ${failures} check(s) failed`);
process.exit(failures === 0 ? 0 : 1);
