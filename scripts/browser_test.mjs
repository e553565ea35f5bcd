// Browser test of the web build (run by .ci/run; see README "Web build").
//
//   node scripts/browser_test.mjs URL EXPECT.json [SCREENSHOT.png]
//
// URL: where dist/ is served. EXPECT.json (written by scripts/test_web.sh
// from the native CLI): { "bin": the CLI, "default_radius_cm": R0, "link":
// "#p=…", "link_radius_cm": R1, "failing_link": "#p=…", "native_curve_ms": T,
// … }.
//
// Drives Debian's chromium (headless) with playwright-core and fails on a
// panic, a console error or a page error; checks that the app starts, the
// canvas is not blank, a solve happened (data-turning-radius-cm), the curves
// finish without freezing the tab, the app writes a share link that opens
// the same case in a new tab, a given link opens its case, a malformed link
// falls back to the default preset with an error, a case with no steady turn
// says so in words (data-status-words), File ▸ Open an example opens the
// bulldozer's measurements, and a CSV export downloads, measurements upload
// and a fit runs in a Web Worker while the page keeps drawing and agrees
// with the native fit, the soil tests upload into Soil from tests, give the
// native soil-fit's soil, the curves are traced on Web Workers
// (data-curve-workers), Apply re-solves and its figure set completes (timed
// beside the same case natively, EXPECT.bin bench-curve --link, and on the
// page's own thread), and the uncertainty bands fill in; then, at phone size
// with touch (390x844, devicePixelRatio 2),
// that the app fits the screen, a tap opens the Inputs panel to its content
// and a touch drag on the K slider re-solves. Prints the load time and the
// browser/native solver ratios. Screenshots (if a path is given): PATH,
// PATH_dragged.png, PATH_menu.png, PATH_example.png, PATH_data.png,
// PATH_fit.png, PATH_soil.png, PATH_bands.png, PATH_phone.png,
// PATH_phone_inputs.png.

import { chromium } from "playwright-core";
import { readFileSync, writeFileSync, mkdtempSync } from "node:fs";
import { execFileSync } from "node:child_process";
import { tmpdir } from "node:os";
import { join } from "node:path";

const [url, expectPath, shotPath] = process.argv.slice(2);
if (!url || !expectPath) {
  console.error("usage: node scripts/browser_test.mjs URL EXPECT.json [SCREENSHOT.png]");
  process.exit(2);
}
const expect = JSON.parse(readFileSync(expectPath, "utf8"));
const TIMEOUT = 180_000; // software rendering (SwiftShader) on 2 cores is slow

const CHROMIUM = process.env.CHROMIUM ?? "/usr/bin/chromium";
const CHROMIUM_ARGS = [
  "--headless=new",
  "--no-sandbox",
  "--enable-unsafe-swiftshader",
  "--disable-gpu",
  "--no-first-run",
  "--disable-background-networking",
  "--disable-component-update",
  "--disable-sync",
];
// A fresh profile directory per run (playwright passes it as --user-data-dir).
const context = await chromium.launchPersistentContext(mkdtempSync(join(tmpdir(), "trackturn-chromium-")), {
  executablePath: CHROMIUM,
  headless: true,
  viewport: { width: 1280, height: 720 },
  acceptDownloads: true,
  args: CHROMIUM_ARGS,
});
const browser = context;

let failures = 0;
function check(ok, what) {
  console.log(`${ok ? "ok  " : "FAIL"} ${what}`);
  if (!ok) failures++;
}


/** Open a page (in `ctx`, the desktop context by default), collecting
 * console errors and page errors. */
async function open(address, ctx = context) {
  const page = await ctx.newPage();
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

// Where the app last drew a widget, by name (its data-widgets attribute,
// "name:x,y,w,h;…", centre and size in CSS px), or null.
async function widget(page, name) {
  for (const item of (await attr(page, "widgets")).split(";")) {
    const [k, v] = item.split(":");
    if (k === name) {
      const [x, y, w, h] = v.split(",").map(Number);
      return { x, y, w, h };
    }
  }
  return null;
}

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
  // The K slider's row, where the app drew it (data-widgets; at 1280x720
  // y = 162, under the preset, the library vehicle and soil and "Reset to
  // preset").
  const kRow = (await widget(first.page, "steering-ratio"))?.y ?? 162;
  await page.mouse.move(27, kRow);
  await page.mouse.down();
  // The slider spans K = 1…5 over ~100 px: x = 37 is about K = 2.
  for (let x = 28; x <= 37; x += 1) {
    await page.mouse.move(x, kRow);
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

// 4b. No steady turn: the status says so in words, with what to try.
{
  const failing = await open(url + expect.failing_link);
  await failing.page.bringToFront();
  const words = () => attr(failing.page, "statusWords");
  await failing.page
    .waitForFunction(() => (document.body.dataset.statusWords ?? "").startsWith("No steady turn"), null, { timeout: 60_000 })
    .catch(() => {});
  const said = await words();
  check(
    said.startsWith("No steady turn found at K = 1.6 and 20 % outer slip") && said.includes("Try"),
    `a case with no steady turn says so in words: "${said}"`,
  );
  await failing.page.close();
}

// 4c. File ▸ Open an example ▸ the bulldozer's measurements: a fit to try
// with no file of one's own (the model bulldozer's preset, 30 rows).
{
  const example = await open(url + expect.link);
  const p = example.page;
  await p.bringToFront();
  await p.waitForTimeout(1000);
  for (let attempt = 1; attempt <= 4 && (await attr(p, "measurementRows")) !== "30"; attempt++) {
    await p.mouse.click(19, 12);
    await p.waitForTimeout(700);
    const menu = await widget(p, "open-an-example");
    if (!menu) continue;
    await p.mouse.move(menu.x, menu.y);
    await p.waitForTimeout(700);
    const item = await widget(p, "example-measurements");
    if (!item) continue;
    await p.mouse.click(item.x, item.y);
    await p.waitForFunction(() => document.body.dataset.measurementRows === "30", null, { timeout: 10_000 }).catch(() => {});
  }
  check((await attr(p, "measurementRows")) === "30", `File ▸ Open an example opens the bulldozer's measurements (${await attr(p, "measurementRows")} rows of 30)`);
  check(Number(await attr(p, "steeringRatio")) === 1.6, "… with the model bulldozer's preset (K back to 1.6 from the link's 2.2)");
  if (shotPath) writeFileSync(shotPath.replace(/\.png$/, "_example.png"), await p.screenshot());
  await p.close();
  await first.page.bringToFront();
}

// 5. CSV export downloads (File ▸ Export curves (CSV)…, then rfd's download link).
const page = first.page;
await page.mouse.click(19, 12);
await page.waitForTimeout(500);
const menuShot = await page.screenshot();
if (shotPath) writeFileSync(shotPath.replace(/\.png$/, "_menu.png"), menuShot);
// "Export curves (CSV)…" in the File menu, where the app drew it
// (data-widgets; at 1280x720 about (79, 150)).
{
  const item = await widget(page, "export-curves");
  await page.mouse.click(item?.x ?? 79, item?.y ?? 150);
}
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
  const item = await widget(page, "save-screenshot"); // "Save screenshot (PNG)…"
  await page.mouse.click(item?.x ?? 88, item?.y ?? 196);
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

// 5b. Measurements and a fit: File ▸ Import measurements… (rfd's file
// input), the Data and fit window opens; tick k1, mr_L and mr_T; Fit runs
// in the page's Web Worker while the page keeps drawing, reports its
// progress, and ends where the native fit of the same data ends.
fitPass: {
  const FREE = ["soil.k1", "soil.shear_long.friction", "soil.shear_lat.friction"];
  // The menu is tried up to three times, as for the PNG above (a first
  // click may only focus the canvas again).
  let item = null;
  const rows = String(expect.measurement_rows);
  for (let attempt = 1; attempt <= 3 && (await attr(page, "measurementRows")) !== rows; attempt++) {
    await page.waitForTimeout(500);
    await page.mouse.click(19, 12);
    await page.waitForTimeout(700);
    item = await widget(page, "import-measurements");
    if (!item) continue;
    try {
      // rfd opens the browser's file chooser (the click is a user gesture).
      const [chooser] = await Promise.all([
        page.waitForEvent("filechooser", { timeout: 5_000 }),
        page.mouse.click(item.x, item.y),
      ]);
      await chooser.setFiles(expect.measurements);
      await page.waitForFunction((n) => document.body.dataset.measurementRows === n, rows, { timeout: 20_000 });
    } catch (e) {
      console.log(`     import attempt ${attempt} failed: ${e.message.split("\n")[0]}`);
      if (shotPath) writeFileSync(shotPath.replace(/\.png$/, `_import_attempt${attempt}.png`), await page.screenshot());
    }
  }
  check(item !== null, "the File menu shows Import measurements");
  check((await attr(page, "measurementRows")) === rows, `measurements imported by upload (${await attr(page, "measurementRows")} rows of ${rows})`);
  await page.waitForTimeout(1000);
  for (const name of FREE) {
    const box = await widget(page, name);
    if (box) await page.mouse.click(box.x - box.w / 2 + 8, box.y);
    await page.waitForTimeout(300);
  }
  const fit = await widget(page, "fit");
  if (shotPath) writeFileSync(shotPath.replace(/\.png$/, "_data.png"), await page.screenshot());
  check(fit !== null, "the Data and fit window shows Fit");
  if (!fit) break fitPass;
  await page.mouse.click(fit.x, fit.y);
  // Poll the page until the fit is done (as for the sweep above): a fit on
  // the page's own thread would leave the polls unanswered for its whole
  // run; in the worker every poll is answered within a frame or two (the
  // software GL of this headless browser takes 100–200 ms a frame).
  const t0 = Date.now();
  let slowest = 0, evaluations = 0, polls = 0, state = "", sawRunning = false;
  for (;;) {
    const t = Date.now();
    const s = await page.evaluate(() => [document.body.dataset.fit ?? "", Number(document.body.dataset.fitEvaluations ?? 0)]);
    slowest = Math.max(slowest, Date.now() - t);
    polls++;
    state = s[0];
    if (state === "running") {
      sawRunning = true;
      evaluations = Math.max(evaluations, s[1]);
    }
    if ((sawRunning && state !== "running") || Date.now() - t0 > TIMEOUT) break;
    await page.waitForTimeout(100);
  }
  const ms = Date.now() - t0;
  if (shotPath) writeFileSync(shotPath.replace(/\.png$/, "_fit.png"), await page.screenshot());
  console.log(`     fit in the browser: ${ms} ms, ${polls} polls answered meanwhile (slowest ${slowest} ms), progress seen up to ${evaluations} evaluations`);
  check(sawRunning && state === "done", `the fit runs and ends (${state})`);
  check(slowest < 1000 && polls >= Math.min(5, ms / 400), `the page stays responsive while the fit runs (${polls} polls, slowest ${slowest} ms)`);
  check(evaluations > 0, "the fit reports its progress while it runs");
  const values = Object.fromEntries((await attr(page, "fitValues")).split(";").map((kv) => kv.split("=")).map(([k, v]) => [k, Number(v)]));
  for (const name of FREE) {
    const native = expect.fit.parameters[name];
    check(
      Math.abs(values[name] - native.value) < 0.5 * native.std_error,
      `browser fit ${name} = ${values[name]} = native ${native.value} (± ${native.std_error})`,
    );
  }
}

// 5c. Soil from tests: File ▸ Soil from tests…, the plate and the shear
// files uploaded by the window's buttons (rfd's file input), the soil they
// give for the vehicle is the native soil-fit's; Apply makes it the inputs'
// soil (a new solve), and the bands from the fits' errors fill in.
soilPass: {
  // A widget's upload: click where the app drew it (data-widgets), give the
  // file chooser `file`, until the attribute `name` reads `want`; up to
  // four tries (a first click may only focus the canvas).
  const upload = async (widgetName, file, name, want, menu) => {
    for (let attempt = 1; attempt <= 4 && (await attr(page, name)) !== want; attempt++) {
      if (menu) {
        await page.mouse.click(19, 12);
        await page.waitForTimeout(700);
        const item = await widget(page, menu);
        if (item) await page.mouse.click(item.x, item.y);
        await page.waitForTimeout(700);
      }
      const box = await widget(page, widgetName);
      if (!box) {
        console.log(`     ${widgetName} attempt ${attempt}: not drawn`);
        if (shotPath) writeFileSync(shotPath.replace(/\.png$/, `_${widgetName}_attempt${attempt}.png`), await page.screenshot());
        continue;
      }
      try {
        const [chooser] = await Promise.all([
          page.waitForEvent("filechooser", { timeout: 5_000 }),
          page.mouse.click(box.x, box.y),
        ]);
        await chooser.setFiles(file);
        await page.waitForFunction(([n, w]) => (document.body.dataset[n] ?? "") === w, [name, want], { timeout: 20_000 });
      } catch (e) {
        console.log(`     ${widgetName} attempt ${attempt} failed: ${e.message.split("\n")[0]}`);
      }
    }
    return (await attr(page, name)) === want;
  };
  const plates = await upload("soil-plates", expect.soil_plates, "soilPlateReadings", String(expect.soil_plate_readings), "soil-from-tests");
  check(plates, `Soil from tests: the plate tests upload (${await attr(page, "soilPlateReadings")} readings of ${expect.soil_plate_readings})`);
  const shear = await upload("soil-shear", expect.soil_shear, "soilShearReadings", String(expect.soil_shear_readings), null);
  check(shear, `Soil from tests: the shear tests upload (${await attr(page, "soilShearReadings")} readings of ${expect.soil_shear_readings})`);
  if (!plates || !shear) break soilPass;
  const k1 = Number(await attr(page, "soilTestsK1"));
  check(Math.abs(k1 - expect.soil_k1) <= 1e-8 * expect.soil_k1, `the soil from the tests has k1 = ${k1} = native soil-fit ${expect.soil_k1}`);
  if (shotPath) writeFileSync(shotPath.replace(/\.png$/, "_soil.png"), await page.screenshot());
  const r0 = await radius(page);
  const apply = await widget(page, "soil-apply");
  check(apply !== null, "the Soil from tests window shows Apply");
  if (!apply) break soilPass;
  // The figure set after this soil change, traced on the page's Web
  // Workers, timed from the click to the last curve while the page is
  // polled every 20 ms (each poll's answer time recorded); then the same
  // case's figure set natively on one thread (bench-curve --link, the best
  // of three).
  const workers = Number(await attr(page, "curveWorkers"));
  const cores = await page.evaluate(() => navigator.hardwareConcurrency);
  check(workers >= 1 && workers <= Math.max(1, cores), `the curves are traced on Web Workers (${workers}, the device has ${cores} cores)`);
  const framesBefore = Number(await attr(page, "frames"));
  const tApply = Date.now();
  await page.mouse.click(apply.x, apply.y);
  let slowestPoll = 0, polls = 0, settled = false, lastSeen = "";
  const timeline = [];
  while (Date.now() - tApply < TIMEOUT) {
    const t = Date.now();
    let seen;
    [settled, seen] = await page.evaluate((r) => {
      const d = document.body.dataset;
      const done = (d.turningRadiusCm ?? "") !== "" && Number(d.turningRadiusCm) !== r && d.curvesDone === d.curvesWanted;
      return [done, `${d.curvesDone}/${d.curvesWanted} curves, R = ${d.turningRadiusCm} cm`];
    }, r0);
    slowestPoll = Math.max(slowestPoll, Date.now() - t);
    polls++;
    if (seen !== lastSeen) {
      timeline.push(`${Date.now() - tApply} ms: ${seen}`);
      lastSeen = seen;
    }
    if (settled) break;
    await page.waitForTimeout(20);
  }
  const setMs = Date.now() - tApply;
  const framesDrawn = Number(await attr(page, "frames")) - framesBefore;
  const r1 = await radius(page);
  check(Number.isFinite(r1) && r1 !== r0, `Apply re-solves with the soil from the tests (R ${r0} → ${r1} cm)`);
  check(settled, `the figure set of the tests' soil is complete (${await attr(page, "curvesDone")} of ${await attr(page, "curvesWanted")} curves)`);
  if (settled) {
    const fragment = new URL(page.url()).hash;
    const nativeMs = Math.min(
      ...[0, 1, 2].map(() => {
        const out = execFileSync(expect.bin, ["bench-curve", "--link", fragment], { encoding: "utf8" });
        return Number(out.match(/([0-9.]+) ms/)[1]);
      }),
    );
    // The same figure set on the page's own thread (the module's speed
    // against native, workers aside).
    const pageMs = await page.evaluate((f) => window.trackturn_bench_figure_set_ms(f), fragment);
    const appMs = Number(await attr(page, "curveSetMs"));
    console.log(
      `     figure set after the soil change, native ${nativeMs.toFixed(0)} ms on one thread: on ${workers} Web Workers ` +
        `${appMs} ms from the request (the app's count, ${(appMs / nativeMs).toFixed(2)} × native; target ≤ 1.5), ` +
        `${setMs} ms from the click to the last curve seen (${(setMs / nativeMs).toFixed(2)} ×), ${framesDrawn} frames drawn meanwhile; ` +
        `on the page's thread alone ${pageMs.toFixed(0)} ms (${(pageMs / nativeMs).toFixed(2)} ×); ` +
        `${polls} polls, the slowest answered in ${slowestPoll} ms (target ≤ 50)`,
    );
    console.log(`     after the click: ${timeline.join("; ")}`);
    check(slowestPoll < 2000, `the page answered every poll while the curves were traced (slowest ${slowestPoll} ms)`);
  }
  await page.waitForTimeout(500);
  const bands = await widget(page, "soil-bands");
  if (bands) await page.mouse.click(bands.x, bands.y);
  await page
    .waitForFunction(
      () => {
        const d = document.body.dataset;
        return d.bands === "±1σ" && Number(d.bandsPoints) > 0 && d.bandsDone === d.bandsPoints && d.curvesDone === d.curvesWanted;
      },
      null,
      { timeout: TIMEOUT },
    )
    .catch(() => {});
  const [on, done, points] = [await attr(page, "bands"), await attr(page, "bandsDone"), await attr(page, "bandsPoints")];
  check(on === "±1σ" && Number(points) > 0 && done === points, `the bands from the tests' errors fill in (${on}: σ at ${done} of ${points} curve points)`);
  if (shotPath) writeFileSync(shotPath.replace(/\.png$/, "_bands.png"), await page.screenshot());
}

// 6. At phone size with touch: 390x844 CSS px, devicePixelRatio 2, touch
// input (isMobile, hasTouch). Below 800 points the app is one column, the
// inputs collapsible on top (collapsed at first). egui draws everything into
// the canvas, so widgets are found by coordinates (the layout as in
// PATH_phone.png and PATH_phone_inputs.png) and by the panels' full-width
// edge lines, found in screenshots.
let phone = null;
phonePass: {
  const W = 390, H = 844, DPR = 2;
  const phoneContext = await chromium.launchPersistentContext(mkdtempSync(join(tmpdir(), "trackturn-chromium-")), {
    executablePath: CHROMIUM,
    headless: true,
    viewport: { width: W, height: H },
    deviceScaleFactor: DPR,
    isMobile: true,
    hasTouch: true,
    args: CHROMIUM_ARGS,
  });
  // Under Chromium's device emulation, ResizeObserver's
  // devicePixelContentBoxSize stays in CSS px (a real phone gives device
  // px). eframe sizes its canvas by it, so it would take 390 device px at
  // ratio 2 for a 195-point-wide screen. Where the emulation does that, the
  // entry's property is removed, and eframe takes contentBoxSize x
  // devicePixelRatio instead: what a real phone's browser gives.
  {
    const probe = await phoneContext.newPage();
    await probe.setContent('<canvas style="width:100px;height:50px"></canvas>');
    const devicePx = await probe.evaluate(
      () =>
        new Promise((resolve) => {
          new ResizeObserver(([e]) => resolve(e.devicePixelContentBoxSize?.[0]?.inlineSize ?? null)).observe(
            document.querySelector("canvas"),
            { box: "device-pixel-content-box" },
          );
        }),
    );
    await probe.close();
    if (devicePx !== null && devicePx !== 100 * DPR) {
      console.log(
        `     note: the emulation's devicePixelContentBoxSize is ${devicePx} for 100 CSS px at ratio ${DPR}; ` +
          "removed, so eframe uses contentBoxSize x devicePixelRatio (as on a real phone)",
      );
      await phoneContext.addInitScript(() => {
        delete ResizeObserverEntry.prototype.devicePixelContentBoxSize;
      });
    }
  }

  phone = await open(url, phoneContext);
  const page = phone.page;
  check(!phone.startError, `phone: app starts (${phone.startError || `${phone.started} ms to start, first solve after ${phone.solved} ms`})`);
  if (phone.startError) {
    await phoneContext.close();
    break phonePass;
  }
  const env = await page.evaluate(() => {
    const c = document.getElementById("trackturn_canvas");
    const r = c.getBoundingClientRect();
    const s = document.scrollingElement;
    return {
      css: [r.width, r.height],
      backing: [c.width, c.height],
      scroll: [s.scrollWidth, s.scrollHeight],
      inner: [innerWidth, innerHeight],
      dpr: devicePixelRatio,
      touchPoints: navigator.maxTouchPoints,
      coarse: matchMedia("(pointer: coarse)").matches,
    };
  });
  check(
    env.inner[0] === W && env.dpr === DPR && env.touchPoints > 0 && env.coarse,
    `phone emulation: ${env.inner.join("x")} CSS px, devicePixelRatio ${env.dpr}, ${env.touchPoints} touch point(s), coarse pointer ${env.coarse}`,
  );
  check(
    env.css[0] <= W && env.css[1] <= H && env.scroll[0] <= W && env.scroll[1] <= H,
    `phone: the app fits the screen (canvas ${env.css.join("x")} CSS px, page scroll size ${env.scroll.join("x")}, no horizontal scrolling)`,
  );
  check(
    env.backing[0] === Math.round(env.css[0] * DPR) && env.backing[1] === Math.round(env.css[1] * DPR),
    `phone: the canvas is drawn at the screen's resolution (${env.backing.join("x")} px for ${env.css.join("x")} CSS px)`,
  );
  const rPhone0 = await radius(page);
  check(Math.abs(rPhone0 - expect.default_radius_cm) < 0.01, `phone: solved turning radius ${rPhone0} cm = native ${expect.default_radius_cm} cm`);
  // Let the curves finish first: the frames are lighter afterwards.
  await page
    .waitForFunction(() => document.body.dataset.curvesDone === document.body.dataset.curvesWanted, null, { timeout: TIMEOUT })
    .catch(() => {});

  // The full-width lines of a screenshot (rows of one colour other than the
  // background's), in CSS px from the top: the bottom edges of the menu bar
  // and of the Inputs panel.
  const edges = async () => {
    const png = await page.screenshot();
    const lines = await page.evaluate(
      async ([b64, dpr]) => {
        const img = new Image();
        img.src = `data:image/png;base64,${b64}`;
        await img.decode();
        const c = document.createElement("canvas");
        c.width = img.width;
        c.height = img.height;
        const g = c.getContext("2d");
        g.drawImage(img, 0, 0);
        const d = g.getImageData(0, 0, c.width, c.height).data;
        const rows = [];
        for (let y = 0; y < c.height; y++) {
          const i0 = 4 * y * c.width;
          let one = true;
          for (let x = 1; x < c.width && one; x++) {
            const i = i0 + 4 * x;
            one = d[i] === d[i0] && d[i + 1] === d[i0 + 1] && d[i + 2] === d[i0 + 2];
          }
          rows.push(one ? (d[i0] << 16) | (d[i0 + 1] << 8) | d[i0 + 2] : -1);
        }
        // The background: the commonest one-colour row.
        const count = new Map();
        for (const v of rows) if (v >= 0) count.set(v, (count.get(v) ?? 0) + 1);
        const bg = [...count].sort((a, b) => b[1] - a[1])[0]?.[0];
        const out = [];
        rows.forEach((v, y) => {
          if (v >= 0 && v !== bg && rows[y - 1] !== v) out.push(Math.round((y / dpr) * 10) / 10);
        });
        return out;
      },
      [png.toString("base64"), DPR],
    );
    return { png, lines };
  };
  const closed = await edges();
  if (shotPath) writeFileSync(shotPath.replace(/\.png$/, "_phone.png"), closed.png);
  const [menuEdge, panelEdge] = closed.lines;
  check(
    closed.lines.length >= 2 && panelEdge - menuEdge < 40,
    `phone: one column, the Inputs panel collapsed under the menu (edges at y = ${closed.lines.slice(0, 3).join(", ")} CSS px)`,
  );
  if (closed.lines.length < 2) {
    await phoneContext.close();
    break phonePass;
  }

  // Tap "Inputs" (its header row, between the two edges) and wait for the
  // panel to open and hold still.
  await page.touchscreen.tap(40, (menuEdge + panelEdge) / 2);
  let opened = closed;
  let last = NaN;
  for (const t0 = Date.now(); Date.now() - t0 < 60_000; ) {
    await page.waitForTimeout(400);
    opened = await edges();
    if (opened.lines[1] > panelEdge + 5 && opened.lines[1] === last) break;
    last = opened.lines[1];
  }
  const openEdge = opened.lines[1];
  // The K slider: the first row under "Inputs", the preset, the library
  // vehicle and soil and "Reset to preset", ~135 CSS px under the collapsed
  // panel's edge (as in the native test at 390x844: K's row centre 135
  // points under the panel's bottom edge); its rail spans x = 26...125,
  // K = 1...5 (1.6 at x = 45).
  // Where the app drew it, once open (data-widgets), else that offset.
  const kY = (await widget(page, "steering-ratio"))?.y ?? panelEdge + 135;
  check(
    openEdge > kY + 20,
    `phone: a tap on "Inputs" opens the panel to its content (its bottom edge from y = ${panelEdge} to ${openEdge} CSS px; ` +
      `the K slider's row, y = ${kY}, is to be inside)`,
  );

  // A touch drag on the K slider (touchstart, touchmoves, touchend through
  // the DevTools protocol: playwright has no touch-drag helper).
  const cdp = await phoneContext.newCDPSession(page);
  const touch = (type, x, y) =>
    cdp.send("Input.dispatchTouchEvent", {
      type,
      touchPoints: type === "touchEnd" ? [] : [{ x, y, id: 1, radiusX: 4, radiusY: 4, force: 1 }],
    });
  const k0 = Number(await attr(page, "steeringRatio"));
  await touch("touchStart", 45, kY);
  for (let x = 47; x <= 67; x += 2) {
    await page.waitForTimeout(50);
    await touch("touchMove", x, kY);
  }
  await page.waitForTimeout(200);
  await touch("touchEnd");
  await page.waitForFunction((k) => Number(document.body.dataset.steeringRatio) !== k, k0, { timeout: 30_000 }).catch(() => {});
  await page.waitForFunction(() => (document.body.dataset.solverStatus ?? "") !== "", null, { timeout: 30_000 }).catch(() => {});
  const k1 = Number(await attr(page, "steeringRatio"));
  const rPhone1 = await radius(page);
  const status = await attr(page, "solverStatus");
  check(
    k1 > k0 && status === "converged" && rPhone1 < rPhone0,
    `phone: a touch drag on the K slider re-solves: K ${k0} -> ${k1}, R ${rPhone0} -> ${rPhone1} cm (${status})`,
  );
  if (shotPath) writeFileSync(shotPath.replace(/\.png$/, "_phone_inputs.png"), await page.screenshot());
  await phoneContext.close();
}

// 7. Without WebGL the page says so instead of failing silently.
{
  const noGl = await chromium.launchPersistentContext(mkdtempSync(join(tmpdir(), "trackturn-chromium-")), {
    executablePath: CHROMIUM,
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

for (const [name, p] of [["desktop", first], ["its share link", again], ["a given link", linked], ["a malformed link", broken], ["phone", phone]]) {
  if (!p) continue;
  const seen = new Map();
  for (const e of p.errors) seen.set(e, (seen.get(e) ?? 0) + 1);
  const list = [...seen].map(([e, n]) => (n > 1 ? `${e} (${n} times)` : e)).join(" | ");
  check(p.errors.length === 0, `${name}: no console or page errors (${list || "none"})`);
}

await browser.close();
console.log(failures === 0 ? "browser test passed" : `browser test: ${failures} check(s) failed`);
process.exit(failures === 0 ? 0 : 1);
