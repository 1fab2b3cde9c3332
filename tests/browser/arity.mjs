// Browser test of issue 12's web half, by input events: a ternary preset loaded by permalink
// (its table against the page's constants hook for the same request, and against D_k = 3^-k),
// the arity selector (a click on "4 (quaternary)" loads a quaternary scheme with four rule
// rows), an error typed into a2[1] named at its field, the ternary subdivision view, and the
// editor at phone size.
// Usage: node tests/browser/arity.mjs http://127.0.0.1:PORT/   (scripts/test-browser.sh runs it)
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

// The constants the page's synchronous hook computes for `request`.
async function hook(page, request) {
  return page.evaluate((q) => JSON.parse(window.subdepth.constants(JSON.stringify(q))), request);
}

const exact = (rows) => rows.map((c) => c.D.exact);

await attempt("ternary preset by permalink", async () => {
  const page = await open("scheme=ternary2&K=8");
  const s = await until(page, (s) => done(s) && s.constants?.curve?.length === 8, 30000, "8 rows");
  check("the permalink's scheme is the ternary preset", s.constants.scheme.name === "ternary2" && s.constants.scheme.arity === 3 && s.constants.scheme.rules?.length === 3, JSON.stringify(s.constants.scheme));
  const h = await hook(page, s.request);
  check("state() equals constants() for the same request", JSON.stringify(exact(s.constants.curve)) === JSON.stringify(exact(h.curve)), JSON.stringify([exact(s.constants.curve), exact(h.curve)]));
  const want = [1, 2, 3, 4, 5, 6, 7, 8].map((k) => `1/${3 ** k}`);
  check("ternary 2-point: D_k = 3^-k", JSON.stringify(exact(s.constants.curve)) === JSON.stringify(want), JSON.stringify(exact(s.constants.curve)));
  check("the permalink keeps the arity", s.permalink.includes("arity=3"), s.permalink);
  await page.close();
});

await attempt("HIDS ternary 4-point in both modes", async () => {
  const page = await open("scheme=hids4&p.mu=1/12&K=4");
  let s = await until(page, (s) => done(s) && s.constants?.curve?.length === 4, 30000, "4 rows");
  // docs/ternary-findings.md: sound D1 = 4/9, D2 = 17/108 at μ = 1/12.
  check("HIDS μ = 1/12 sound: D1 = 4/9, D2 = 17/108", s.constants.curve[0].D.exact === "4/9" && s.constants.curve[1].D.exact === "17/108", JSON.stringify(exact(s.constants.curve)));
  const h = await hook(page, s.request);
  check("HIDS sound: state() equals constants()", JSON.stringify(exact(s.constants.curve)) === JSON.stringify(exact(h.curve)));
  await click(page, "mode-paper");
  s = await until(page, (s) => done(s) && s.constants?.mode === "paper", 30000, "paper mode");
  const hp = await hook(page, s.request);
  check("HIDS paper: state() equals constants(), and D_k ≥ sound from k = 2", JSON.stringify(exact(s.constants.curve)) === JSON.stringify(exact(hp.curve)) && s.constants.curve[1].D.value >= 17 / 108, JSON.stringify(exact(s.constants.curve)));
  await page.close();
});

await attempt("arity selector and rule errors, by input events", async () => {
  const page = await open("scheme=chaikin&K=6");
  await click(page, "arity");
  await sleep(200);
  await click(page, "arity-4");
  let s = await until(page, (s) => done(s) && s.constants?.scheme?.arity === 4, 30000, "a quaternary scheme");
  check("choosing m = 4 loads a quaternary preset with four rules", !!s.constants.scheme.name && s.constants.scheme.rules.length === 4 && s.widgets["a3[0]"] !== undefined, JSON.stringify(s.constants.scheme));
  const h = await hook(page, s.request);
  check("quaternary: state() equals constants()", JSON.stringify(exact(s.constants.curve)) === JSON.stringify(exact(h.curve)), JSON.stringify(exact(s.constants.curve)));
  await page.screenshot({ path: path.join(artifacts, "arity-quaternary.png") });
  await typeInto(page, "a2[1]", "1/2 + v");
  s = await until(page, (s) => s.field_errors?.["a2[1]"], 10000, "the a2[1] error");
  check("an unknown name in a2[1] is named at its field", /^a2\[1\]: unknown name 'v'/.test(s.field_errors["a2[1]"]), JSON.stringify(s.field_errors));
  await typeInto(page, "a2[1]", "0");
  s = await until(page, (s) => s.field_errors?.rules, 10000, "the sum error");
  check("a rule not summing to 1 is named", /a2 sums to/.test(s.field_errors.rules), JSON.stringify(s.field_errors));
  await page.close();
});

await attempt("ternary subdivision view", async () => {
  const page = await open("scheme=ternary2&K=4&tab=subdivision&levels=2");
  await sleep(500);
  const s = await until(page, (s) => s.widgets?.["subdivision"] && s.subdivision, 10000, "the view");
  await page.screenshot({ path: path.join(artifacts, "arity-subdivision.png") });
  // The closed pentagon refined by a ternary scheme: 5, 15, 45 points.
  check("the ternary subdivision view refines by 3 per level", JSON.stringify(s.subdivision.points) === "[5,15,45]" && !s.subdivision.error, JSON.stringify(s.subdivision));
  await page.close();
});

await attempt("a large refinement goes to a worker", async () => {
  // Quaternary, closed pentagon, 8 levels: 5 · 4^8 = 327 680 points at the deepest level,
  // 436 905 in all, above the view's 20 000 per frame: refined in a worker.
  const page = await open("scheme=dfh4-quaternary&K=4&tab=subdivision&levels=8");
  const t0 = Date.now();
  const s = await until(page, (s) => s.subdivision?.points?.length === 9, 60000, "the worker's refinement");
  const want = [0, 1, 2, 3, 4, 5, 6, 7, 8].map((k) => 5 * 4 ** k);
  check("the quaternary view at 8 levels, from the worker: 5 · 4^k points", JSON.stringify(s.subdivision.points) === JSON.stringify(want) && !s.subdivision.error, JSON.stringify(s.subdivision) + ` after ${Date.now() - t0} ms`);
  await page.screenshot({ path: path.join(artifacts, "arity-large-refinement.png") });
  await page.close();
});

await attempt("phone size", async () => {
  const phone = { width: 390, height: 844 };
  const page = await open("scheme=ternary3&K=5", phone);
  const r = await widget(page, "a2[2]");
  check("phone: the third rule's last entry fits the width", r[0] >= 0 && r[0] + r[2] <= phone.width, JSON.stringify(r));
  await page.screenshot({ path: path.join(artifacts, "arity-phone.png") });
  await page.close();
});

await browser.close();
await sleep(10);
finish();
