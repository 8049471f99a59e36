// The evaluation worker: compiles and evaluates documents off the editor's
// UI thread (crates/greeble-worker, its own small WebAssembly module).
// Message in: { revision, document } (the document's JSON). Message out:
// { revision, bytes } with the result encoded by greeble-worker, its buffer
// transferred rather than copied.
import init, { evaluate_json } from './greeble_worker.js';

const ready = init();

self.onmessage = async (event) => {
  await ready;
  const { revision, document } = event.data;
  const bytes = evaluate_json(document);
  self.postMessage({ revision, bytes }, [bytes.buffer]);
};
