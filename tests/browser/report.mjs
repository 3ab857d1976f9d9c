// Opens regusc HTML reports in headless Chromium as a user would, and fails on what a user would see:
// a console error or a network request, a missing program, curve or chart, a player that does not
// advance when Play is pressed, step and scrub that do not move it, annotations that do not fold.
//
//   node report.mjs [--max-load-ms N] KIND:FILE.html ...     (KIND: synth or eval)
//
// A full-page screenshot of each report goes to target/report-screens/ beside the file's folder
// (the CI keeps it as an artifact). Exit 1 on the first failure, with what failed.
import { chromium } from "playwright-core";
import { mkdirSync, statSync } from "node:fs";
import { basename, dirname, join, resolve } from "node:path";
import { pathToFileURL } from "node:url";

const args = process.argv.slice(2);
let maxLoadMs = 5000;
const reports = [];
for (let i = 0; i < args.length; i++) {
  if (args[i] === "--max-load-ms") maxLoadMs = Number(args[++i]);
  else {
    const [kind, file] = args[i].split(/:(.*)/s);
    if (!["synth", "eval"].includes(kind) || !file) {
      console.error(`usage: node report.mjs [--max-load-ms N] synth|eval:FILE.html ...  (got ${args[i]})`);
      process.exit(2);
    }
    reports.push({ kind, file: resolve(file) });
  }
}
if (reports.length === 0) {
  console.error("usage: node report.mjs [--max-load-ms N] synth|eval:FILE.html ...");
  process.exit(2);
}

function check(cond, what) {
  if (!cond) throw new Error(what);
}

const browser = await chromium.launch({
  executablePath: process.env.CHROMIUM || "/usr/bin/chromium",
  args: [
    "--no-sandbox",
    "--disable-gpu",
    "--disable-quic",
    "--no-first-run",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
  ],
});

let failed = false;
for (const { kind, file } of reports) {
  const started = Date.now();
  const page = await browser.newPage({ viewport: { width: 1280, height: 900 } });
  const problems = [];
  page.on("console", (m) => {
    if (m.type() === "error" || m.type() === "warning") problems.push(`console ${m.type()}: ${m.text()}`);
  });
  page.on("pageerror", (e) => problems.push(`page error: ${e.message}`));
  // The page must work offline: anything but the file itself is a failure.
  const url = pathToFileURL(file).href;
  await page.route("**/*", (route) => {
    const u = route.request().url();
    if (u === url || u.startsWith("data:")) return route.continue();
    problems.push(`request: ${u}`);
    return route.abort();
  });
  try {
    await page.goto(url, { waitUntil: "load" });
    const loadMs = await page.evaluate(() => {
      const [nav] = performance.getEntriesByType("navigation");
      return Math.round(nav.loadEventEnd || performance.now());
    });
    check(loadMs <= maxLoadMs, `loaded in ${loadMs} ms (more than ${maxLoadMs})`);

    // The program, highlighted, with at least one skill call.
    const lines = await page.locator("#code .ln").count();
    check(lines > 0, "no program lines");
    // A partial synthesis may have found no statement at all; its header says so.
    const partial = (await page.locator("#code .cm", { hasText: "PARTIAL" }).count()) > 0;
    check(partial || (await page.locator("#code .sk").count()) > 0, "no skill highlighted in the program");
    const anns = await page.locator("#code .ann").count();
    if (anns > 0) {
      await page.click("#ann-toggle");
      check((await page.locator("#code .ann.folded").count()) === anns, "Fold did not fold every annotation");
      check(!(await page.locator("#code .ann .ln").first().isVisible()), "a folded annotation is still visible");
      await page.click("#ann-toggle");
      check((await page.locator("#code .ann.folded").count()) === 0, "Show did not unfold the annotations");
    }

    if (kind === "synth") {
      check((await page.locator("#curve-steps svg path").count()) > 0, "no learning curve");
      await page.click('.tab[data-tab="curve-programs"]');
      check(await page.locator("#curve-programs svg").isVisible(), "the curve against programs does not show");
      check((await page.locator("table.sketches tbody tr").count()) > 0, "no sketches listed");
      check((await page.locator("table.rounds tbody tr").count()) > 0, "no rounds listed");
    } else {
      check((await page.locator(".charts .bar").count()) > 0, "no reward histogram");
      check((await page.locator("#success-rate").textContent()).endsWith("%"), "no success rate");
    }
    const rows = await page.locator("table.runs tbody tr").count();
    check(rows > 0, "no episode table");
    // Sorting by reward puts the best first after two clicks (descending).
    const reward = page.locator("table.runs thead th", { hasText: "reward" });
    await reward.click();
    await reward.click();
    const top = parseFloat(await page.locator("table.runs tbody tr td:nth-child(4)").first().getAttribute("data-v"));
    const all = await page.$$eval("table.runs tbody tr td:nth-child(4)", (tds) => tds.map((t) => parseFloat(t.dataset.v)));
    check(top === Math.max(...all), `sorting by reward: first ${top}, best ${Math.max(...all)}`);

    // The gallery and the player: play advances, pause holds, step and scrub move, the picture changes.
    check((await page.locator(".gallery .ep").count()) > 0, "no gallery");
    const frameText = async () => (await page.locator("#frame").textContent()).trim();
    const frameOf = async () => parseInt((await frameText()).match(/frame (\d+)/)[1], 10);
    const framesIn = async () => parseInt((await frameText()).match(/\/ (\d+)/)[1], 10);
    // The first gallery episode with more than a few frames.
    const eps = await page.locator(".gallery .ep").count();
    let picked = -1;
    for (let k = 0; k < eps && picked < 0; k++) {
      await page.locator(".gallery .ep").nth(k).click();
      if ((await framesIn()) > 3) picked = k;
    }
    check(picked >= 0, "no episode in the gallery has more than 3 frames");
    check((await frameOf()) === 1, `a newly loaded episode starts at ${await frameText()}`);
    const stage = page.locator("#stage");
    const before = await stage.screenshot();
    await page.click("#play");
    await page.waitForFunction(() => /frame ([3-9]|\d\d+)/.test(document.querySelector("#frame").textContent), null, { timeout: 10000 });
    await page.click("#play"); // pause
    const paused = await frameOf();
    check(paused >= 3, `play reached only frame ${paused}`);
    await page.waitForTimeout(400);
    check((await frameOf()) === paused, "pause does not hold the frame");
    const after = await stage.screenshot();
    check(!before.equals(after), "the picture did not change while playing");
    await page.click("#next");
    check((await frameOf()) === paused + 1, "step does not advance one frame");
    await page.click("#prev");
    check((await frameOf()) === paused, "step back does not go back one frame");
    const n = await framesIn();
    await page.locator("#scrub").fill(String(n - 1));
    check((await frameOf()) === n, `scrubbing to the end shows ${await frameText()}`);
    await page.keyboard.press("ArrowLeft");
    check((await frameOf()) === n - 1, "the left arrow does not step back");

    check(problems.length === 0, problems.join("; "));
    // Two screenshots: the top of the page (figures, program) and the player mid-episode.
    const shots = join(dirname(dirname(file)), "report-screens");
    mkdirSync(shots, { recursive: true });
    const shot = join(shots, basename(file).replace(/\.html$/, ".png"));
    await page.locator("#player").scrollIntoViewIfNeeded();
    await page.evaluate(() => window.scrollBy(0, 200));
    await page.screenshot({ path: shot.replace(/\.png$/, "-player.png") });
    await page.evaluate(() => window.scrollTo(0, 0));
    await page.screenshot({ path: shot });
    const kb = Math.round(statSync(file).size / 1024);
    console.log(`ok   ${basename(file)}  ${kb} KiB, loaded in ${loadMs} ms, ${rows} episodes listed, played to frame ${paused} of ${n}, tested in ${Date.now() - started} ms; ${shot}`);
  } catch (e) {
    failed = true;
    console.log(`FAIL ${basename(file)}: ${e.message}${problems.length ? " (also: " + problems.join("; ") + ")" : ""}`);
  } finally {
    await page.close();
  }
}
await browser.close();
process.exit(failed ? 1 : 0);
