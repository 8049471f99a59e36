// The evaluation worker: compiles and evaluates documents off the editor's
// UI thread (crates/greeble-worker, its own small WebAssembly module).
// Message in: { revision, document } (the document's JSON). Message out:
// { revision, bytes } with the result encoded by greeble-worker, its buffer
// transferred rather than copied; or { revision, error } when evaluating
// failed (the module could not load, or ran out of memory), so that the
// editor never waits for an answer that will not come.
import init, { evaluate_json } from './greeble_worker.js';

const ready = init();

self.onmessage = async (event) => {
  const { revision, document } = event.data;
  try {
    await ready;
    const bytes = evaluate_json(document);
    self.postMessage({ revision, bytes }, [bytes.buffer]);
  } catch (error) {
    self.postMessage({ revision, error: String(error) });
  }
};
