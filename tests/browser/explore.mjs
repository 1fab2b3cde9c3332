// Browser test of issue 14's web half, by input events: the Explain panel of a D_k0 row (a click
// on the row), its animation (Step), the Sweep tab (drawn, streamed from the worker; a click on
// the chart sets w and the tables recompute), the rate bracket; desktop and phone screenshots.
// Usage: node tests/browser/explore.mjs http://127.0.0.1:PORT/   (scripts/test-browser.sh runs it)
// Prints one line per check and `N passed, N failed` last.
import fs from "node:fs";
import path from "node:path";
import { fileURLToPath } from "node:url";
import { checks, click, launch, openDone, sleep, typeInto, until, widget } from "./ui.mjs";

const base = process.argv[2] || "http://127.0.0.1:8080/";
const here = path.dirname(fileURLToPath(import.meta.url));
const artifacts = path.join(here, "artifacts");
fs.mkdirSync(artifacts, { recursive: true });
const { check, attempt, finish } = checks();

const browser = await launch();
const done = (s) => s.status === "done";

const open = (fragment, size) => openDone(browser, base, fragment, size);

// The share of pixels of a clip that differ from its top-left pixel (the chart's background).
async function inked(page, r) {
  const png = await page.screenshot({ clip: { x: r[0], y: r[1], width: r[2], height: r[3] } });
  return page.evaluate(async (b64) => {
    const img = new Image();
    img.src = "data:image/png;base64," + b64;
    await img.decode();
    const c = document.createElement("canvas");
    [c.width, c.height] = [img.width, img.height];
    const g = c.getContext("2d");
    g.drawImage(img, 0, 0);
    const d = g.getImageData(0, 0, c.width, c.height).data;
    let differ = 0;
    for (let i = 0; i < d.length; i += 4) {
      if (Math.abs(d[i] - d[0]) + Math.abs(d[i + 1] - d[1]) + Math.abs(d[i + 2] - d[2]) > 24) differ++;
    }
    return differ / (d.length / 4);
  }, png.toString("base64"));
}

// The row's D_k0 as the page's constants hook computes it for the same request.
async function hookD(page, req, k0) {
  const r = await page.evaluate((q) => JSON.parse(window.subdepth.constants(q)), req);
  return r.curve?.[k0 - 1]?.D?.exact;
}

for (const [mode, want] of [
  ["paper", "1079/2048"],
  ["sound", "39/64"],
]) {
  await attempt(`explain dlm3 k0 = 4 (${mode})`, async () => {
    const page = await open(`scheme=dlm3&mode=${mode}&K=6`);
    await click(page, "row-constants-4");
    const s = await until(page, (s) => s.explain?.k0 === 4 && s.explain?.sum, 10000, "the explanation");
    const row = s.constants.curve[3].D.exact;
    const hook = await hookD(page, s.request, 4);
    check(
      `Explain (${mode}): a click on row 4 opens it; its final sum equals the row's D_4 and the hook's`,
      s.explain.sum === row && row === hook && s.explain.D === row && row === want && s.explain.mode === mode,
      JSON.stringify({ explain: s.explain, row, hook }),
    );
    check(`Explain (${mode}): k0 = 4 is not animated`, s.explain.animated === false, JSON.stringify(s.explain));
    await page.screenshot({ path: path.join(artifacts, `explain-dlm3-${mode}.png`) });
    await page.close();
  });
}

await attempt("explain: animation and refusal", async () => {
  const page = await open("scheme=chaikin&K=6");
  await click(page, "row-constants-2");
  let s = await until(page, (s) => s.explain?.k0 === 2 && s.explain?.sum, 10000, "the explanation");
  check(
    "Explain chaikin k0 = 2: sum 1/4 = D_2 (sound)",
    s.explain.sum === "1/4" && s.constants.curve[1].D.exact === "1/4",
    JSON.stringify(s.explain),
  );
  const before = s.explain.level;
  await click(page, "explain-step");
  s = await until(page, (s) => s.explain?.level !== before, 5000, "the next level");
  check("the animation advances on Step", before === 1 && s.explain.level === 2 && s.explain.animated, JSON.stringify(s.explain));
  await click(page, "explain-play");
  s = await until(page, (s) => s.explain?.playing, 5000, "playing");
  const t0 = s.explain.level;
  s = await until(page, (s) => s.explain?.level !== t0, 8000, "a level change while playing");
  check("Play advances the levels on the frame clock", s.explain.level !== t0, JSON.stringify(s.explain));
  await click(page, "explain-play");
  await click(page, "row-constants-5");
  s = await until(page, (s) => s.explain?.k0 === 5, 5000, "row 5");
  check("row k0 = 5: the panel says why it is not shown", /not explained/.test(s.explain.error || ""), JSON.stringify(s.explain));
  check(
    "the rate bracket is shown with the table, in the mode",
    s.widgets.rate && s.rate && Number(s.rate.upper.value) >= 0.5 - 1e-9 && s.rate.lower.value <= 0.5 + 1e-12,
    JSON.stringify(s.rate),
  );
  await page.close();
});

await attempt("sweep tab", async () => {
  const page = await open("scheme=dlg4&K=6");
  await click(page, "tab-sweep");
  let s = await until(page, (s) => s.sweep?.status === "done", 60000, "the sweep");
  check(
    "Sweep: dlg4 w over 0:1/8:1/400, all 51 samples, published 3/40 marked, a minimiser",
    s.sweep.range === "0:1/8:1/400" && s.sweep.samples === 51 && s.sweep.total === 51 && s.sweep.published.includes("3/40") && s.sweep.minimisers.length > 0,
    JSON.stringify(s.sweep),
  );
  const r = await widget(page, "sweep-rate-chart");
  const ink = await inked(page, r);
  check("Sweep: the rate chart is drawn (pixels differ from the background)", ink > 0.01, `ink ${ink}`);
  await page.screenshot({ path: path.join(artifacts, "sweep-desktop.png") });
  const w0 = s.request?.params?.w;
  // Click at 70 % of the plot's width (inside the axes).
  await page.mouse.click(r[0] + r[2] * 0.7, r[1] + r[3] * 0.5);
  s = await until(page, (s) => s.sweep?.set, 5000, "a w set by the click");
  const w = s.sweep.set;
  s = await until(
    page,
    (s) => done(s) && s.request?.params?.w === w && s.constants?.scheme?.params?.w === w,
    30000,
    "the tables for the new w",
  );
  check(
    "Sweep: a click on the chart sets w and the tables recompute",
    w !== w0 && s.constants.scheme.params.w === w && s.permalink.includes(`p.w=${w}`),
    JSON.stringify({ w0, w, params: s.constants?.scheme?.params }),
  );
  // A scheme without a parameter says so.
  await click(page, "tab-constants");
  await page.close();
  const p2 = await open("scheme=chaikin&tab=sweep");
  s = await until(p2, (s) => s.sweep?.status === "none", 5000, "the no-parameter note");
  check("Sweep: a scheme without a parameter says so", s.sweep.status === "none", JSON.stringify(s.sweep));
  // Too much work is refused with the message.
  await p2.close();
  const p3 = await open("scheme=dlg4&K=4&tab=sweep");
  await until(p3, (s) => s.sweep?.status === "done", 60000, "the sweep");
  await typeInto(p3, "sweep-k0", "16");
  s = await until(p3, (s) => s.sweep?.status === "error", 10000, "the cap");
  check("Sweep: the cap on samples × 2^k0 has a clear message", /the page sweeps at most/.test(s.sweep.error || ""), JSON.stringify(s.sweep));
  await p3.close();
});

await attempt("phone", async () => {
  const phone = { width: 390, height: 844 };
  const page = await open("scheme=dlm3&mode=paper&K=5", phone);
  await click(page, "row-constants-3");
  let s = await until(page, (s) => s.explain?.k0 === 3 && s.explain?.sum, 10000, "the explanation");
  check("phone: a tap on row 3 explains it", s.explain.sum === s.constants.curve[2].D.exact, JSON.stringify(s.explain));
  await widget(page, "explain-step");
  await page.screenshot({ path: path.join(artifacts, "explain-phone.png") });
  const bars = await widget(page, "explain-bars");
  check("phone: the animation fits the width", bars[0] >= 0 && bars[0] + bars[2] <= phone.width, JSON.stringify(bars));
  await page.close();
  const p2 = await open("scheme=dlg4&K=5&tab=sweep", phone);
  s = await until(p2, (s) => s.sweep?.status === "done", 60000, "the sweep");
  const r = await widget(p2, "sweep-rate-chart");
  check("phone: the sweep chart fits the width and is drawn", r[0] >= 0 && r[0] + r[2] <= phone.width && (await inked(p2, r)) > 0.01, JSON.stringify(r));
  await p2.screenshot({ path: path.join(artifacts, "sweep-phone.png") });
  await p2.close();
});

await browser.close();
await sleep(10);
finish();
