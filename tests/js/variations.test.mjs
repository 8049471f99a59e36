// Variations in the browser: the gallery opens from the Edit menu, its
// thumbnails arrive, a click adopts a variant (the saved document is the
// native command's variant, byte for byte) and undo takes it back; and the
// served app's module (WebAssembly, as its evaluation worker runs it) makes the same
// variants of every example as `greeble variations` (the native command).
// GREEBLE_URL is the served app (`cargo xtask test`); GREEBLE_BIN the native
// command (target/debug/greeble by default). Screenshots go to
// tests/artifacts/variations-*.png.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { execFileSync } from 'node:child_process';
import { mkdtempSync, readFileSync, readdirSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join, resolve } from 'node:path';
import { APP_URL, appTimings, menu, pageTest, rectOf, regionSum, servedWorker, status, waitForStatus } from './editor-flow.mjs';

const root = resolve(import.meta.dirname, '../..');
const greeble = process.env.GREEBLE_BIN ?? join(root, 'target/debug/greeble');
const examples = join(root, 'assets/examples');
const SETTINGS = { count: 12, seed: 7, reseed: 0.5, jitter: 0.6, structure: 0.8 };
const artifacts = resolve(import.meta.dirname, '../artifacts');

/** The native command's variants of `files` (the first varied, the others crossed in). */
function nativeVariants(files, settings = SETTINGS) {
  const out = mkdtempSync(join(tmpdir(), 'greeble-variations-'));
  const crossed = files.slice(1).flatMap((f) => ['--with', f]);
  execFileSync(greeble, ['variations', files[0], '-n', String(settings.count), '--seed', String(settings.seed),
    '--reseed', String(settings.reseed), '--jitter', String(settings.jitter), '--structure', String(settings.structure),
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

/** How many pixels of a region are the thumbnails' saturated colours (not the tile's grey). */
function colourful(png, rect) {
  return regionSum(png, rect, (r, g, b) => (Math.max(r, g, b) - Math.min(r, g, b) > 50 ? 1 : 0));
}

pageTest('the gallery shows variants as they arrive, a click adopts one and undo takes it back', { acceptDownloads: true }, async (page) => {
  const before = await status(page);
  const count = before.split(' ')[0];
  const opened = Date.now();
  await menu(page, 'Edit', 'Variations');
  // Its thumbnails arrive one by one (the time to the first is printed, not asserted).
  const regionOf = (r) => ({ x: Math.round(r.x), y: Math.round(r.y), width: Math.floor(r.width), height: Math.floor(r.width) });
  const [first, tile] = [await rectOf(page, 'variations/variant/1', 20_000), await rectOf(page, 'variations/variant/3')];
  const thumbnail = async (r) => {
    for (let i = 0; i < 240; i++) {
      const drawn = colourful(await page.screenshot(), regionOf(r));
      if (drawn >= 200) return drawn;
      await page.waitForTimeout(250);
    }
    return 0;
  };
  assert.ok(await thumbnail(first) >= 200, 'the first thumbnail is drawn');
  // Printed, not asserted: the app's own time from asking to the first
  // variant's thumbnail, and what this test saw (its menu clicks and
  // screenshot polling included).
  const timings = await appTimings(page);
  console.log(`the first variant was made ${Math.round(timings.first_variant_ms)} ms after Variations was chosen; ` +
    `its thumbnail was seen ${Date.now() - opened} ms after the test began opening the menu`);
  const drawn = await thumbnail(tile);
  await page.screenshot({ path: join(artifacts, 'variations-gallery.png') });
  assert.ok(drawn >= 200, `the third variant's thumbnail is drawn: ${drawn} coloured pixels`);
  // Adopting it is one undo step; the document is the command's third variant of the example.
  await page.mouse.move(tile.x + tile.width / 2, tile.y + tile.width / 2);
  await waitForStatus(page, /previewing a variant/);
  await page.mouse.down();
  await page.mouse.up();
  // Off the gallery the viewport shows the document again: the adopted variant.
  const viewport = await rectOf(page, 'viewport');
  await page.mouse.move(viewport.x + viewport.width / 2, viewport.y + viewport.height - 20);
  await waitForStatus(page, /^(?!.*previewing).*1 undo steps/);
  await page.screenshot({ path: join(artifacts, 'variations-adopted.png') });
  const [download] = await Promise.all([page.waitForEvent('download'), page.keyboard.press('Control+s')]);
  const saved = join(mkdtempSync(join(tmpdir(), 'greeble-adopted-')), 'adopted.json');
  await download.saveAs(saved);
  const defaults = { count: 12, seed: 1, reseed: 0.5, jitter: 0.3, structure: 0.3 };
  const native = nativeVariants([join(examples, 'greebled-tower.json')], defaults);
  assert.equal(readFileSync(saved, 'utf8'), native[2], 'the adopted variant is the native command\'s, byte for byte');
  await page.keyboard.press('Control+z');
  await waitForStatus(page, new RegExp(`^${count} instances .*0 undo steps`));
});
