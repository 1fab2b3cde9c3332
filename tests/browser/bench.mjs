// Benchmark of the web page against the native CLI (issue 10). Not a test: it prints numbers.
// Usage: node tests/browser/bench.mjs http://127.0.0.1:PORT/ path/to/subdepth [K]
// (scripts/bench-web.sh builds both and runs it).
//
// 1. Opens weissman6 with w = 3/256 at 1400×1000, records requestAnimationFrame gaps for 3 s
//    idle and for 3 s while the mouse moves over the page (egui draws every frame then).
// 2. Sets K through the K field by input events (click, type, Enter, and the page's
//    confirmation button), and records every frame until the full D_k0 table and the full depth
//    table are shown.
// 3. Runs the native CLI on the very requests the page shows (state().request and
//    depth_request), best of three, and prints the ratios.
import { spawnSync } from "node:child_process";
import fs from "node:fs";
import os from "node:os";
import path from "node:path";
import { launch, openReady, setK, sleep, startTimeline, state, stats, stopTimeline, until } from "./ui.mjs";

const base = process.argv[2] || "http://127.0.0.1:8080/";
const cli = process.argv[3] || "target/release/subdepth";
const K = Number(process.argv[4] || 20);
// BENCH_WORKERS=N: the page's ?workers=N (default: the page's own choice).
const query = process.env.BENCH_WORKERS ? `?workers=${process.env.BENCH_WORKERS}` : "";
const hash = query + "#scheme=weissman6&p.w=3/256";

function cliArgs(cmd, req, dir) {
  const a = [cmd];
  if (req.scheme) a.push("--scheme", req.scheme);
  if (req.a0) a.push("--a0", req.a0.join(", "));
  if (req.a1) a.push("--a1", req.a1.join(", "));
  for (const [k, v] of Object.entries(req.params || {})) a.push("--param", `${k}=${v}`);
  if (req.k0) a.push("--k0", String(req.k0));
  if (req.mode) a.push("--mode", req.mode);
  if (cmd === "constants" && req.which) a.push("--which", req.which);
  if (cmd === "depth") {
    if (req.beta) a.push("--beta", req.beta);
    if (req.eps) a.push("--eps", req.eps.join(","));
    if (req.surface) a.push("--surface");
    if (req.closed) a.push("--closed");
    if (req.rounding) a.push("--rounding", req.rounding);
    if (req.polygon) {
      const file = path.join(dir, "polygon.txt");
      const p = req.polygon;
      const text = typeof p === "string" ? p : Array.isArray(p[0]?.[0]) ? p.map((row) => row.map((pt) => pt.join(", ")).join("\n")).join("\n\n") : p.map((pt) => pt.join(", ")).join("\n");
      fs.writeFileSync(file, text + "\n");
      a.push("--polygon", file);
    }
  }
  a.push("--json");
  return a;
}

function timeCli(args, runs = 3) {
  const times = [];
  let out = "";
  for (let i = 0; i < runs; i++) {
    const t0 = process.hrtime.bigint();
    const r = spawnSync(cli, args, { encoding: "utf8", maxBuffer: 1 << 28 });
    const ms = Number(process.hrtime.bigint() - t0) / 1e6;
    if (r.status !== 0) throw new Error(`${cli} ${args.join(" ")}: exit ${r.status}: ${r.stderr}`);
    out = r.stdout;
    times.push(ms);
  }
  return { ms: Math.min(...times), runs: times.map(Math.round), out };
}

const browser = await launch();
const page = await browser.newPage({ viewport: { width: 1400, height: 1000 } });
await openReady(page, base + hash);
await until(page, (s) => s.status === "done", 60000, "the K = 5 tables");

// Baselines: idle, and with egui drawing every frame (mouse moving).
await startTimeline(page);
await sleep(3000);
const idle = (await stopTimeline(page)).slice(1).map((f) => f.gap);
await startTimeline(page);
const tMove = Date.now();
for (let i = 0; Date.now() - tMove < 3000; i++) {
  await page.mouse.move(900 + (i % 40) * 5, 500 + (i % 7) * 3);
  await sleep(16);
}
const drawing = (await stopTimeline(page)).slice(1).map((f) => f.gap);

// The job, started through the UI.
await page.evaluate(() => window.subdepth.engineStats(true));
await startTimeline(page);
const t0 = await setK(page, K);
const done = await until(page, (s) => s.status === "done" && s.constants?.k0 === K && s.depth?.rows?.length === K, 600000, `K = ${K}`);
await sleep(300);
const frames = await stopTimeline(page);
const engine = JSON.parse(await page.evaluate(() => window.subdepth.engineStats(false)));
const after = frames.filter((f) => f.t >= t0);
const first = (pred) => after.find(pred)?.t;
// Rows the page shows (its DOM mirror), while the walk still runs.
const tRows12 = first((f) => f.shownRows >= Math.min(12, K) && f.t > t0 && (f.c === "running" || f.k === K));
const tD = first((f) => f.c === "done" && f.k === K);
const tDepth = first((f) => f.d === "done" && f.drows === K && f.dk === K);
const duringFrames = after.filter((f) => f.t <= (tDepth ?? Infinity));
const during = duringFrames.slice(1).map((f) => f.gap);
const eguiFrames = duringFrames.length ? duringFrames[duringFrames.length - 1].egui - duringFrames[0].egui : null;
if (process.env.BENCH_TIMELINE) console.log(JSON.stringify(duringFrames.map((f) => [Math.round(f.t - t0), Math.round(f.gap), f.egui, f.c, f.d, f.shownRows])));
const shot = path.join(os.tmpdir(), "subdepth-bench.png");
await page.screenshot({ path: shot });
// The same two requests through window.subdepth.run (a worker, no UI): the wasm's own speed.
const direct = await page.evaluate(async ([c, d]) => {
  const time = async (r) => {
    const t = performance.now();
    await window.subdepth.run(r);
    return performance.now() - t;
  };
  await time({ constants: { ...c, k0: 12 } }); // start the worker
  return { constants: await time({ constants: c }), depth: await time({ depth: d }) };
}, [done.request, done.depth_request]);
await browser.close();

// The native CLI on the same requests.
const dir = fs.mkdtempSync(path.join(os.tmpdir(), "subdepth-bench-"));
const nc = timeCli(cliArgs("constants", done.request, dir));
const nd = timeCli(cliArgs("depth", done.depth_request, dir));
// The CLI adds the rate bracket (`rate`), which the page does not compute: compare the rest.
const withoutRate = (r) => { const { rate, ...rest } = r; return rest; };
const same = JSON.stringify(withoutRate(JSON.parse(nc.out))) === JSON.stringify(withoutRate(done.constants));
fs.rmSync(dir, { recursive: true, force: true });

const r1 = (x) => Math.round(x);
const ui = { firstRows: tRows12 && r1(tRows12 - t0), dTable: tD && r1(tD - t0), depthTable: tDepth && r1(tDepth - t0) };
const ratio = { dTable: ui.dTable / nc.ms, depthTable: ui.depthTable / nd.ms };
const gaps = { idle: stats(idle), drawing: stats(drawing), job: stats(during) };
const diff = (k) => Math.round((gaps.job[k] - gaps.drawing[k]) * 10) / 10;
console.log(`bench-web: weissman6, w = 3/256, K = ${K}, sound mode, 1400×1000`);
console.log(`  UI (input events): rows 1..12 after ${ui.firstRows} ms, full D table after ${ui.dTable} ms, full depth table after ${ui.depthTable} ms`);
console.log(`  the page's engine, submission to result (without the frame that shows it): constants ${r1(done.constants_took_ms ?? NaN)} ms, depth ${r1(done.depth_took_ms ?? NaN)} ms: ÷ native ${(done.constants_took_ms / nc.ms).toFixed(2)} and ${(done.depth_took_ms / nd.ms).toFixed(2)}`);
console.log(`  native CLI (best of 3): constants ${r1(nc.ms)} ms ${JSON.stringify(nc.runs)}, depth ${r1(nd.ms)} ms ${JSON.stringify(nd.runs)}; the D table shown equals the CLI's JSON: ${same}`);
console.log(`  window.subdepth.run (a worker, no UI): constants ${r1(direct.constants)} ms, depth ${r1(direct.depth)} ms: wasm / native ${(direct.constants / nc.ms).toFixed(2)} and ${(direct.depth / nd.ms).toFixed(2)}`);
console.log(`  ratio UI / native: D table ${ratio.dTable.toFixed(2)}, depth table ${ratio.depthTable.toFixed(2)} (target <= 1.5)`);
console.log(`  rAF gaps (ms): idle ${JSON.stringify(gaps.idle)}; drawing every frame ${JSON.stringify(gaps.drawing)}; during the job ${JSON.stringify(gaps.job)}`);
console.log(`  job minus drawing: median ${diff("median")} ms, p90 ${diff("p90")} ms, max ${diff("max")} ms (target: no computation-caused gap above 50 ms)`);
console.log(`  main thread in Engine::poll during the job: ${JSON.stringify(engine)}; frames egui drew during the job: ${eguiFrames}`);
console.log(`  screenshot: ${shot}`);
console.log(JSON.stringify({ K, ui, engine_took: { constants: done.constants_took_ms, depth: done.depth_took_ms }, native: { constants: r1(nc.ms), depth: r1(nd.ms) }, worker: direct, ratio, gaps, engine, same }));
