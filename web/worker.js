// The evaluation worker: compiles and evaluates documents off the editor's
// UI thread (crates/greeble-worker, its own small WebAssembly module).
// Message in: { document, limits } (both JSON text), or { spare }: the
// buffer of an answer the editor has read, handed back (transferred) so
// that the next answer is written into it instead of into new memory.
// Message out: { bytes } with the result encoded by greeble-worker, its
// buffer transferred rather than copied; or { error } when evaluating failed
// (the module could not load, or ran out of memory), so that the editor
// never waits for an answer that will not come. The editor terminates a
// worker that runs past its deadline and starts another.
import init, { evaluate_json } from './greeble_worker.js';

const ready = init();
/** The buffer handed back last, until the next evaluation uses or drops it. */
let spare;

self.onmessage = async (event) => {
  if (event.data.spare) {
    spare = event.data.spare;
    return;
  }
  const { document, limits } = event.data;
  try {
    await ready;
    const given = spare;
    spare = undefined;
    const bytes = evaluate_json(document, limits, given);
    self.postMessage({ bytes }, [bytes.buffer]);
  } catch (error) {
    self.postMessage({ error: String(error) });
  }
};
