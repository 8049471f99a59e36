// Runs a wasm32-wasip1 program under Node's WASI (used by `cargo xtask bench-wasm`).
import { readFile } from 'node:fs/promises';
import { WASI } from 'node:wasi';
import process, { argv, env } from 'node:process';

const wasi = new WASI({ version: 'preview1', args: argv.slice(2), env });
const module = await WebAssembly.compile(await readFile(argv[2]));
const instance = await WebAssembly.instantiate(module, wasi.getImportObject());
const code = wasi.start(instance);
// Node 20's normal exit crashed (SIGSEGV) here while tearing down a large
// WebAssembly memory; the program has finished, so leave without teardown.
process.reallyExit(code ?? 0);
