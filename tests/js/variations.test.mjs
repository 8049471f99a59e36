// Variations are the same in the browser as natively, byte for byte: the
// served app's evaluation worker module (WebAssembly, the one the editor
// runs) makes the variants of every example, and `greeble variations` (the
// native command) makes them with the same seed and strengths; each
// variant's JSON must be identical. GREEBLE_URL is the served app (`cargo
// xtask test`); GREEBLE_BIN the native command (target/debug/greeble by default).
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { execFileSync } from 'node:child_process';
import { mkdtempSync, readFileSync, readdirSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join, resolve } from 'node:path';
import { pathToFileURL } from 'node:url';
import { APP_URL } from './editor-flow.mjs';

const root = resolve(import.meta.dirname, '../..');
const greeble = process.env.GREEBLE_BIN ?? join(root, 'target/debug/greeble');
const examples = join(root, 'assets/examples');
const SETTINGS = { count: 12, seed: 7, reseed: 0.5, jitter: 0.6, structure: 0.8 };

/** The served worker module, loaded into Node from its bytes. */
async function servedWorker() {
  const dir = mkdtempSync(join(tmpdir(), 'greeble-worker-'));
  for (const name of ['greeble_worker.js', 'greeble_worker_bg.wasm']) {
    const response = await fetch(new URL(name, APP_URL));
    assert.ok(response.ok, `the app serves ${name}`);
    writeFileSync(join(dir, name), Buffer.from(await response.arrayBuffer()));
  }
  const module = await import(pathToFileURL(join(dir, 'greeble_worker.js')).href);
  await module.default({ module_or_path: readFileSync(join(dir, 'greeble_worker_bg.wasm')) });
  return module;
}

/** The native command's variants of `files` (the first varied, the others crossed in). */
function nativeVariants(files) {
  const out = mkdtempSync(join(tmpdir(), 'greeble-variations-'));
  const crossed = files.slice(1).flatMap((f) => ['--with', f]);
  execFileSync(greeble, ['variations', files[0], '-n', String(SETTINGS.count), '--seed', String(SETTINGS.seed),
    '--reseed', String(SETTINGS.reseed), '--jitter', String(SETTINGS.jitter), '--structure', String(SETTINGS.structure),
    '--no-sheet', '-o', out, ...crossed], { stdio: ['ignore', 'pipe', 'pipe'] });
  return readdirSync(out).filter((n) => n.endsWith('.json')).sort().map((n) => readFileSync(join(out, n), 'utf8'));
}

test('the browser\'s worker and the native command make the same variants, byte for byte', { skip: !APP_URL && 'GREEBLE_URL not set' }, async () => {
  const worker = await servedWorker();
  const cases = readdirSync(examples).filter((n) => n.endsWith('.json')).map((n) => [join(examples, n)]);
  cases.push([join(examples, 'greebled-tower.json'), join(examples, 'railing.json')]);
  for (const files of cases) {
    const parents = files.map((f) => JSON.parse(readFileSync(f, 'utf8')));
    const made = JSON.parse(worker.variations_json(JSON.stringify(parents), JSON.stringify(SETTINGS)));
    assert.ok(Array.isArray(made), `${files}: ${JSON.stringify(made)}`);
    const native = nativeVariants(files);
    assert.equal(made.length, SETTINGS.count);
    assert.equal(native.length, SETTINGS.count);
    made.forEach((variant, k) => assert.equal(variant.document, native[k], `${files.join(' + ')}: variant ${k + 1}`));
    const distinct = new Set(native);
    assert.ok(distinct.size >= SETTINGS.count - 2, `${files}: ${distinct.size} distinct variants`);
  }
});
