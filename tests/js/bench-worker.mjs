// The evaluation worker's hot path, for docs/performance.md (a benchmark,
// not a test: it asserts nothing it measures). The served module's
// evaluation (`evaluate_json`, what `web/worker.js` runs) evaluates the paper's Fig. 2 tree at
// 1,000,021 placements (9524 cubes around the root cylinder) several times
// in a row, as the editor's worker does on each edit, two ways in
// alternation: each answer written into a new buffer, and into the buffer
// of the answer before, handed back as the editor does once it has read it.
// It runs in Node and in a Chromium page of the served app's origin (the
// browser's own engine), one after the other. Prints the header's eval_ms
// (compile and evaluate) and the whole call (evaluation and message), for
// the calls after four warm-up rounds: Chromium runs a module's functions
// in its baseline compiler first and optimises those that turn out hot,
// so its first few calls of 1M take up to three times as long (printed
// apart). Usage:
//   GREEBLE_URL=http://127.0.0.1:8123/ node bench-worker.mjs [CALLS] [node|chromium|both]
import { readFileSync } from 'node:fs';
import { resolve } from 'node:path';
import { APP_URL, launch, servedWorker } from './editor-flow.mjs';

const calls = Number(process.argv[2] ?? 8);
const where = process.argv[3] ?? 'both';
const fig2 = JSON.parse(readFileSync(resolve(import.meta.dirname, '../../assets/examples/paper-fig2.json'), 'utf8'));
const loop = fig2.nodes.find((n) => n.id === 'cubes');
loop.selection.n = 9524;
const document = JSON.stringify(fig2);
const limits = JSON.stringify({ max_instances: 4_000_000, deadline_ms: 60_000 });

/** The calls, timed: self-contained, because Chromium runs it from its
 * source (Playwright passes no closures). Returns the first call and,
 * per way, each call's eval_ms and whole time. */
function measureCalls(worker, document, limits, calls) {
  const WARM_UP_ROUNDS = 4;
  const call = (spare) => {
    const start = performance.now();
    const bytes = worker.evaluate_json(document, limits, spare);
    const whole = performance.now() - start;
    // The header only (crates/greeble-worker `encode`): reading the lists would copy 80 MB per call.
    const length = new DataView(bytes.buffer, bytes.byteOffset, bytes.byteLength).getUint32(0, true);
    const header = JSON.parse(new TextDecoder().decode(bytes.subarray(4, 4 + length)));
    if (header.evaluated?.report.instances !== 1_000_021) throw new Error(`evaluated ${header.evaluated?.report.instances}`);
    return { eval: header.evaluated.eval_ms, whole, bytes };
  };
  const first = call(undefined);
  const runs = { 'new buffer': [], 'handed back': [] };
  const warmUp = [];
  let spare = first.bytes.buffer;
  for (let k = 0; k < WARM_UP_ROUNDS + calls; k++) {
    const fresh = call(undefined);
    const reused = call(spare);
    if (reused.bytes.buffer !== spare) throw new Error('the handed-back buffer was not used');
    spare = reused.bytes.buffer;
    if (k < WARM_UP_ROUNDS) {
      warmUp.push(fresh, reused);
    } else {
      runs['new buffer'].push(fresh);
      runs['handed back'].push(reused);
    }
  }
  const times = (results) => results.map(({ eval: e, whole }) => ({ eval: e, whole }));
  return {
    first: { eval: first.eval, whole: first.whole, megabytes: first.bytes.length / 1e6 },
    warmUp: times(warmUp),
    runs: Object.fromEntries(Object.entries(runs).map(([way, results]) => [way, times(results)])),
  };
}

async function inChromium() {
  const browser = await launch();
  try {
    const page = await browser.newPage();
    // A page of the app's origin that starts nothing (the bindings' own
    // source), so that the module imports from it and no editor runs beside
    // (the editor starts only when the app's page calls `start`).
    await page.goto(new URL('greeble_editor.js', APP_URL).href);
    return await page.evaluate(
      async ([source, document, limits, calls]) => {
        const worker = await import(new URL('greeble_editor.js', location.href).href);
        await worker.default();
        const measure = new Function(`return ${source}`)();
        return measure(worker, document, limits, calls);
      },
      [measureCalls.toString(), document, limits, calls],
    );
  } finally {
    await browser.close();
  }
}

const median = (xs) => [...xs].sort((a, b) => a - b)[Math.floor(xs.length / 2)];
function report(engine, { first, warmUp, runs }) {
  console.log(`${engine}: first call: eval ${first.eval.toFixed(1)} ms, whole ${first.whole.toFixed(1)} ms, ${first.megabytes.toFixed(1)} MB`);
  console.log(`${engine}: warm-up eval_ms (new, handed back in turn): ${warmUp.map((r) => r.eval.toFixed(0)).join(', ')}`);
  for (const [way, results] of Object.entries(runs)) {
    const evals = results.map((r) => r.eval);
    const wholes = results.map((r) => r.whole);
    console.log(
      `${engine}: ${way}: eval_ms median ${median(evals).toFixed(1)} (${evals.map((x) => x.toFixed(0)).join(', ')}); ` +
        `whole call median ${median(wholes).toFixed(1)} (${wholes.map((x) => x.toFixed(0)).join(', ')})`,
    );
  }
}

if (where === 'node' || where === 'both') report('node', measureCalls(await servedWorker(), document, limits, calls));
if (where === 'chromium' || where === 'both') report('chromium', await inChromium());
