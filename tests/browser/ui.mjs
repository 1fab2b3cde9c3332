// Helpers shared by the worker test (worker.mjs) and the benchmark (bench.mjs): Chromium as
// the project launches it, and input events on the egui canvas at the places the page reports
// for its widgets (`window.subdepth.state().widgets`: name → [x, y, width, height], CSS px).
import { chromium } from "playwright-core";

export const CHROMIUM_ARGS = [
  "--headless",
  "--no-sandbox",
  "--disable-gpu",
  "--disable-quic",
  "--no-first-run",
  "--disable-background-networking",
  "--disable-component-update",
  "--disable-sync",
  "--enable-unsafe-swiftshader",
];

export async function launch() {
  return chromium.launch({
    executablePath: process.env.CHROMIUM || "/usr/bin/chromium",
    headless: true,
    args: CHROMIUM_ARGS,
  });
}

export const sleep = (ms) => new Promise((r) => setTimeout(r, ms));

export async function openReady(page, url) {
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

// A new page of `browser` at `base#fragment` (viewport `size`), once its tables are computed.
export async function openDone(browser, base, fragment, size = { width: 1280, height: 900 }) {
  const page = await browser.newPage({ viewport: size });
  await openReady(page, `${base}#${fragment}`);
  await until(page, (s) => s.status === "done", 60000, "the tables");
  return page;
}

export async function state(page) {
  return JSON.parse(await page.evaluate(() => window.subdepth.state()));
}

// Waits until `pred(state)` holds (polling), returns that state; throws after `ms`.
export async function until(page, pred, ms = 60000, what = "a condition") {
  const t0 = Date.now();
  for (;;) {
    const s = await state(page);
    if (pred(s)) return s;
    if (Date.now() - t0 > ms) throw new Error(`timed out after ${ms} ms waiting for ${what}: ${JSON.stringify(s).slice(0, 300)}`);
    await sleep(50);
  }
}

// The widget's rectangle once it is inside the viewport and still (scrolling its pane with the
// mouse wheel if needed).
export async function widget(page, name) {
  const vp = page.viewportSize();
  let last = null;
  for (let i = 0; i < 40; i++) {
    const s = await state(page);
    const r = s.widgets?.[name];
    if (!r) {
      await sleep(100);
      continue;
    }
    const inside = r[1] >= 40 && r[1] + r[3] <= vp.height - 10;
    if (!inside) {
      const x = Math.min(Math.max(r[0] + 4, 5), vp.width - 5);
      await page.mouse.move(x, vp.height / 2);
      await page.mouse.wheel(0, r[1] - vp.height / 2);
      await sleep(150);
      last = null;
      continue;
    }
    if (last && JSON.stringify(last) === JSON.stringify(r)) return r;
    last = r;
    await sleep(120);
  }
  throw new Error(`widget ${name} not found on screen`);
}

export async function click(page, name) {
  const r = await widget(page, name);
  await page.mouse.click(r[0] + r[2] / 2, r[1] + r[3] / 2);
  return r;
}

// Replaces the text of a field: click, select all, type, Enter.
export async function typeInto(page, name, text) {
  await click(page, name);
  await page.keyboard.press("Control+A");
  await page.keyboard.type(text, { delay: 20 });
  await page.keyboard.press("Enter");
}

// Sets K through the K field, confirming an expensive walk when the page asks. Returns the
// page time (performance.now()) of the input event that started the walk.
export async function setK(page, k) {
  await typeInto(page, "K", String(k));
  await sleep(300);
  const s = await state(page);
  if (s.widgets?.["K-confirm"]) {
    const r = await widget(page, "K-confirm");
    await page.evaluate(() => {
      window.__subdepthStart = null;
      addEventListener("pointerup", (e) => (window.__subdepthStart = e.timeStamp), { once: true, capture: true });
    });
    await page.mouse.click(r[0] + r[2] / 2, r[1] + r[3] / 2);
    return page.evaluate(() => window.__subdepthStart ?? performance.now());
  }
  return page.evaluate(() => performance.now());
}

// Starts recording, every animation frame, the page time, the gap since the last frame and
// the statuses and table sizes of state().
export async function startTimeline(page) {
  await page.evaluate(() => {
    const tl = { frames: [], stop: false };
    window.__timeline = tl;
    let last = performance.now();
    const tick = (now) => {
      if (tl.stop) return;
      const s = JSON.parse(window.subdepth.state());
      // The rows the page shows (its DOM mirror holds the tables drawn on the canvas).
      const shown = (id) => document.querySelectorAll(`#mirror-${id} tbody tr`).length;
      tl.frames.push({
        egui: window.subdepth.frames ? window.subdepth.frames() : null,
        shownRows: shown("constants"),
        shownDepthRows: shown("depth"),
        t: now,
        gap: now - last,
        status: s.status,
        c: s.constants_status,
        d: s.depth_status,
        k: s.constants?.k0 ?? null,
        rows: s.constants?.curve?.length ?? 0,
        drows: s.depth?.rows?.length ?? 0,
        dk: s.depth_request?.k0 ?? null,
        w: s.constants?.scheme?.params?.w ?? null,
        fraction: s.fraction ?? null,
        // The w of the request the page is computing (not of the table it shows).
        rw: s.request?.params?.w ?? null,
      });
      last = now;
      requestAnimationFrame(tick);
    };
    requestAnimationFrame(tick);
  });
}

export async function stopTimeline(page) {
  return page.evaluate(() => {
    window.__timeline.stop = true;
    return window.__timeline.frames;
  });
}

export function stats(xs) {
  const v = [...xs].sort((a, b) => a - b);
  if (v.length === 0) return { n: 0, median: NaN, p90: NaN, max: NaN };
  const at = (q) => v[Math.min(v.length - 1, Math.floor(q * v.length))];
  const r = (x) => Math.round(x * 10) / 10;
  return { n: v.length, median: r(at(0.5)), p90: r(at(0.9)), max: r(v[v.length - 1]) };
}

// The checks' tally: `check` prints one TAP-like line per check, `attempt` runs a block of checks
// and counts an exception as a failed check, `finish` prints `N passed, N failed` and exits.
export function checks() {
  let passed = 0;
  let failed = 0;
  const check = (name, ok, detail = "") => {
    if (ok) {
      passed++;
      console.log(`ok - ${name}`);
    } else {
      failed++;
      console.log(`not ok - ${name}${detail ? ": " + detail : ""}`);
    }
  };
  const attempt = async (name, f) => {
    try {
      await f();
    } catch (e) {
      check(name, false, String(e && e.stack ? e.stack.split("\n").slice(0, 2).join(" ") : e));
    }
  };
  const finish = () => {
    console.log(`${passed} passed, ${failed} failed`);
    process.exit(failed === 0 ? 0 : 1);
  };
  return { check, attempt, finish };
}
