// The evaluation worker: compiles and evaluates documents off the editor's
// UI thread. It runs the editor's own module (greeble-worker's exports are
// part of it), compiled once by the page: so the browser downloads and
// compiles one copy of the core, not two.
// Messages in: first { module }, the compiled WebAssembly.Module, sent by
// the page (or by the editor, for a worker it starts); then { document,
// limits } (both JSON text), or { spare }: the buffer of an answer the
// editor has read, handed back (transferred) so that the next answer is
// written into it instead of into new memory. Jobs that arrive before the
// module wait for it.
// Message out: { bytes } with the result encoded by greeble-worker, its
// buffer transferred rather than copied; or { error } when evaluating failed
// (the module could not load, or ran out of memory), so that the editor
// never waits for an answer that will not come. The editor terminates a
// worker that runs past its deadline and starts another.
import init, { evaluate_json } from './greeble_editor.js';

let receiveModule;
const ready = new Promise((resolve) => { receiveModule = resolve; }).then((module) => init({ module_or_path: module }));
/** The buffer handed back last, until the next evaluation uses or drops it. */
let spare;

self.onmessage = async (event) => {
  if (event.data.module) {
    receiveModule(event.data.module);
    return;
  }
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
