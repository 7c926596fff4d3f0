// The live view in a real browser (issue 16): Debian's Chromium, headless,
// driven by playwright-core (which downloads no browser). Run by run.sh (ctest
// browser_view, in make test):
//   1. vsonar run --serve on the shipped recording: the page loads, frames arrive,
//      the camera picture and the radial model are drawn, pause holds the stream,
//      step lets one frame through, a ray picked on the picture shows its runs,
//      the stream plays to its end at the camera's rate, and run writes every line;
//   2. vsonar sim --serve: frames with the simulator's figures (collisions, ...).
// Screenshots go to OUT_DIR (view_run.png, view_sim.png).
import { chromium } from "playwright-core";
import { spawn } from "node:child_process";
import { readFileSync } from "node:fs";
import http from "node:http";
import assert from "node:assert/strict";

const cli = process.env.VSONAR_CLI;
const src = process.env.VSONAR_SOURCE_DIR;
const out = process.env.OUT_DIR;
const browserPath = process.env.CHROMIUM || "/usr/bin/chromium";
assert.ok(cli && src && out, "VSONAR_CLI, VSONAR_SOURCE_DIR and OUT_DIR are needed");

const started = Date.now();
function log(...a) { console.log(`browser test (${((Date.now() - started) / 1000).toFixed(1)} s):`, ...a); }

// Starts `vsonar ARGS`; resolves with the child and the view's URL once it says it.
function startServing(args) {
  const child = spawn(cli, args, { stdio: ["ignore", "pipe", "pipe"] });
  let err = "", stdout = "";
  child.stdout.on("data", (d) => (stdout += d));
  const exited = new Promise((resolve) => child.on("exit", (code) => resolve(code)));
  const url = new Promise((resolve, reject) => {
    child.stderr.on("data", (d) => {
      err += d;
      const m = /live view at (http:\/\/\S+)/.exec(err);
      if (m) resolve(m[1]);
    });
    child.on("exit", (code) => reject(new Error(`vsonar exited ${code} before serving: ${err}`)));
    // unref: a pending timer must not keep node alive after the test.
    setTimeout(() => reject(new Error("no 'live view at' line in 60 s: " + err)), 60000).unref();
  });
  return { child, url, exited, output: () => ({ stdout, err }) };
}

// Waits until the element's text matches: the page fills its texts from fetches
// it starts on load, and a busy machine answers them after page.goto returns.
async function waitForText(page, selector, re, timeout = 10000) {
  try {
    await page.waitForFunction(([sel, src, flags]) => new RegExp(src, flags).test(document.querySelector(sel).textContent),
      [selector, re.source, re.flags], { timeout });
  } catch (e) {
    assert.match(await page.textContent(selector), re);  // says what the text was
    throw e;
  }
}

const frameOf = (page) => page.evaluate(() => Number(document.body.dataset.frame || -1));
// The loop's latest frame, as the server has it (not as the page has drawn it so far).
const serverFrame = async (url) => (await (await fetch(url + "frame.json")).json()).frame;

// Pixels of the model's canvas that are not its background: something is drawn.
const drawnPixels = (page) =>
  page.evaluate(() => {
    const c = document.getElementById("model"), d = c.getContext("2d").getImageData(0, 0, c.width, c.height).data;
    let n = 0;
    for (let i = 0; i < d.length; i += 4) n += d[i] !== 0x18 || d[i + 1] !== 0x18 || d[i + 2] !== 0x18;
    return n;
  });

const kFrames = 200;  // of the recording's 251: 8 s at 25 fps

async function testRun(browser) {
  const R = `${src}/examples/recording`;
  const run = startServing(["run", "--set", `colors.table=${R}/table.tm`, "--input", `${R}/camera.avi`,
    "--poses", `${R}/poses.jsonl`, "--odometry", `${R}/odometry.csv`, "-o", `${out}/run.jsonl`,
    "--model-png", "none", "--max-frames", String(kFrames), "--serve", "127.0.0.1:0"]);
  const url = await run.url;
  log("run serves", url);
  const page = await browser.newPage({ viewport: { width: 1600, height: 1000 } });
  // A slow picture (a busy machine, a slow link): each one takes longer than a
  // frame. The page must still show pictures, skipping the ones it has no time for,
  // rather than starting a new one each frame and never finishing any.
  await page.route("**/camera.jpg*", async (route) => {
    await new Promise((resolve) => setTimeout(resolve, 120));
    await route.continue().catch(() => {});  // the page may have moved on already
  });
  // A slow answer to the page's first fetch too: the page is loaded (goto returns)
  // before it knows what it shows, as on CI's busy machine.
  await page.route("**/config", async (route) => {
    await new Promise((resolve) => setTimeout(resolve, 300));
    await route.continue().catch(() => {});
  });
  await page.goto(url);
  await waitForText(page, "#source", /vsonar run/);
  // Frames arrive. Pause at once: the stream plays at the camera's pace from
  // the start, and on a busy machine (CI, a fresh browser profile) the checks
  // of the picture and the model below took longer than the whole stream.
  await page.waitForFunction(() => Number(document.body.dataset.events) >= 10, null, { timeout: 30000 });
  // Pause: the loop holds (a frame in flight may still come). Counted on the
  // server's latest frame: on a busy machine the page may still be drawing
  // frames the loop published before the pause.
  await page.click("#pause");
  await page.waitForFunction(() => document.getElementById("status").textContent === "paused", null, { timeout: 10000 });
  // The picture and the model follow, those of the last frames while paused.
  await page.waitForFunction(() => Number(document.body.dataset.modelPoints) > 0, null, { timeout: 10000 });
  await page.waitForFunction(() => document.getElementById("camera").naturalWidth === 704, null, { timeout: 10000 });
  assert.ok((await drawnPixels(page)) > 2000, "the model canvas is drawn");
  await waitForText(page, "#health", /rays in view/);
  const held = await serverFrame(url);
  await page.waitForTimeout(1000);
  const still = await serverFrame(url);
  assert.ok(still <= held + 1, `paused, yet the loop went on: ${held} -> ${still}`);
  await page.waitForTimeout(300);
  const before = await serverFrame(url);
  // The page catches up with the loop, and then nothing more comes.
  await page.waitForFunction((f) => Number(document.body.dataset.frame) === f, before, { timeout: 10000 });
  await page.waitForTimeout(500);
  assert.equal(await serverFrame(url), before, "no frame while paused");
  assert.equal(await frameOf(page), before, "the page shows no frame while paused");
  assert.equal(await page.textContent("#status"), "paused", "frames from before the pause do not undo it");
  // Step: one frame.
  await page.click("#step");
  await page.waitForFunction((f) => Number(document.body.dataset.frame) === f + 1, before, { timeout: 10000 });
  await page.waitForTimeout(500);
  assert.equal(await serverFrame(url), before + 1, "a step is one frame");
  assert.equal(await frameOf(page), before + 1, "the page shows the stepped frame");
  // Another site's page cannot drive the loop (Origin), nor can a rebound name read it (Host).
  const evil = await fetch(url + "control", { method: "POST", body: "resume", headers: { Origin: "http://evil.example" } });
  assert.equal(evil.status, 403, "a foreign Origin is refused");
  // (fetch sets Host itself: node's http module says what a rebound name would.)
  const rebound = await new Promise((resolve, reject) => {
    const u = new URL(url);
    http.get({ host: u.hostname, port: u.port, path: "/frame.json", headers: { Host: "attacker.example:80" } },
      (res) => { res.resume(); resolve(res.statusCode); }).on("error", reject);
  });
  assert.equal(rebound, 403, "a foreign Host is refused");
  assert.equal(await page.textContent("#status"), "paused", "still paused");
  // Pick a ray: click the middle of the first scan line in view.
  const at = await page.evaluate(() => {
    const layer = document.getElementById("camlayer"), r = layer.getBoundingClientRect();
    return { left: r.left, top: r.top, width: r.width, cw: layer.width };
  });
  const ray = await page.evaluate(async () => (await (await fetch("/frame.json")).json()).rays[0]);
  assert.ok(ray && ray.runs.length > 0, "a ray in view with runs");
  const scale = at.width / at.cw, s = 4;  // the picture is the overlay at 4x (176 px wide)
  const [u0, v0, u1, v1] = ray.line;
  const x = at.left + (((u0 + u1) / 2 + 0.5) * s) * scale, y = at.top + (((v0 + v1) / 2 + 0.5) * s) * scale;
  await page.mouse.click(x, y);
  await page.waitForSelector("#runs tr:nth-child(2)", { timeout: 5000 });
  const rows = await page.locator("#runs tr").count();
  assert.ok(rows >= 2, "the picked ray's runs are listed");
  await waitForText(page, "#ray", new RegExp(`ray ${ray.k} at`));
  await page.screenshot({ path: `${out}/view_run.png` });
  // Resume: the stream plays to its end (kFrames at 25 fps) and the page says so.
  const t0 = Date.now();
  await page.click("#resume");
  await page.waitForFunction(() => document.getElementById("status").textContent === "stream ended", null, { timeout: 60000 });
  const played = (Date.now() - t0) / 1000;
  log("run: the page says the stream ended");
  const code = await run.exited;
  assert.equal(code, 0, "vsonar run exits 0: " + run.output().err);
  const lines = readFileSync(`${out}/run.jsonl`, "utf8").trim().split("\n");
  assert.equal(lines.length, kFrames);
  const last = await frameOf(page);
  assert.ok(last >= kFrames - 10, `the page saw the end of the stream (frame ${last})`);
  // At the camera's pace: the rest of the frames' stamps, not as fast as they can be read.
  const remaining = (kFrames - 1 - before) / 25;
  assert.ok(played > 0.7 * remaining, `played ${played} s for ${remaining} s of frames`);
  log(`run: ${lines.length} lines, ${rows - 1} runs on ray ${ray.k}, the rest played in ${played.toFixed(1)} s`);
  await page.close();
}

async function testSim(browser) {
  const sim = startServing(["sim", "--seconds", "6", "--seed", "2", "--video", "0", "-o", `${out}/sim`,
    "--serve", "127.0.0.1:0"]);
  const url = await sim.url;
  log("sim serves", url);
  const page = await browser.newPage({ viewport: { width: 1600, height: 1000 } });
  await page.goto(url);
  await page.waitForFunction(() => Number(document.body.dataset.events) >= 10, null, { timeout: 30000 });
  await page.waitForFunction(() => Number(document.body.dataset.modelPoints) > 0, null, { timeout: 10000 });
  await waitForText(page, "#source", /vsonar sim/);
  await waitForText(page, "#health", /collisions/);
  await page.waitForFunction(() => document.getElementById("camera").naturalWidth === 704, null, { timeout: 10000 });
  await page.screenshot({ path: `${out}/view_sim.png` });
  log("sim: screenshot taken");
  assert.equal(await sim.exited, 0, "vsonar sim exits 0: " + sim.output().err);
  log("sim: served", await page.evaluate(() => document.body.dataset.events), "frames");
  await page.close();
}

const browser = await chromium.launch({ executablePath: browserPath, headless: true, args: ["--no-sandbox"] });
try {
  await testRun(browser);
  await testSim(browser);
} finally {
  await browser.close();
}
log("passed");
