// The browser's nodes-layout export of a million placements, for
// docs/performance.md (a benchmark, not a test: it asserts nothing it
// measures). Opens the paper's Fig. 2 at 1,000,021 placements (9524 cubes
// around the root cylinder) from a share link, then exports it as a GLB
// with one node per placement through File › Export, as an artist would,
// a few times, and prints the app's own `export_ms` (#timings: writing the
// file and offering it, the `Blob` and its download included) and the
// downloaded file's size. The page is small, so that SwiftShader's frames
// of a million cubes stay in seconds. Usage:
//   GREEBLE_URL=http://127.0.0.1:8123/ node bench-export.mjs [EXPORTS]
import { deflateRawSync } from 'node:zlib';
import { readFileSync, statSync } from 'node:fs';
import { resolve } from 'node:path';
import { APP_URL, clickOn, launch, layout, menu, waitForTimings as waitForApp } from './editor-flow.mjs';

const exports = Number(process.argv[2] ?? 3);
const fig2 = JSON.parse(readFileSync(resolve(import.meta.dirname, '../../assets/examples/paper-fig2.json'), 'utf8'));
fig2.nodes.find((n) => n.id === 'cubes').selection.n = 9524;
const link = `#g1.${deflateRawSync(Buffer.from(JSON.stringify(fig2))).toString('base64url')}`;

/** Polls the timings until `ready` holds (up to ten minutes: a frame of a million cubes on SwiftShader takes seconds). */
const waitForTimings = (page, ready) => waitForApp(page, ready, { timeout: 600_000 });

const browser = await launch();
try {
  const context = await browser.newContext({ viewport: { width: 960, height: 540 }, acceptDownloads: true });
  const page = await context.newPage();
  await page.goto(APP_URL + link);
  await page.waitForSelector('#loading', { state: 'detached', timeout: 120_000 });
  await waitForTimings(page, (t) => t.instances === 1_000_021);
  let last = null;
  for (let k = 0; k < exports; k++) {
    await menu(page, 'File', 'Export');
    await clickOn(page, 'export/layout/nodes');
    // Once, not clickToClose: the export runs in the frame after the click,
    // and a second click could land on whatever is under the closed dialog.
    const [download] = await Promise.all([page.waitForEvent('download', { timeout: 600_000 }), clickOn(page, 'export/Export')]);
    const path = await download.path();
    const t = await waitForTimings(page, (t) => t.export_ms != null && t.export_ms !== last);
    last = t.export_ms;
    console.log(`export ${k + 1}: export_ms ${t.export_ms.toFixed(0)} (${(statSync(path).size / 1e6).toFixed(1)} MB, ${download.suggestedFilename()})`);
    await download.delete();
    await waitForTimings(page, () => true);
    if ('export/Export' in (await layout(page))) throw new Error('the export dialog stayed open');
  }
} finally {
  await browser.close();
}
