#!/usr/bin/env node
// End-to-end check of `semanticmesh view`: the viewer page (viewer/page/) served by the
// binary, in headless Chromium (playwright-core, WebGL through SwiftShader).
//
//   node tests/e2e/check_viewer.mjs OUT --binary PATH --screenshot-dir DIR [options]
//
// Starts `PATH view OUT --port 0`, reads the URL from its first line on stdout, opens it
// and waits for window.viewerReady (tileset and report loaded, the first view's tiles
// loaded). Then checks, in order:
//   1. the legend (#legend) lists the seven semantic classes, with part counts (the
//      full-detail tiles' parts loaded so far: Window ones once near a window, step 3);
//   2. the report panel (#report) shows the report's placement count and lists every
//      placement that did not fuse (li[data-placement]);
//   3. a known window: the first fused placement of OUT/report.json whose component is
//      "window" (or, if a tree hides it, the next of the first five that is in sight).
//      semanticmeshViewer.flyToPlacement(id) puts the camera in front of it;
//      a real mouse click (page.mouse.click) where its centre is on screen
//      (Cesium.SceneTransforms.worldToWindowCoordinates, through placementScreenPoint)
//      must fill #feature with its building, class Window, component id (its group),
//      library name "window" and status "fused";
//   4. the texture toggle (#texture-toggle) removes the style (tileset.style undefined)
//      and a second click brings it back;
//   5. a click on the first rejected placement of the list (with a position) flies the
//      camera to within 60 m of it.
// Screenshots in DIR: viewer-classes.png (class colours, the picked window highlighted),
// viewer-photo.png (photo texture), viewer-rejected.png (at the rejected placement).
// Prints a JSON summary on stdout.
//
// Options:
//   --timeout S             give up waiting for the page after S seconds (default 180)
//   --viewer-dir DIR        passed on to `view` (serve the page from DIR, not the binary)
//   --allow-console-errors  report the page's console errors without failing on them
// Environment: SEMANTICMESH_TOOLS_DIR (default <repo>/tools: npm's playwright-core, from
// scripts/setup), CHROMIUM (default /usr/bin/chromium).
//
// Exit status: 0 every check passed; 1 a check failed (the message says which); 2 usage or
// a missing tool. The server is stopped in every case.
import fs from "node:fs";
import path from "node:path";
import { spawn } from "node:child_process";
import { fileURLToPath } from "node:url";
import { findBrowser, launchChromium, openPage } from "./browser.mjs";

const here = path.dirname(fileURLToPath(import.meta.url));
const repo = path.resolve(here, "../..");
const CLASSES = ["Wall", "Roof", "Ground", "Window", "Door", "Balcony", "Unclassified"];
const MAX_CAMERA_DISTANCE_M = 60;

function usage(message) {
  if (message) console.error(`check_viewer: ${message}`);
  console.error("usage: node check_viewer.mjs OUT --binary PATH --screenshot-dir DIR [--timeout S] " +
                "[--viewer-dir DIR] [--allow-console-errors]");
  process.exit(2);
}

// ---- arguments and tools ------------------------------------------------------------
const options = { out: null, binary: null, screenshotDir: null, timeout: 180, viewerDir: null, allowConsoleErrors: false };
{
  const args = process.argv.slice(2);
  const value = (i) => (i + 1 < args.length ? args[i + 1] : usage(`${args[i]} needs a value`));
  for (let i = 0; i < args.length; i += 1) {
    const a = args[i];
    if (a === "--help" || a === "-h") usage();
    else if (a === "--binary") options.binary = path.resolve(value(i++));
    else if (a === "--screenshot-dir") options.screenshotDir = path.resolve(value(i++));
    else if (a === "--timeout") options.timeout = Number(value(i++));
    else if (a === "--viewer-dir") options.viewerDir = path.resolve(value(i++));
    else if (a === "--allow-console-errors") options.allowConsoleErrors = true;
    else if (a.startsWith("-")) usage(`unknown option ${a}`);
    else if (options.out === null) options.out = path.resolve(a);
    else usage(`unexpected argument ${a}`);
  }
  if (options.out === null) usage("no output folder given");
  if (options.binary === null) usage("no --binary given");
  if (options.screenshotDir === null) usage("no --screenshot-dir given");
  if (!(options.timeout > 0)) usage("--timeout must be a positive number of seconds");
}
for (const file of ["tileset.json", "report.json"]) {
  if (!fs.existsSync(path.join(options.out, file))) usage(`${path.join(options.out, file)} does not exist`);
}
if (!fs.existsSync(options.binary)) usage(`no binary at ${options.binary}`);

const found = findBrowser(repo);
if (found.problem) usage(found.problem);
const { chromiumPath, chromium } = found;

// ---- what to look for, from the report --------------------------------------------------
const report = JSON.parse(fs.readFileSync(path.join(options.out, "report.json"), "utf8"));
const placements = [
  ...(report.buildings || []).flatMap((b) => b.components || []),
  ...(report.placements_without_building || []),
];
const WINDOW_CANDIDATES = 5;
const fusedWindows = placements.filter((p) => p.status === "fused" && p.component === "window" && p.position)
  .slice(0, WINDOW_CANDIDATES);
let fusedWindow = fusedWindows[0];  // the one clicked: the first in sight
const notFused = placements.filter((p) => p.status !== "fused");
const rejected = notFused.find((p) => p.status === "rejected" && p.position);
if (!fusedWindow) usage(`${options.out}/report.json has no fused window with a position`);
if (!rejected) usage(`${options.out}/report.json has no rejected placement with a position`);
fs.mkdirSync(options.screenshotDir, { recursive: true });
const screenshots = {
  classes: path.join(options.screenshotDir, "viewer-classes.png"),
  photo: path.join(options.screenshotDir, "viewer-photo.png"),
  rejected: path.join(options.screenshotDir, "viewer-rejected.png"),
};

// A failed check (or a server that would not start): its message is the whole story.
class CheckFailed extends Error {}

// ---- the server: `semanticmesh view OUT --port 0` ---------------------------------------
let server = null;
let serverOutput = "";
let serverExit = null;

// Resolves with the URL of the server's first stdout line ("viewer: http://... (Ctrl-C
// stops it)"); rejects if it exits or says nothing in time.
function startServer() {
  const args = ["view", options.out, "--port", "0"];
  if (options.viewerDir) args.push("--viewer-dir", options.viewerDir);
  server = spawn(options.binary, args, { stdio: ["ignore", "pipe", "pipe"] });
  return new Promise((resolve, reject) => {
    const timer = setTimeout(() => reject(new CheckFailed(`the server printed no URL within 30 s: ${serverOutput.trim()}`)), 30000);
    const onData = (chunk) => {
      serverOutput += chunk;
      const match = /viewer: (http:\/\/127\.0\.0\.1:\d+\/)/.exec(serverOutput);
      if (match) { clearTimeout(timer); resolve(match[1]); }
    };
    server.stdout.setEncoding("utf8").on("data", onData);
    server.stderr.setEncoding("utf8").on("data", (chunk) => { serverOutput += chunk; });
    server.on("error", (e) => { clearTimeout(timer); reject(new CheckFailed(`could not start ${options.binary}: ${e.message}`)); });
    server.on("exit", (code, signal) => {
      serverExit = { code, signal };
      clearTimeout(timer);
      reject(new CheckFailed(`the server exited (${signal || code}) before printing its URL: ${serverOutput.trim()}`));
    });
  });
}

// SIGTERM, then SIGKILL if it is still there after 5 s. Resolves with how it ended.
async function stopServer() {
  if (!server || serverExit) return serverExit;
  const exited = new Promise((resolve) => server.once("exit", (code, signal) => resolve({ code, signal })));
  server.kill("SIGTERM");
  const timer = setTimeout(() => server.kill("SIGKILL"), 5000);
  serverExit = await exited;
  clearTimeout(timer);
  return serverExit;
}
// However this script ends (an exception, Ctrl-C), the server goes with it.
process.on("exit", () => { if (server && !serverExit) server.kill("SIGKILL"); });
for (const signal of ["SIGINT", "SIGTERM"]) process.on(signal, () => process.exit(1));

// ---- the checks --------------------------------------------------------------------------
function expect(condition, message) { if (!condition) throw new CheckFailed(message); }

const started = Date.now();
const summary = {
  ok: false, error: undefined, out: options.out, binary: options.binary, url: null,
  window: { id: fusedWindow.id, building: fusedWindow.building, group: fusedWindow.group },
  rejected: { id: rejected.id, building: rejected.building, reason: rejected.reason },
  checks: {}, seconds: {}, screenshots,
};
const consoleErrors = [];
const consoleWarnings = [];
const pageErrors = [];
const blocked = [];
const notFound = [];
let browser;
let exitCode = 1;
const elapsed = () => (Date.now() - started) / 1000;
const mark = (step) => { summary.seconds[step] = elapsed(); };  // seconds since the start, at the end of each step

try {
  const url = await startServer();
  const origin = url.replace(/\/$/, "");
  summary.url = url;
  mark("server");

  browser = await launchChromium(chromium, chromiumPath);
  summary.chromium = browser.version();
  const page = await openPage(browser, origin, { width: 1280, height: 800 },
                              { consoleErrors, consoleWarnings, pageErrors, blocked });
  page.on("response", (response) => { if (response.status() === 404) notFound.push(response.url()); });
  const timeoutMs = options.timeout * 1000;

  // Loaded: the page says so, or says why not (#status).
  await page.goto(url, { waitUntil: "load", timeout: 60000 });
  try {
    await page.waitForFunction(() => window.viewerReady === true, null, { timeout: timeoutMs, polling: 200 });
  } catch {
    const status = await page.textContent("#status").catch(() => "?");
    throw new CheckFailed(`the page was not ready after ${options.timeout} s (status: ${status})`);
  }
  mark("ready");
  summary.cesium = await page.evaluate(() => Cesium.VERSION);

  // 1. The legend.
  const legend = await page.$$eval("#legend li", (items) => items.map((li) => ({
    name: li.querySelector(".name").textContent, count: li.querySelector(".count").textContent,
  })));
  summary.checks.legend = legend;
  const names = legend.map((entry) => entry.name);
  expect(CLASSES.every((name) => names.includes(name)), `the legend lists ${names.join(", ")}, not all of ${CLASSES.join(", ")}`);

  // 2. The report panel.
  const shownPlacements = await page.textContent('#report dd[data-field="placements"]');
  const listed = await page.$$eval("#report li[data-placement]", (items) => items.map((li) => li.dataset.placement));
  summary.checks.report = { placements: shownPlacements, listed: listed.length, expected: notFused.length };
  expect(shownPlacements.replace(/,/g, "") === String(report.totals.placements),
         `the report panel shows ${shownPlacements} placements, the report has ${report.totals.placements}`);
  expect(listed.length === notFused.length, `the report panel lists ${listed.length} placements that did not fuse, the report has ${notFused.length}`);

  // 3. Fly to the window, click it with the mouse, read #feature. The first fused window
  // may be hidden behind a tree from where the camera stops: then the next one (at most
  // WINDOW_CANDIDATES), told apart by partAt, which looks without picking.
  const canvas = await page.$eval("#globe canvas", (c) => { const r = c.getBoundingClientRect(); return { x: r.left, y: r.top, width: r.width, height: r.height }; });
  const onCanvas = (p) => p && p.x > canvas.x && p.x < canvas.x + canvas.width && p.y > canvas.y && p.y < canvas.y + canvas.height;
  const tried = [];
  let point = null;
  for (const candidate of fusedWindows) {
    await page.evaluate((id) => window.semanticmeshViewer.flyToPlacement(id), candidate.id);
    const at = await page.evaluate((id) => window.semanticmeshViewer.placementScreenPoint(id), candidate.id);
    const part = onCanvas(at) ? await page.evaluate(({ x, y }) => window.semanticmeshViewer.partAt(x, y), at) : null;
    tried.push({ id: candidate.id, at: at && { x: Math.round(at.x), y: Math.round(at.y) }, seen: part });
    if (part && part.building === candidate.building && part.component_id === candidate.group) {
      fusedWindow = candidate;
      point = at;
      break;
    }
  }
  summary.window = { id: fusedWindow.id, building: fusedWindow.building, group: fusedWindow.group, tried };
  expect(point, `none of the windows ${fusedWindows.map((w) => w.id).join(", ")} is in sight after flyToPlacement ` +
                `(${JSON.stringify(tried)})`);
  await page.mouse.click(point.x, point.y);
  try {
    await page.waitForFunction(() => window.semanticmeshViewer.lastPick !== null, null, { timeout: 10000 });
  } catch {
    throw new CheckFailed(`a click at (${point.x.toFixed(0)}, ${point.y.toFixed(0)}) on the window ${fusedWindow.id} picked no building part`);
  }
  const shown = await page.$$eval("#feature dd[data-field]", (dds) => Object.fromEntries(dds.map((dd) => [dd.dataset.field, dd.textContent])));
  const lastPick = await page.evaluate(() => window.semanticmeshViewer.lastPick);
  summary.checks.pick = { at: { x: Math.round(point.x), y: Math.round(point.y) }, shown };
  const want = { building: fusedWindow.building, class: "Window", component_id: fusedWindow.group, component: "window", status: "fused" };
  for (const [field, value] of Object.entries(want)) {
    expect(shown[field] === value, `#feature shows ${field} "${shown[field]}" for the click on ${fusedWindow.id}, expected "${value}" ` +
                                   `(picked: ${JSON.stringify(lastPick)})`);
  }
  expect(lastPick.placement === fusedWindow.id, `lastPick.placement is ${lastPick.placement}, expected ${fusedWindow.id}`);
  mark("pick");
  // The legend counts the parts of the full-detail tiles loaded so far: near the window,
  // its building's are.
  const counted = await page.$$eval("#legend li", (items) => items.map((li) => ({
    name: li.querySelector(".name").textContent, count: li.querySelector(".count").textContent,
  })));
  summary.checks.legend_near = counted;
  const windows = Number(counted.find((entry) => entry.name === "Window").count.replace(/,/g, ""));
  expect(windows > 0, "the legend counts no Window part near a fused window");
  await page.screenshot({ path: screenshots.classes });

  // 4. The texture toggle: photo (no style), then classes again.
  const styleState = () => page.evaluate(() => ({
    style: window.semanticmeshViewer.tileset.style !== undefined,
    pressed: document.getElementById("texture-toggle").getAttribute("aria-pressed"),
  }));
  await page.click("#texture-toggle");
  await page.evaluate(() => window.semanticmeshViewer.tilesSettled());
  const photo = await styleState();
  await page.screenshot({ path: screenshots.photo });
  await page.click("#texture-toggle");
  const classes = await styleState();
  summary.checks.toggle = { photo, classes };
  expect(!photo.style && photo.pressed === "true", `after the toggle the style is still set (${JSON.stringify(photo)})`);
  expect(classes.style && classes.pressed === "false", `a second toggle did not bring the class colours back (${JSON.stringify(classes)})`);
  mark("toggle");

  // 5. Click the rejected placement in the list: the camera goes there.
  await page.click(`#report li[data-placement="${rejected.id}"]`);
  await page.evaluate(() => window.semanticmeshViewer.flight);
  const distance = await page.evaluate((id) => window.semanticmeshViewer.cameraDistanceTo(id), rejected.id);
  const current = await page.$eval(`#report li[data-placement="${rejected.id}"]`, (li) => li.classList.contains("current"));
  summary.checks.flyToRejected = { distance, current };
  expect(distance !== null && distance <= MAX_CAMERA_DISTANCE_M,
         `after a click on ${rejected.id} in the list the camera is ${distance} m from it (at most ${MAX_CAMERA_DISTANCE_M})`);
  await page.screenshot({ path: screenshots.rejected });
  mark("flyToRejected");

  // The page itself: no errors, nothing from elsewhere, no missing file.
  const problems = [];
  if (pageErrors.length) problems.push(`${pageErrors.length} uncaught error(s) in the page: ${pageErrors[0]}`);
  if (consoleErrors.length && !options.allowConsoleErrors) problems.push(`${consoleErrors.length} console error(s) in the page: ${consoleErrors[0]}`);
  if (notFound.length) problems.push(`${notFound.length} request(s) answered 404: ${notFound.slice(0, 5).join(", ")}`);
  if (blocked.length) problems.push(`${blocked.length} request(s) to elsewhere than the server: ${blocked.slice(0, 5).join(", ")}`);
  expect(problems.length === 0, problems.join("; "));
  summary.ok = true;
  exitCode = 0;
} catch (e) {
  summary.error = e instanceof CheckFailed ? e.message : `${e && e.stack ? e.stack : e}`;
  exitCode = 1;
} finally {
  if (browser) await browser.close().catch(() => {});
  summary.server = await stopServer();
}

summary.seconds.total = elapsed();
summary.page = { errors: pageErrors, consoleErrors, consoleWarnings, blockedRequests: blocked, notFound };
console.log(JSON.stringify(summary, null, 2));
if (exitCode !== 0) {
  console.error(`check_viewer: FAILED: ${summary.error}`);
  if (serverOutput.trim()) console.error(`check_viewer: the server said: ${serverOutput.trim()}`);
} else {
  console.error(`check_viewer: ok: picked ${fusedWindow.id} by a click, toggled the texture, flew to ${rejected.id} ` +
                `(${summary.seconds.total.toFixed(1)} s)`);
}
process.exit(exitCode);
