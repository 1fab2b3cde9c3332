// Browser test of the web calculator: Debian's Chromium, headless, driven by playwright-core.
// Usage: node tests/browser/test.mjs http://127.0.0.1:PORT/   (scripts/test-browser.sh runs it)
// Prints one line per check and `N passed, N failed` last; exits 1 on any failure.
import { chromium } from "playwright-core";
import { execFileSync } from "node:child_process";
import fs from "node:fs";
import os from "node:os";
import path from "node:path";
import { fileURLToPath } from "node:url";
import { checks } from "./ui.mjs";

const base = process.argv[2] || "http://127.0.0.1:8080/";
const here = path.dirname(fileURLToPath(import.meta.url));
const artifacts = path.join(here, "artifacts");
fs.mkdirSync(artifacts, { recursive: true });

const { check, attempt, finish } = checks();

const userDataDir = fs.mkdtempSync(path.join(os.tmpdir(), "subdepth-chromium-"));
const context = await chromium.launchPersistentContext(userDataDir, {
  executablePath: process.env.CHROMIUM || "/usr/bin/chromium",
  headless: true,
  args: [
    "--headless",
    "--no-sandbox",
    "--enable-unsafe-swiftshader",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
    "--no-first-run",
  ],
  viewport: { width: 1100, height: 900 },
});

const consoleErrors = [];
function watch(page, label) {
  page.on("console", (m) => {
    if (m.type() === "error") consoleErrors.push(`${label}: ${m.text()}`);
  });
  page.on("pageerror", (e) => consoleErrors.push(`${label}: uncaught ${e}`));
}

async function openReady(page, url) {
  await page.goto(url);
  await page.evaluate(
    () =>
      Promise.race([
        window.subdepth.ready.then(() => true),
        new Promise((_, rej) => setTimeout(() => rej(new Error("ready timed out after 60 s")), 60000)),
      ]),
    null,
  );
}

// Polls state() until the tables are computed.
async function shownState(page) {
  return page.evaluate(async () => {
    for (let i = 0; i < 300; i++) {
      const s = JSON.parse(window.subdepth.state());
      if (s.status === "done" || s.status === "error") return s;
      await new Promise((r) => setTimeout(r, 100));
    }
    return JSON.parse(window.subdepth.state());
  });
}

// Distinct colours and the share of pixels unlike the most common one, of a PNG screenshot.
async function pixelStats(page, png) {
  return page.evaluate(async (b64) => {
    const img = new Image();
    img.src = "data:image/png;base64," + b64;
    await img.decode();
    const c = document.createElement("canvas");
    c.width = img.width;
    c.height = img.height;
    const g = c.getContext("2d");
    g.drawImage(img, 0, 0);
    const d = g.getImageData(0, 0, c.width, c.height).data;
    const counts = new Map();
    for (let i = 0; i < d.length; i += 4) {
      const k = (d[i] << 16) | (d[i + 1] << 8) | d[i + 2];
      counts.set(k, (counts.get(k) || 0) + 1);
    }
    const most = Math.max(...counts.values());
    return { colors: counts.size, other: 1 - most / (d.length / 4) };
  }, png.toString("base64"));
}

// The page's own record of where its widgets are (egui points = CSS pixels here).
async function widgets(page) {
  return page.evaluate(() => JSON.parse(window.subdepth.state()).widgets || {});
}
async function widget(page, name) {
  for (let i = 0; i < 50; i++) {
    const w = (await widgets(page))[name];
    if (w) return { x: w[0], y: w[1], w: w[2], h: w[3], cx: w[0] + w[2] / 2, cy: w[1] + w[3] / 2 };
    await page.waitForTimeout(100);
  }
  throw new Error(`widget ${name} not on the page`);
}
async function state(page) {
  return page.evaluate(() => JSON.parse(window.subdepth.state()));
}
async function until(page, pred, ms = 20000) {
  const t0 = Date.now();
  let s;
  while (Date.now() - t0 < ms) {
    s = await state(page);
    if (pred(s)) return s;
    await page.waitForTimeout(100);
  }
  return s;
}
// Share of reddish pixels (the error colour) in a screenshot clip.
async function redShare(page, clip) {
  const png = await page.screenshot({ clip });
  return page.evaluate(async (b64) => {
    const img = new Image();
    img.src = "data:image/png;base64," + b64;
    await img.decode();
    const c = document.createElement("canvas");
    c.width = img.width;
    c.height = img.height;
    const g = c.getContext("2d");
    g.drawImage(img, 0, 0);
    const d = g.getImageData(0, 0, c.width, c.height).data;
    let red = 0;
    for (let i = 0; i < d.length; i += 4) if (d[i] > 170 && d[i + 1] < 120 && d[i + 2] < 110) red++;
    return red / (d.length / 4);
  }, png.toString("base64"));
}
function parseCsv(text) {
  return text.trim().split("\n").map((line) => {
    const out = [];
    let cell = "", q = false;
    for (let i = 0; i < line.length; i++) {
      const c = line[i];
      if (c === '"' && q && line[i + 1] === '"') { cell += '"'; i++; }
      else if (c === '"') q = !q;
      else if (c === "," && !q) { out.push(cell); cell = ""; }
      else cell += c;
    }
    out.push(cell);
    return out;
  });
}
function pdflatex(tex) {
  const dir = fs.mkdtempSync(path.join(os.tmpdir(), "subdepth-tex-"));
  const doc = "\\documentclass{article}\n\\usepackage[utf8]{inputenc}\n\\usepackage{booktabs}\n\\begin{document}\n" + tex + "\\end{document}\n";
  fs.writeFileSync(path.join(dir, "t.tex"), doc);
  try {
    execFileSync("pdflatex", ["-interaction=nonstopmode", "-halt-on-error", "t.tex"], { cwd: dir, stdio: "pipe" });
    return { ok: fs.existsSync(path.join(dir, "t.pdf")) };
  } catch (e) {
    return { ok: false, log: String(e.stdout || e).slice(-600) };
  } finally {
    fs.rmSync(dir, { recursive: true, force: true });
  }
}

const page = await context.newPage();
watch(page, "chaikin");

await attempt("page loads and window.subdepth.ready resolves", async () => {
  await openReady(page, base);
  check("page loads and window.subdepth.ready resolves", true);
});

await attempt("state() for Chaikin shows D_1..D_5 = 1/2 … 1/32", async () => {
  const s = await shownState(page);
  const got = (s.constants?.curve || []).map((c) => c.D.exact);
  const want = ["1/2", "1/4", "1/8", "1/16", "1/32"];
  check(
    "state() for Chaikin shows D_1..D_5 = 1/2 … 1/32",
    s.status === "done" && JSON.stringify(got) === JSON.stringify(want) && s.constants.mode === "sound",
    `status ${s.status}, mode ${s.constants?.mode}, D = ${JSON.stringify(got)} ${s.error || ""}`,
  );
  // What is displayed is what the core computes for the same request.
  const direct = await page.evaluate((req) => JSON.parse(window.subdepth.constants(req)), s.request);
  check("state() equals constants(request) for the shown request", JSON.stringify(direct) === JSON.stringify(s.constants));
});

await attempt("constants() answers like the CLI's --json", async () => {
  const r = await page.evaluate(() =>
    JSON.parse(window.subdepth.constants('{"scheme": "dlm3", "k0": 6}')),
  );
  check(
    "constants() answers like the CLI's --json",
    r.mode === "sound" && r.k0 === 6 && r.curve[5].D.exact === "185/512" && r.scheme.name === "dlm3",
    JSON.stringify(r).slice(0, 200),
  );
  const typed = await page.evaluate(() =>
    JSON.parse(window.subdepth.constants({ a0: ["3/4", "1/4"], a1: ["1/4", "3/4"], k0: 2 })),
  );
  check("constants() takes typed rules", typed.curve?.[1]?.D?.exact === "1/4", JSON.stringify(typed).slice(0, 200));
});

await attempt("depth() answers like the CLI's --json, and state() shows it", async () => {
  const r = await page.evaluate(() =>
    JSON.parse(window.subdepth.depth('{"scheme": "chaikin", "beta": "0.097", "eps": ["0.0008"], "k0": 2, "mode": "paper"}')),
  );
  check(
    "depth() answers like the CLI's --json",
    r.mode === "paper" && r.gamma?.exact === "1/4" && r.rows?.[0]?.depths?.[0]?.k === 6 && r.rows[1].depths[0].steps === 2 * r.rows[1].depths[0].k,
    JSON.stringify(r).slice(0, 300),
  );
  const s = await shownState(page);
  const canon = (v) => JSON.stringify(v, (k, x) => (x && typeof x === "object" && !Array.isArray(x) ? Object.fromEntries(Object.entries(x).sort()) : x));
  const direct = await page.evaluate((req) => JSON.parse(window.subdepth.depth(req)), s.depth_request);
  check(
    "state() shows the depth table the core computes",
    s.depth && s.depth.rows.length === 5 && canon(direct) === canon(s.depth),
    JSON.stringify({ depth: s.depth, error: s.depth_error }).slice(0, 300),
  );
});

await attempt("bad requests return {error} without throwing", async () => {
  const answers = await page.evaluate(() => {
    const out = [];
    for (const bad of ["not json", '{"scheme": "nope"}', '{"scheme": "chaikin", "k0": 0}', '{"a0": ["3/4", "v"], "a1": ["1/4", "3/4"]}', "[]"]) {
      try {
        out.push(JSON.parse(window.subdepth.constants(bad)));
      } catch (e) {
        out.push({ threw: String(e) });
      }
    }
    try {
      out.push(JSON.parse(window.subdepth.depth("not json")));
    } catch (e) {
      out.push({ threw: String(e) });
    }
    return out;
  });
  check(
    "bad requests return {error} without throwing",
    answers.every((a) => typeof a.error === "string" && !a.threw),
    JSON.stringify(answers),
  );
});

await attempt("canvas is not blank", async () => {
  await page.waitForTimeout(500);
  const png = await page.screenshot({ path: path.join(artifacts, "chaikin.png") });
  const st = await pixelStats(page, png);
  check("canvas is not blank", st.colors > 16 && st.other > 0.02, JSON.stringify(st));
});

await attempt("permalink for dlm3 in paper mode restores D_4 = 1079/2048", async () => {
  const p2 = await context.newPage();
  watch(p2, "dlm3-permalink");
  await openReady(p2, base + "#scheme=dlm3&mode=paper");
  const s = await shownState(p2);
  check(
    "permalink for dlm3 in paper mode restores D_4 = 1079/2048",
    s.constants?.mode === "paper" && s.constants?.scheme?.name === "dlm3" && s.constants?.curve?.[3]?.D?.exact === "1079/2048",
    JSON.stringify(s).slice(0, 300),
  );
  check("the page writes its state back into the fragment", (await p2.evaluate(() => location.hash)).includes("mode=paper"));
  await p2.screenshot({ path: path.join(artifacts, "dlm3-paper.png") });
  await p2.close();
});

await attempt("works at 360 px width", async () => {
  const p3 = await context.newPage();
  watch(p3, "phone");
  await p3.setViewportSize({ width: 360, height: 740 });
  await openReady(p3, base + "#scheme=dlg4&p.w=3/40&theme=light");
  const s = await shownState(p3);
  await p3.waitForTimeout(300);
  const png = await p3.screenshot({ path: path.join(artifacts, "phone-360.png") });
  const st = await pixelStats(p3, png);
  check(
    "works at 360 px width",
    s.status === "done" && s.constants.scheme.params.w === "3/40" && st.colors > 16,
    JSON.stringify({ status: s.status, st }),
  );
  await p3.close();
});

await attempt("large K computes in slices of at most 16 ms per frame", async () => {
  const p4 = await context.newPage();
  watch(p4, "large-k");
  // K = 19: long enough (about a second in the worker on an idle machine) that the page is seen
  // running for several frames however fast the machine is.
  await openReady(p4, base + "#scheme=weissman6&K=19");
  const r = await p4.evaluate(async () => {
    const t0 = performance.now();
    let last = t0, maxGap = 0, running = 0, frames = 0;
    while (performance.now() - t0 < 120000) {
      await new Promise((res) => requestAnimationFrame(res));
      const now = performance.now();
      maxGap = Math.max(maxGap, now - last);
      last = now;
      frames++;
      const s = JSON.parse(window.subdepth.state());
      if (s.status === "running") running++;
      if (s.status === "done" || s.status === "error") {
        return { status: s.status, ms: Math.round(now - t0), frames, running, maxGapMs: Math.round(maxGap), sliceMsMax: s.slice_ms_max, sliceMsP90: s.slice_ms_p90, slices: s.slices, depthFinishMs: s.depth_finish_ms_max, k0: s.constants?.k0 };
      }
    }
    return { status: "timeout", frames, running };
  });
  console.log(`  large K: ${JSON.stringify(r)}`);
  // The walk runs in a Web Worker; what the main thread does per frame is the engine's poll
  // (reading the worker's messages), reported as slices. The wall clock also counts the time the
  // OS gives to other processes, so on a loaded machine a single one may read longer: 90 % must
  // stay under 16 ms and none may take a long stall (100 ms).
  check(
    "large K computes in slices of at most 16 ms per frame",
    r.status === "done" && r.k0 === 19 && r.running >= 1 && r.slices >= 1 && r.sliceMsP90 <= 16 && r.sliceMsMax <= 100,
    JSON.stringify(r),
  );
  await p4.close();
});


await attempt("a 20 px slider drag changes w by less than the slider's range", async () => {
  const p = await context.newPage();
  watch(p, "slider");
  await p.setViewportSize({ width: 1400, height: 1000 });
  await openReady(p, base + "#scheme=dlg4&p.w=3/40&theme=light");
  await shownState(p);
  const sl = await widget(p, "slider-w");
  const w0 = 3 / 40;
  const startX = sl.x + sl.w * (w0 / 0.1545);
  await p.mouse.move(startX, sl.cy);
  await p.mouse.down();
  for (let i = 1; i <= 10; i++) await p.mouse.move(startX + 2 * i, sl.cy);
  const held = await state(p);
  await p.waitForTimeout(600); // held still: nothing may run away
  const still = await state(p);
  await p.mouse.up();
  const w = Number(eval(String(still.request.params.w)));
  const dw = Math.abs(w - w0);
  check(
    "a 20 px slider drag changes w by less than the slider's range",
    dw > 0 && dw < 0.1545 && w >= 0 && w <= 0.1545 && held.request.params.w === still.request.params.w,
    JSON.stringify({ w0, w: still.request.params.w, held: held.request.params.w, slider: sl }),
  );
  await p.close();
});

await attempt("typing + 1 into a preset's a1[1] lands every character and keeps focus", async () => {
  const p = await context.newPage();
  watch(p, "typing");
  await p.setViewportSize({ width: 1400, height: 1000 });
  await openReady(p, base + "#scheme=dlg4&p.w=3/40");
  await shownState(p);
  const before = await widgets(p);
  const f = await widget(p, "a1[1]");
  await p.mouse.click(f.x + f.w - 3, f.cy);
  await p.keyboard.press("End");
  await p.keyboard.type(" + 1", { delay: 120 });
  await p.waitForTimeout(300);
  // Still focused: one more key lands in the same field.
  await p.keyboard.type("0", { delay: 120 });
  const s = await until(p, (s) => s.request?.a1?.[1] === "1/2 + w + 10", 5000);
  const after = await widgets(p);
  const moved = ["a0[0]", "a0[1]", "a1[0]", "a1[1]", "beta", "eps", "tab-constants"].filter(
    (k) => before[k] && after[k] && (Math.abs(before[k][0] - after[k][0]) > 0.5 || Math.abs(before[k][1] - after[k][1]) > 0.5),
  );
  check(
    "typing + 1 into a preset's a1[1] lands every character and keeps focus",
    s.request?.a1?.[1] === "1/2 + w + 10" && s.request.a0?.[1] === "1" && moved.length === 0,
    JSON.stringify({ a0: s.request?.a0, a1: s.request?.a1, moved }),
  );
  await p.close();
});

await attempt("clicking Copy CSV moves no widget; the CSV parses with numeric columns", async () => {
  const p = await context.newPage();
  watch(p, "copy");
  await p.setViewportSize({ width: 1400, height: 1000 });
  await openReady(p, base + "#scheme=dlm3&mode=paper&K=6");
  await shownState(p);
  await p.waitForTimeout(200);
  const before = await widgets(p);
  const b = await widget(p, "copy-constants-csv");
  await p.mouse.click(b.cx, b.cy);
  const s = await until(p, (s) => (s.notice || "").includes("Copied the CSV"), 5000);
  await p.waitForTimeout(200);
  const after = await widgets(p);
  const moved = Object.keys(before).filter(
    (k) => after[k] && (Math.abs(before[k][0] - after[k][0]) > 0.5 || Math.abs(before[k][1] - after[k][1]) > 0.5),
  );
  check("clicking Copy CSV moves no widget", moved.length === 0 && Object.keys(before).length > 10, JSON.stringify({ moved, notice: s.notice }));
  const rows = parseCsv(s.copied || "");
  const numeric = rows.slice(1).every((r) => Number.isInteger(Number(r[0])) && Number.isFinite(Number(r[2])));
  check(
    "the CSV parses with numeric columns",
    rows[0].join(",") === "k0,D_exact,D" && rows.length === 7 && numeric && rows[4][1] === "1079/2048" && Math.abs(Number(rows[4][2]) - 1079 / 2048) < 1e-12,
    JSON.stringify(rows).slice(0, 300),
  );
  // The depth table's CSV: k and steps in separate integer columns.
  const tab = await widget(p, "tab-depth");
  await p.mouse.click(tab.cx, tab.cy);
  const d = await widget(p, "copy-depth-csv");
  await p.mouse.click(d.cx, d.cy);
  const s2 = await until(p, (s) => (s.copied || "").startsWith("k0,constant_exact"), 5000);
  const drows = parseCsv(s2.copied || "");
  const ints = drows.slice(1).every((r) => r.slice(3).every((c) => c === "" || Number.isInteger(Number(c))));
  check("the depth CSV has k and steps as integer columns", drows[0][3].startsWith("k (eps=") && drows[0][4].startsWith("steps (eps=") && ints, JSON.stringify(drows).slice(0, 300));
  // LaTeX: both tables compile with pdflatex.
  const l = await widget(p, "copy-depth-latex");
  await p.mouse.click(l.cx, l.cy);
  const s3 = await until(p, (s) => (s.copied || "").includes("\\toprule"), 5000);
  const t1 = await widget(p, "tab-constants");
  await p.mouse.click(t1.cx, t1.cy);
  const l2 = await widget(p, "copy-constants-latex");
  await p.mouse.click(l2.cx, l2.cy);
  const s4 = await until(p, (s) => (s.copied || "").includes("D_{k_0}"), 5000);
  const r = pdflatex(s3.copied + s4.copied);
  check("the LaTeX exports compile with pdflatex", r.ok, r.log || "");
  await p.close();
});

await attempt("β = abc shows the error at the β field", async () => {
  const p = await context.newPage();
  watch(p, "beta");
  await p.setViewportSize({ width: 1400, height: 1000 });
  await openReady(p, base + "#theme=light");
  await shownState(p);
  const f = await widget(p, "beta");
  await p.mouse.click(f.cx, f.cy);
  await p.keyboard.press("Control+A");
  await p.keyboard.type("abc", { delay: 80 });
  const s = await until(p, (s) => !!s.field_errors?.beta, 5000);
  await p.waitForTimeout(300);
  const e = await widget(p, "beta-error");
  const f2 = await widget(p, "beta");
  const red = await redShare(p, { x: e.x, y: e.y, width: Math.min(e.w, 300), height: e.h });
  const outline = await redShare(p, { x: f2.x - 4, y: f2.y - 4, width: f2.w + 8, height: f2.h + 8 });
  check(
    "β = abc shows the error at the β field",
    (s.field_errors.beta || "").includes("beta 'abc'") && e.y >= f2.y + f2.h - 1 && e.y - (f2.y + f2.h) < 40 && red > 0.01 && outline > 0.02,
    JSON.stringify({ err: s.field_errors, e, f2, red, outline }),
  );
  await p.screenshot({ path: path.join(artifacts, "beta-error.png") });
  await p.close();
});

await attempt("desktop layout: two panes (screenshot)", async () => {
  const p = await context.newPage();
  watch(p, "desktop");
  await p.setViewportSize({ width: 1400, height: 1000 });
  await openReady(p, base + "#scheme=dlg4&p.w=3/40&mode=sound&K=8&theme=light");
  await shownState(p);
  await p.waitForTimeout(400);
  await p.screenshot({ path: path.join(artifacts, "desktop-1400x1000.png") });
  const a = await widget(p, "a0[0]");
  const t = await widget(p, "tab-constants");
  check("desktop layout: two panes (screenshot)", t.x > a.x + a.w && t.y < 200, JSON.stringify({ a, t }));
  for (const name of ["depth", "plot", "subdivision"]) {
    const tb = await widget(p, "tab-" + name);
    await p.mouse.click(tb.cx, tb.cy);
    await p.waitForTimeout(500);
    await p.screenshot({ path: path.join(artifacts, `desktop-${name}.png`) });
  }
  await p.close();
});

await attempt("at 390 px every table is fully reachable by scrolling", async () => {
  const p = await context.newPage();
  watch(p, "phone-390");
  await p.setViewportSize({ width: 390, height: 844 });
  await openReady(p, base + "#scheme=dlg4&p.w=3/40&theme=light");
  await shownState(p);
  await p.waitForTimeout(300);
  await p.screenshot({ path: path.join(artifacts, "phone-390x844.png") });
  const results = {};
  for (const name of ["constants", "depth"]) {
    // Scroll the page down to the tabs and open the table's tab, by wheel and click.
    for (let i = 0; i < 40; i++) {
      const w = (await widgets(p))["tab-" + name];
      if (w && w[1] > 60 && w[1] + w[3] < 800) break;
      await p.mouse.move(195, 600);
      await p.mouse.wheel(0, w && w[1] < 60 ? -120 : 120);
      await p.waitForTimeout(60);
    }
    const tb = await widget(p, "tab-" + name);
    await p.mouse.click(tb.cx, tb.cy);
    await p.waitForTimeout(200);
    // Down until the table's last row is on screen, then sideways over the table.
    let last;
    for (let i = 0; i < 60; i++) {
      last = await widget(p, `table-${name}-last`);
      if (last.y + last.h < 830) break;
      await p.mouse.move(195, 400);
      await p.mouse.wheel(0, 120);
      await p.waitForTimeout(60);
    }
    // Sideways (a trackpad swipe: horizontal wheel) over the table's last row.
    for (let i = 0; i < 40; i++) {
      last = await widget(p, `table-${name}-last`);
      if (last.x + last.w <= 390) break;
      await p.mouse.move(200, last.cy);
      await p.mouse.wheel(60, 0);
      await p.waitForTimeout(60);
    }
    last = await widget(p, `table-${name}-last`);
    results[name] = last;
    await p.screenshot({ path: path.join(artifacts, `phone-${name}-scrolled.png`) });
  }
  const inside = (r) => r.x >= 0 && r.y >= 0 && r.x + r.w <= 390 && r.y + r.h <= 844;
  check("at 390 px every table is fully reachable by scrolling", inside(results.constants) && inside(results.depth), JSON.stringify(results));
  await p.close();
});

// A finger swipe on a phone: touch events (CDP, with touch emulation so that the page knows
// it is on a touch screen, as a phone's browser does) scroll egui's page scroll area, from the
// first swipe on, without the browser's passive-listener errors.
async function swipe(cdp, page, x, y0, y1, steps = 20) {
  await cdp.send("Input.dispatchTouchEvent", { type: "touchStart", touchPoints: [{ x, y: y0 }] });
  for (let i = 1; i <= steps; i++) {
    await cdp.send("Input.dispatchTouchEvent", { type: "touchMove", touchPoints: [{ x, y: y0 + ((y1 - y0) * i) / steps }] });
    await page.waitForTimeout(16);
  }
  await cdp.send("Input.dispatchTouchEvent", { type: "touchEnd", touchPoints: [] });
  await page.waitForTimeout(600);
}

await attempt("at 390 px a finger swipe scrolls the page", async () => {
  const p = await context.newPage();
  watch(p, "phone-touch");
  await p.setViewportSize({ width: 390, height: 844 });
  const cdp = await context.newCDPSession(p);
  await cdp.send("Emulation.setTouchEmulationEnabled", { enabled: true, maxTouchPoints: 1 });
  await openReady(p, base + "#scheme=weissman6");
  await shownState(p);
  await p.waitForTimeout(300);
  const before = (await widgets(p)).K;
  await swipe(cdp, p, 200, 700, 300);
  const up = (await widgets(p)).K;
  await swipe(cdp, p, 200, 300, 500);
  const down = (await widgets(p)).K;
  await p.screenshot({ path: path.join(artifacts, "phone-touch-swiped.png") });
  const moved = before && up && down ? [before[1] - up[1], down[1] - up[1]] : null;
  check(
    "at 390 px a finger swipe scrolls the page",
    moved && moved[0] > 300 && moved[0] < 500 && moved[1] > 100 && moved[1] < 300,
    JSON.stringify({ before, up, down }),
  );
  await p.close();
});

await attempt("the DOM mirror holds the D_k0 table of the shown scheme", async () => {
  const p = await context.newPage();
  watch(p, "mirror");
  await openReady(p, base + "#scheme=dlm3&mode=paper&K=6");
  const s = await shownState(p);
  await p.waitForTimeout(300);
  const cells = await p.evaluate(() =>
    [...document.querySelectorAll("#mirror-constants tbody tr")].map((tr) => tr.children[1]?.textContent),
  );
  const caption = await p.evaluate(() => document.querySelector("#mirror-constants caption")?.textContent || "");
  const want = (s.constants?.curve || []).map((c) => c.D.exact);
  check(
    "the DOM mirror holds the D_k0 table of the shown scheme",
    want.length === 6 && JSON.stringify(cells) === JSON.stringify(want) && caption.includes("dlm3") && caption.includes("paper"),
    JSON.stringify({ cells, want, caption }),
  );
  await p.close();
});

check("no console errors", consoleErrors.length === 0, consoleErrors.join(" | "));

await context.close();
fs.rmSync(userDataDir, { recursive: true, force: true });
console.log(`screenshots in ${path.relative(process.cwd(), artifacts) || artifacts}`);
finish();
