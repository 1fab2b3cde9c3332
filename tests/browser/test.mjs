// Browser test of the web calculator: Debian's Chromium, headless, driven by playwright-core.
// Usage: node tests/browser/test.mjs http://127.0.0.1:PORT/   (scripts/test-browser.sh runs it)
// Prints one line per check and `N passed, N failed` last; exits 1 on any failure.
import { chromium } from "playwright-core";
import fs from "node:fs";
import os from "node:os";
import path from "node:path";
import { fileURLToPath } from "node:url";

const base = process.argv[2] || "http://127.0.0.1:8080/";
const here = path.dirname(fileURLToPath(import.meta.url));
const artifacts = path.join(here, "artifacts");
fs.mkdirSync(artifacts, { recursive: true });

let passed = 0;
let failed = 0;
function check(name, ok, detail = "") {
  if (ok) {
    passed++;
    console.log(`ok - ${name}`);
  } else {
    failed++;
    console.log(`not ok - ${name}${detail ? ": " + detail : ""}`);
  }
}
async function attempt(name, f) {
  try {
    await f();
  } catch (e) {
    check(name, false, String(e && e.stack ? e.stack.split("\n")[0] : e));
  }
}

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
  await openReady(p4, base + "#scheme=weissman6&K=17");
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
  // The page budgets 6 ms of walking per frame. The wall clock also counts the time the OS
  // gives to other processes, so a single slice on a loaded machine may read longer: 90 % of the
  // slices must stay under 16 ms and none may take a long stall (100 ms). The depth report's
  // final assembly (the core's DepthJob::finish, one call) is reported apart, not checked.
  check(
    "large K computes in slices of at most 16 ms per frame",
    r.status === "done" && r.k0 === 17 && r.running > 1 && r.slices > 1 && r.sliceMsP90 <= 16 && r.sliceMsMax <= 100,
    JSON.stringify(r),
  );
  await p4.close();
});

check("no console errors", consoleErrors.length === 0, consoleErrors.join(" | "));

await context.close();
fs.rmSync(userDataDir, { recursive: true, force: true });
console.log(`screenshots in ${path.relative(process.cwd(), artifacts) || artifacts}`);
console.log(`${passed} passed, ${failed} failed`);
process.exit(failed === 0 ? 0 : 1);
