// The evaluation worker's hot path, for docs/performance.md (a benchmark,
// not a test: it asserts nothing it measures). The served worker module
// (the same code `web/worker.js` runs) evaluates the paper's Fig. 2 tree at
// 1,000,021 placements (9524 cubes around the root cylinder) several times
// in a row, as the editor's worker does on each edit, two ways in
// alternation: each answer written into a new buffer, and into the buffer
// of the answer before, handed back as the editor does once it has read it.
// Prints the header's eval_ms (compile and evaluate) and the whole call
// (evaluation and message). Usage:
//   GREEBLE_URL=http://127.0.0.1:8123/ node bench-worker.mjs [CALLS]
import { readFileSync } from 'node:fs';
import { resolve } from 'node:path';
import { readWorkerHeader, servedWorker } from './editor-flow.mjs';

const calls = Number(process.argv[2] ?? 8);
const fig2 = JSON.parse(readFileSync(resolve(import.meta.dirname, '../../assets/examples/paper-fig2.json'), 'utf8'));
const loop = fig2.nodes.find((n) => n.id === 'cubes');
loop.selection.n = 9524;
const document = JSON.stringify(fig2);
const limits = JSON.stringify({ max_instances: 4_000_000, deadline_ms: 60_000 });
const worker = await servedWorker();

/** One call as the worker makes it; its header's eval_ms, the call's time and the answer. */
function call(spare) {
  const start = performance.now();
  const bytes = worker.evaluate_json(document, limits, spare);
  const whole = performance.now() - start;
  // The header only: reading the lists would copy 80 MB per call.
  const { header } = readWorkerHeader(bytes);
  if (header.evaluated?.report.instances !== 1_000_021) throw new Error(`evaluated ${header.evaluated?.report.instances}`);
  return { eval: header.evaluated.eval_ms, whole, bytes };
}

const first = call(undefined);
console.log(`first call: eval ${first.eval.toFixed(1)} ms, whole ${first.whole.toFixed(1)} ms, ${(first.bytes.length / 1e6).toFixed(1)} MB`);
const runs = { 'new buffer': [], 'handed back': [] };
let spare = first.bytes.buffer;
for (let k = 0; k < calls; k++) {
  runs['new buffer'].push(call(undefined));
  const reused = call(spare);
  if (reused.bytes.buffer !== spare) throw new Error('the handed-back buffer was not used');
  runs['handed back'].push(reused);
  spare = reused.bytes.buffer;
}
const median = (xs) => [...xs].sort((a, b) => a - b)[Math.floor(xs.length / 2)];
for (const [way, results] of Object.entries(runs)) {
  const evals = results.map((r) => r.eval);
  const wholes = results.map((r) => r.whole);
  console.log(
    `${way}: eval_ms median ${median(evals).toFixed(1)} (${evals.map((x) => x.toFixed(0)).join(', ')}); ` +
      `whole call median ${median(wholes).toFixed(1)} (${wholes.map((x) => x.toFixed(0)).join(', ')})`,
  );
}
