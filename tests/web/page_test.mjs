// The web page in a real browser: Debian's headless Chromium (software GL,
// SwiftShader) driven by puppeteer-core, against a real `topomatch serve` on
// a loopback port holding generated models.
//   usage: node page_test.mjs TOPOMATCH_BINARY SOURCE_DIR OUTPUT_DIR
// Exits 77 (CTest's skip code) when Chromium or web/node_modules is missing.
import { spawn, execFileSync } from "node:child_process";
import { existsSync, mkdirSync, mkdtempSync, readFileSync, rmSync, writeFileSync } from "node:fs";
import { createRequire } from "node:module";
import { tmpdir } from "node:os";
import { join } from "node:path";
import { pathToFileURL } from "node:url";

const [binary, sourceDir, outputDir] = process.argv.slice(2);
if (!binary || !sourceDir || !outputDir) {
  console.error("usage: node page_test.mjs TOPOMATCH_BINARY SOURCE_DIR OUTPUT_DIR");
  process.exit(2);
}
const SKIP = 77;
const chromium = process.env.CHROMIUM ?? "/usr/bin/chromium";
const webDir = join(sourceDir, "web");
if (!existsSync(chromium)) {
  console.log(`SKIP: no Chromium at ${chromium} (make setup installs Debian's chromium; CHROMIUM=path overrides)`);
  process.exit(SKIP);
}
let puppeteerPath;
try {
  puppeteerPath = createRequire(join(webDir, "package.json")).resolve("puppeteer-core");
} catch {
  console.log(`SKIP: puppeteer-core is not installed in ${webDir}/node_modules (make setup runs npm ci there)`);
  process.exit(SKIP);
}
const { default: puppeteer } = await import(pathToFileURL(puppeteerPath).href);

const started = Date.now();
const work = mkdtempSync(join(tmpdir(), "topomatch-web-"));
const data = join(work, "models");
mkdirSync(data);
mkdirSync(outputDir, { recursive: true });
const run = (...args) => execFileSync(binary, args, { stdio: ["ignore", "pipe", "pipe"] }).toString();

// A small collection: three creature species in three poses, a torus and a sphere.
const labels = ["file,class"];
for (const [limbs, species] of [[4, 1], [2, 0], [6, 3]]) {
  for (const pose of [0, 1, 2]) {
    const name = `creature-k${limbs}-s${species}-p${pose}.off`;
    run("generate", "--shape", "creature", "--limbs", limbs, "--species", species, "--pose", pose, "--vertices", 2000, "-o", join(data, name));
    labels.push(`${name},creature-k${limbs}-s${species}`);
  }
}
for (const shape of ["torus", "sphere"]) {
  run("generate", "--shape", shape, "--vertices", 1500, "-o", join(data, `${shape}.off`));
  labels.push(`${shape}.off,${shape}`);
}
writeFileSync(join(data, "labels.csv"), labels.join("\n") + "\n");
const db = join(work, "models.db");
run("ingest", "--db", db, "--labels", join(data, "labels.csv"), "--quiet", data);
const query = join(work, "creature-k4-s1-p4.off");
run("generate", "--shape", "creature", "--limbs", 4, "--species", 1, "--pose", 4, "--vertices", 5000, "-o", query);
const extra = join(work, "extra-torus.off");
run("generate", "--shape", "torus", "--seed", 3, "--vertices", 1200, "-o", extra);
const several = [["sphere", 4], ["ellipsoid", 1]].map(([shape, seed]) => {
  const file = join(work, `extra-${shape}.off`);
  run("generate", "--shape", shape, "--seed", seed, "--vertices", 900, "-o", file);
  return file;
});
const malformed = join(work, "broken.off");
writeFileSync(malformed, "OFF\n4 2 0\n0 0 0\n1 0 0\n0 1\n");
const token = "web-test-token-0123456789";
writeFileSync(join(work, "token"), token);

const server = spawn(binary, ["serve", "--db", db, "--create", "--host", "127.0.0.1", "--port", "0", "--admin-token-file", join(work, "token"), "--threads", "2"], {
  stdio: ["ignore", "pipe", "pipe"],
});
let serverLog = "";
const port = await new Promise((resolve, reject) => {
  const timer = setTimeout(() => reject(new Error("serve did not log its port:\n" + serverLog)), 20000);
  const read = (chunk) => {
    serverLog += chunk;
    const m = serverLog.match(/listening on http:\/\/127\.0\.0\.1:(\d+)/);
    if (m) {
      clearTimeout(timer);
      resolve(Number(m[1]));
    }
  };
  server.stdout.on("data", read);
  server.stderr.on("data", read);
  server.on("exit", (code) => reject(new Error(`serve exited (${code}):\n${serverLog}`)));
});
const base = `http://127.0.0.1:${port}`;

const failures = [];
let current = "";
function check(condition, what) {
  if (!condition) failures.push(`${current}: ${what}`);
  return condition;
}

async function apiSearch(file, params) {
  const body = new FormData();
  body.append("mesh", new Blob([readFileSync(file)]), file.split("/").pop());
  const response = await fetch(`${base}/api/v1/search?${new URLSearchParams(params)}`, { method: "POST", body });
  return { status: response.status, body: await response.json() };
}

const browser = await puppeteer.launch({
  executablePath: chromium,
  headless: true,
  args: ["--no-sandbox", "--use-angle=swiftshader", "--enable-unsafe-swiftshader", "--disable-dev-shm-usage", "--no-first-run"],
});
const page = await browser.newPage();
await page.setViewport({ width: 1280, height: 800 });
const consoleErrors = [];
const dialogs = [];
page.on("console", (m) => m.type() === "error" && consoleErrors.push(m.text()));
page.on("pageerror", (e) => consoleErrors.push("uncaught: " + e.message));
page.on("dialog", async (d) => {
  dialogs.push(d.message());
  await d.dismiss();
});

/// Luminance variance of a canvas (or of its left or right half): 0 for a
/// blank or single-colour picture.
const variance = (selector, part = "all") =>
  page.$eval(selector, (canvas, part) => {
    const c = canvas.getContext("2d");
    const x0 = part === "right" ? Math.floor(canvas.width / 2) : 0;
    const w = part === "all" ? canvas.width : Math.floor(canvas.width / 2);
    const pixels = c.getImageData(x0, 0, w, canvas.height).data;
    let sum = 0, sq = 0, n = 0;
    for (let i = 0; i < pixels.length; i += 16) {
      const y = 0.299 * pixels[i] + 0.587 * pixels[i + 1] + 0.114 * pixels[i + 2];
      sum += y; sq += y * y; n++;
    }
    const mean = sum / n;
    return sq / n - mean * mean;
  }, part);

const step = async (name, body) => {
  current = name;
  const t = Date.now();
  try {
    await body();
  } catch (e) {
    failures.push(`${name}: ${e.stack ?? e}`);
  }
  const failed = failures.some((f) => f.startsWith(name + ":"));
  // What the page looked like when a step failed, for whoever reads the log.
  if (failed) await page.screenshot({ path: join(outputDir, `failed-${name.replace(/[^a-z0-9]+/gi, "-")}.png`) }).catch(() => {});
  console.log(`${failed ? "FAIL" : "ok  "} ${name} (${Date.now() - t} ms)`);
};

let apiTop;
try {
  await step("the page loads with its headers and no console error", async () => {
    let transferred = 0;
    const count = (r) => (transferred += Number(r.headers()["content-length"] ?? 0));
    page.on("response", count);
    const response = await page.goto(base + "/", { waitUntil: "networkidle0" });
    page.off("response", count);
    console.log(`     first view: ${(transferred / 1024).toFixed(0)} KB transferred (gzip)`);
    const headers = response.headers();
    check(headers["content-type"] === "text/html; charset=utf-8", "content-type " + headers["content-type"]);
    const csp = headers["content-security-policy"] ?? "";
    check(csp.includes("script-src 'self'") && !csp.includes("unsafe-inline") && !/https?:/.test(csp), "CSP " + csp);
    check(/^"[0-9a-f]+"$/.test(headers.etag ?? ""), "ETag " + headers.etag);
    const three = await fetch(base + "/vendor/three.core.js", { headers: { "Accept-Encoding": "gzip" } });
    check(three.headers.get("content-type") === "text/javascript; charset=utf-8", "three.core.js content-type");
    const again = await fetch(base + "/vendor/three.core.js", { headers: { "If-None-Match": three.headers.get("etag") } });
    check(again.status === 304, "If-None-Match answers " + again.status);
    await page.waitForSelector(".drop");
    check(consoleErrors.length === 0, "console errors: " + consoleErrors.join(" | "));
    check((await page.$eval("#status", (e) => e.textContent)) === "11 models", "status bar");
    // Before any search: no disabled "Search again", and a way in without a file.
    check((await page.$(".query-form button[type=submit]")) === null, "a search button with nothing to re-run");
    check((await page.$(".first-view .try-stored")) !== null, "no way in without a file");
  });

  await step("an upload ranks as the API does, with drawn previews", async () => {
    const input = await page.$("#mesh-file");
    const t0 = Date.now();
    await input.uploadFile(query);
    await page.waitForSelector(".results .card", { timeout: 20000 });
    const listed = Date.now() - t0;
    await page.waitForFunction(() => [...document.querySelectorAll(".results canvas.thumb, .query-card canvas")].every((c) => Number(c.dataset.drawn) > 0), { timeout: 20000 });
    console.log(`     5k-vertex upload: results listed after ${listed} ms, every preview drawn after ${Date.now() - t0} ms`);
    const shown = await page.$$eval(".results .card", (cards) => cards.map((c) => Number(c.dataset.id)));
    const api = await apiSearch(query, { k: 10, method: "spectral", explain: 1 });
    apiTop = api.body;
    const expected = api.body.results.map((r) => r.id);
    check(JSON.stringify(shown) === JSON.stringify(expected), `page ${shown} vs API ${expected}`);
    const names = await page.$$eval(".results .card .name", (n) => n.map((e) => e.textContent));
    check(names[0] === "1. " + api.body.results[0].name, "first name " + names[0]);
    // Each card's first bar is the direct score (before query expansion), as the API gives it.
    const direct = await page.$$eval(".results .card", (cards) => cards.map((c) => [c.querySelector(".term-name")?.textContent, c.querySelector(".term-value")?.textContent]));
    check(direct.every(([n, v], i) => n === "direct" && v === api.body.results[i].direct.toFixed(3)), "direct bars " + JSON.stringify(direct.slice(0, 3)));
    // Bars span the shown results' range: the best and the worst direct score
    // differ visibly even where both are above 0.9.
    const widths = await page.$$eval(".results .card .term:first-child .term-fill", (f) => f.map((e) => e.getBoundingClientRect().width / e.parentElement.getBoundingClientRect().width));
    check(widths[0] - widths[widths.length - 1] > 0.5, "direct bar widths " + widths.map((w) => w.toFixed(2)).join(" "));
    // The affine note only under a close result (direct >= 0.9): elsewhere the
    // affine copy being nearer says nothing worth a note.
    const notes = await page.$$eval(".results .card", (cards) => cards.map((c) => c.querySelector(".note") !== null));
    check(notes.every((n, i) => !n || (api.body.results[i].affine === true && api.body.results[i].direct >= 0.9)), "affine notes " + JSON.stringify(notes));
    // The points term is shown apart: it is not part of the score.
    const points = await page.$$eval(".results .card .term", (t) => t.filter((e) => e.querySelector(".term-name").textContent === "points").map((e) => e.classList.contains("shown-only")));
    check(points.length > 0 && points.every(Boolean), "points bars " + JSON.stringify(points));
    const count = await page.$$eval(".results canvas.thumb", (c) => c.length);
    for (let i = 1; i <= count; ++i) {
      const v = await variance(`.results li:nth-child(${i}) canvas.thumb`);
      check(v > 20, `preview ${i} looks blank (variance ${v.toFixed(1)})`);
    }
    check(await variance(".query-card canvas") > 20, "the query preview looks blank");
    // The wheel over a preview scrolls the page rather than zooming the preview.
    await page.hover(".results li:nth-child(1) canvas.thumb");
    await page.mouse.wheel({ deltaY: 400 });
    await page.waitForFunction(() => scrollY > 0, { timeout: 15000 });
    await page.evaluate(() => scrollTo(0, 0));
    await page.mouse.move(0, 0);
    check(consoleErrors.length === 0, "console errors: " + consoleErrors.join(" | "));
    await page.screenshot({ path: join(outputDir, "search.png") });
  });

  await step("opening a result draws both meshes and the correspondences", async () => {
    await page.focus(".results li:first-child button.primary");
    await page.keyboard.press("Enter");
    await page.waitForSelector('.stage[data-ready="1"]', { timeout: 20000 });
    const pairs = Number(await page.$eval(".explain-canvas", (c) => c.dataset.pairs));
    check(pairs === apiTop.results[0].pairs.length && pairs > 0, `pairs drawn ${pairs}, API ${apiTop.results[0].pairs.length}`);
    check((await page.$$(".pairs .pair")).length === pairs, "one row per pair");
    // The pairs panel scrolls with a bar of its own rather than cutting the list.
    check((await page.$eval(".pairs-panel", (p) => getComputedStyle(p).overflowY)) === "scroll", "pairs panel overflow");
    check(await variance(".explain-canvas", "left") > 20, "the query half looks blank");
    check(await variance(".explain-canvas", "right") > 20, "the result half looks blank");
    await page.hover(".pairs li:first-child .pair");
    const tip = await page.$eval(".tip", (t) => (t.hidden ? "" : t.textContent));
    const first = apiTop.results[0].pairs[0];
    check(tip.includes("similarity " + first.similarity.toFixed(3)), "tooltip: " + tip);
    const before = Number(await page.$eval(".explain-canvas", (c) => c.dataset.drawn));
    await page.focus(".explain-canvas");
    await page.keyboard.press("ArrowRight");
    await page.waitForFunction((n) => Number(document.querySelector(".explain-canvas").dataset.drawn) > n, {}, before);
    const redrawn = async (act) => {
      const n = Number(await page.$eval(".explain-canvas", (c) => c.dataset.drawn));
      await act();
      await page.waitForFunction((n) => Number(document.querySelector(".explain-canvas").dataset.drawn) > n, {}, n);
    };
    await redrawn(() => page.click('.stage .view-tools button[aria-label="Zoom in"]'));
    await redrawn(() => page.click('.stage .view-tools button[aria-label="Reset the view"]'));
    // The wheel over the explain view zooms it and leaves the page where it is.
    await page.hover(".explain-canvas");
    const scrolled = await page.evaluate(() => scrollY);
    await redrawn(() => page.mouse.wheel({ deltaY: -200 }));
    check(await page.evaluate((y) => scrollY === y, scrolled), "the wheel scrolled the page over the explain view");
    // Back home and a quarter turn, for the screenshot.
    await redrawn(() => page.click('.stage .view-tools button[aria-label="Reset the view"]'));
    await page.focus(".explain-canvas");
    await redrawn(() => page.keyboard.press("ArrowRight"));
    await page.evaluate(() => document.activeElement.blur());
    await page.hover(".pairs li:nth-child(2) .pair");
    await page.screenshot({ path: join(outputDir, "explain.png") });

    // Another species: points without a partner are drawn and counted.
    const rank = apiTop.results.findIndex((r) => r.label !== "creature-k4-s1");
    const other = apiTop.results[rank];
    const otherPoints = (await (await fetch(`${base}/api/v1/models/${other.id}`)).json()).points.length;
    const lone = apiTop.query.points.length + otherPoints - 2 * other.pairs.length;
    await page.goto(base + "/#/explain/" + rank);
    await page.waitForSelector('.stage[data-ready="1"]');
    const shown = Number(await page.$eval(".explain-canvas", (c) => c.dataset.unmatched));
    check(lone > 0 && shown === lone, `unmatched shown ${shown}, from the API ${lone}`);
    await page.screenshot({ path: join(outputDir, "explain-other.png") });

    // Ranked by the collection: a result reached through stored models shows
    // them, on its card and as thumbnails in its explain view.
    check(apiTop.diffused === true, "the search was not diffused");
    const reached = apiTop.results.findIndex((r) => r.via.length > 0);
    check(reached >= 0, "no result has via models");
    const via = apiTop.results[reached].via;
    await page.goto(base + "/#/explain/" + reached);
    await page.waitForSelector('.stage[data-ready="1"]');
    const strip = await page.$$eval(".via-strip li a", (a) => a.map((e) => e.textContent));
    check(JSON.stringify(strip) === JSON.stringify(via.map((v) => v.name)), `via strip ${strip} vs API ${via.map((v) => v.name)}`);
    await page.waitForFunction(() => [...document.querySelectorAll(".via-strip canvas.thumb")].every((c) => Number(c.dataset.drawn) > 0), { timeout: 20000 });
    check(await variance(".via-strip li:first-child canvas.thumb") > 20, "the first via thumbnail looks blank");
    await page.screenshot({ path: join(outputDir, "explain-via.png") });
    check(consoleErrors.length === 0, "console errors: " + consoleErrors.join(" | "));
  });

  await step("the page stays usable at phone width", async () => {
    await page.setViewport({ width: 390, height: 844, deviceScaleFactor: 2 });
    await page.waitForSelector(".stage.stacked", { timeout: 15000 });
    check(await page.evaluate(() => document.documentElement.scrollWidth <= innerWidth), "explain view scrolls sideways");
    await page.screenshot({ path: join(outputDir, "phone-explain.png") });
    await page.goto(base + "/#/search");
    await page.waitForSelector(".results .card");
    check(await page.evaluate(() => document.documentElement.scrollWidth <= innerWidth), "search view scrolls sideways");
    await page.screenshot({ path: join(outputDir, "phone-search.png") });
    for (const view of ["#/browse", "#/admin", "#/model/1"]) {
      await page.goto(base + "/" + view);
      await page.waitForSelector("main h1");
      await page.waitForNetworkIdle({ idleTime: 100 });
      check(await page.evaluate(() => document.documentElement.scrollWidth <= innerWidth), view + " scrolls sideways");
    }
    await page.setViewport({ width: 1280, height: 800 });
  });

  await step("a malformed file shows the API's own error", async () => {
    const api = await apiSearch(malformed, { k: 10, method: "spectral", explain: 1 });
    check(api.status === 422, "API status " + api.status);
    await page.goto(base + "/#/search");
    await page.waitForSelector(".drop");
    // Dropped on the page, as a person would.
    await page.evaluate((text) => {
      const files = new DataTransfer();
      files.items.add(new File([text], "broken.off"));
      document.querySelector(".drop").dispatchEvent(new DragEvent("drop", { dataTransfer: files, bubbles: true, cancelable: true }));
    }, readFileSync(malformed, "utf8"));
    await page.waitForSelector(".search .error:not([hidden])", { timeout: 10000 });
    const text = await page.$eval(".search .error", (e) => e.textContent);
    check(text === `HTTP ${api.status} ${api.body.error.code}: ${api.body.error.message}`, "shown: " + text);
  });

  const xss = "<img src=x onerror=alert(1)>";
  let xssId = null;
  await step("admin refuses without the token and ingests with it", async () => {
    await page.goto(base + "/#/admin");
    await page.waitForSelector("#ingest-files");
    await (await page.$("#ingest-files")).uploadFile(extra);
    await page.click(".ingest button[type=submit]");
    await page.waitForSelector(".uploads li.failed", { timeout: 10000 });
    const refused = await page.$eval(".uploads li.failed .result", (e) => e.textContent);
    check(refused === "HTTP 401 unauthorized: admin endpoints need 'Authorization: Bearer TOKEN'", "without token: " + refused);

    await page.type("#admin-token", token);
    await page.click(".token button[type=submit]");
    check(await page.evaluate(() => !location.href.includes("web-test-token")), "the token is in the URL");
    check(await page.evaluate(() => localStorage.length === 0), "the token went to localStorage");
    await (await page.$("#ingest-files")).uploadFile(...several);
    await page.click(".ingest button[type=submit]");
    await page.waitForFunction(() => document.querySelectorAll(".uploads li.ok").length === 2, { timeout: 20000 });
    const progress = await page.$$eval(".uploads li progress", (bars) => bars.map((b) => b.value));
    check(progress.length === 2 && progress.every((v) => v === 1), "progress " + progress);
    const health = await (await fetch(`${base}/api/v1/healthz`)).json();
    check(health.models === 13, "models after ingesting two: " + health.models);
    // The bar's count follows without a route change.
    await page.waitForFunction(() => document.getElementById("status").textContent === "13 models", { timeout: 10000 });
    await (await page.$("#ingest-files")).uploadFile(extra);
    await page.type("#ingest-name", xss);
    await page.type("#ingest-label", "torus");
    await page.click(".ingest button[type=submit]");
    await page.waitForSelector(".uploads li.ok", { timeout: 20000 });
    xssId = Number(await page.$eval(".uploads li.ok", (e) => e.dataset.id));
    const stored = await (await fetch(`${base}/api/v1/models/${xssId}`)).json();
    check(stored.name === xss && stored.label === "torus", "stored as " + JSON.stringify(stored.name));
    await page.screenshot({ path: join(outputDir, "admin.png") });
  });

  await step("a model named like HTML is shown as text", async () => {
    await page.goto(base + "/#/browse");
    await page.waitForSelector(".models .card");
    await page.type("#name-filter", "onErr");  // filters as one types, case-insensitive
    await page.waitForFunction(() => document.querySelectorAll(".models .card").length === 1, { timeout: 15000 });
    check(await page.evaluate(() => document.activeElement?.id === "name-filter"), "typing lost the focus");
    const names = await page.$$eval(".models .card .name", (n) => n.map((e) => e.textContent));
    check(names.length === 1 && names[0] === xss, "names " + JSON.stringify(names));
    check((await page.$$("main img")).length === 0, "an img element was created");
    await page.screenshot({ path: join(outputDir, "browse.png") });
    const stored = await (await fetch(`${base}/api/v1/models/${xssId}`)).json();
    await page.goto(base + `/#/model/${xssId}`);
    await page.waitForFunction((x) => document.querySelector("#model-title")?.textContent === x, { timeout: 15000 }, xss);
    await page.waitForFunction(() => Number(document.querySelector("canvas.detail")?.dataset.drawn) > 0, { timeout: 10000 });
    check(await variance("canvas.detail") > 20, "the model page's view looks blank");
    check((await page.$$("table.points tbody tr")).length === stored.points.length, "one row per point");
    await page.screenshot({ path: join(outputDir, "model.png") });
    check((await page.$$("main img")).length === 0 && dialogs.length === 0, "script ran: " + dialogs.join());
  });

  await step("admin deletes with the token and is refused without", async () => {
    await page.goto(base + "/#/admin");
    await page.type("#admin-filter", "onerror");
    await page.click(".remove button[type=submit]");
    const button = `.admin-models button[data-id="${xssId}"]`;
    await page.waitForFunction((sel) => document.querySelectorAll(".admin-models tbody tr").length === 1 && document.querySelector(sel),
      { timeout: 15000 }, button);
    await page.click(".token button[type=button]"); // forget the token
    await page.click(button);
    await page.click(button);
    await page.waitForFunction((id) => document.querySelector(`.admin-models tr[data-id="${id}"] .result`)?.textContent, {}, xssId);
    const refused = await page.$eval(`.admin-models tr[data-id="${xssId}"] .result`, (e) => e.textContent);
    check(refused.startsWith("HTTP 401 unauthorized: "), "without token: " + refused);
    check((await fetch(`${base}/api/v1/models/${xssId}`)).status === 200, "deleted without the token");
    await page.type("#admin-token", token);
    await page.click(".token button[type=submit]");
    await page.click(button);
    await page.click(button);
    await page.waitForSelector(`.admin-models tr.removed[data-id="${xssId}"]`, { timeout: 15000 });
    check((await fetch(`${base}/api/v1/models/${xssId}`)).status === 404, "still stored after delete");
    check((await page.$(button)) === null, "a deleted row keeps its delete button");
    const models = (await (await fetch(`${base}/api/v1/healthz`)).json()).models;
    await page.waitForFunction((n) => document.getElementById("status").textContent === n + " models", { timeout: 10000 }, models);
  });

  await step("the first view offers a stored model as the query", async () => {
    await page.goto(base + "/#/browse");
    await page.goto(base + "/", { waitUntil: "networkidle0" });  // a fresh page: no search yet
    await page.waitForSelector(".first-view .try-stored");
    await page.click(".first-view .try-stored");
    await page.waitForSelector(".results .card", { timeout: 20000 });
    check(/^#\/similar\/\d+$/.test(await page.evaluate(() => location.hash)), "went to " + (await page.evaluate(() => location.hash)));
  });
} finally {
  await browser.close();
  // The server writes to the folder as it stops (the database, its index
  // files): it must be gone before the folder is removed.
  const stopped = server.exitCode !== null || server.signalCode !== null ? Promise.resolve()
    : new Promise((resolve) => server.once("exit", resolve));
  server.kill("SIGTERM");
  const late = setTimeout(() => server.kill("SIGKILL"), 10000);
  await stopped;
  clearTimeout(late);
  rmSync(work, { recursive: true, force: true });
}

const unexpected = consoleErrors.filter((e) => !/status of (401|422)/.test(e));
if (unexpected.length) failures.push("console errors: " + unexpected.join(" | "));
console.log(`browser test: ${failures.length} failures in ${((Date.now() - started) / 1000).toFixed(1)} s; screenshots in ${outputDir}`);
for (const f of failures) console.log("FAIL " + f);
process.exit(failures.length ? 1 : 0);
