// The web editor in a real browser (Debian's Chromium, headless, driven by
// playwright-core): once on WebGL2 and once on WebGPU, both on SwiftShader.
// GREEBLE_URL is the served app (`cargo xtask test` builds and serves it).
// Screenshots of every step are kept in tests/artifacts/ and checked by pixels.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { execFileSync } from 'node:child_process';
import { mkdirSync, readFileSync, writeFileSync } from 'node:fs';
import { join, resolve } from 'node:path';
import validator from 'gltf-validator';
import { PNG } from 'pngjs';
import { addFromMenu, appTimings, BACKENDS, centreOf, changedShare, clickOn, clickToClose, drag, glbJson, launch, menu, regionSum, status, viewportRect, waitForStatus, waitForTimings } from './editor-flow.mjs';

const url = process.env.GREEBLE_URL;
// The native command, whose export the editor's download must match.
const greeble = process.env.GREEBLE_BIN ?? resolve(import.meta.dirname, '../../target/debug/greeble');
const artifacts = resolve(import.meta.dirname, '../artifacts');
mkdirSync(artifacts, { recursive: true });

/** Counts pixels of a screenshot region that are saturated colours (orange
 * cubes, blue cylinders), not the dark background or the UI's greys. */
async function colourfulPixels(page, rect) {
  return regionSum(await page.screenshot(), rect, (r, g, b) => {
    const max = Math.max(r, g, b), min = Math.min(r, g, b);
    return max - min > 60 && max > 90 ? 1 : 0;
  });
}

/** Clicks "smooth edges" and waits until the view has drawn with `samples` samples. */
async function toggleSmoothing(page, samples) {
  const before = (await appTimings(page)).views_drawn;
  await clickOn(page, 'view/smooth-edges');
  await waitForTimings(page, (t) => t.view_samples === samples && t.views_drawn > before, {
    timeout: 30_000,
    what: `the view to draw with ${samples} sample(s)`,
  });
}

/** A screenshot of the viewport once two in a row agree (the page shows a
 * frame the app drew a frame or two later), the pointer away from it: on
 * the empty right end of the menu bar, where nothing shows a tooltip (one
 * over the viewport would differ between pictures). */
async function settledView(page, viewport) {
  await page.mouse.move(page.viewportSize().width - 8, 11);
  let last = await page.screenshot({ clip: viewport });
  for (let i = 0; i < 20; i++) {
    await page.waitForTimeout(300);
    const now = await page.screenshot({ clip: viewport });
    if (now.equals(last)) return now;
    last = now;
  }
  throw new Error('the viewport never settled');
}

/** How many pixels of the viewport differ between two screenshots of it,
 * and those that differ inside a surface: where neither picture has a
 * pixel of another colour beside it (smoothing changes edges only). */
function edgeDifferences(a, b, viewport) {
  const [pa, pb] = [PNG.sync.read(a), PNG.sync.read(b)];
  const at = (image, x, y) => (y * image.width + x) * 4;
  const close = (image, k, other, l) => [0, 1, 2].every((c) => Math.abs(image.data[k + c] - other.data[l + c]) <= 3);
  const onEdge = (image, x, y) => [[x - 1, y], [x + 1, y], [x, y - 1], [x, y + 1]]
    .some(([i, j]) => !close(image, at(image, i, j), image, at(image, x, y)));
  let differing = 0;
  const inside = [];
  for (let y = 1; y < viewport.height - 1; y++) {
    for (let x = 1; x < viewport.width - 1; x++) {
      if (close(pa, at(pa, x, y), pb, at(pb, x, y))) continue;
      differing++;
      if (!onEdge(pa, x, y) && !onEdge(pb, x, y) && inside.length < 5) inside.push([x, y]);
    }
  }
  return { differing, inside };
}

// What the status bar names each backend; the app must really draw with it
// (wgpu falls back to WebGL2 silently when WebGPU has no adapter).
const BACKEND_LABEL = { webgl2: 'WebGL2', webgpu: 'WebGPU' };

for (const backend of Object.keys(BACKENDS)) {
  test(`the editor loads and draws geometry (${backend})`, { skip: !url && 'GREEBLE_URL not set' }, async () => {
    // Playwright gives every launch a fresh, empty profile.
    const browser = await launch(backend);
    try {
      const page = await browser.newPage({ viewport: { width: 1280, height: 720 } });
      const errors = [];
      page.on('console', (m) => { if (m.type() === 'error') errors.push(m.text()); });
      page.on('pageerror', (e) => errors.push(String(e)));
      const started = Date.now();
      await page.goto(url);
      // The loading screen goes once the app runs.
      await page.waitForSelector('#loading', { state: 'detached', timeout: 120_000 });
      // The viewport (right of the node graph, left of the properties) shows the tower.
      const viewport = await viewportRect(page);
      let pixels = 0;
      for (let i = 0; i < 120 && pixels < 500; i++) {
        pixels = await colourfulPixels(page, viewport);
        if (pixels < 500) await page.waitForTimeout(250);
      }
      const firstFrameMs = Date.now() - started;
      await page.screenshot({ path: join(artifacts, `editor-${backend}-loaded.png`) });
      assert.ok(pixels >= 500, `geometry drawn in the viewport: ${pixels} colourful pixels`);
      assert.ok((await status(page)).includes(BACKEND_LABEL[backend]), `drawn with ${BACKEND_LABEL[backend]}: ${await status(page)}`);
      const timings = await appTimings(page);
      assert.equal(timings.worker, true, 'evaluation runs in the web worker, off the UI thread');
      // The app's own measure (from the navigation's start to the frame after
      // the one that drew instances), without this test's screenshot polling.
      assert.ok(timings.first_geometry_ms > 0, `the app measured its first frame with geometry: ${JSON.stringify(timings)}`);
      console.log(`${backend}: first frame with geometry at ${timings.first_geometry_ms.toFixed(0)} ms (the app), seen by the test at ${firstFrameMs} ms`);
      writeFileSync(join(artifacts, `editor-${backend}-timing.json`), JSON.stringify({ firstFrameMs, firstGeometryMs: timings.first_geometry_ms, pixels }));

      // Smooth edges (on by default): four samples per pixel. Off, the view
      // draws one, and the picture changes along the edges only; on again,
      // it is the first picture.
      // The first frame with instances is drawn with one sample, the next smoothed.
      for (let i = 0; i < 40 && (await appTimings(page)).view_samples !== 4; i++) await page.waitForTimeout(250);
      assert.equal((await appTimings(page)).view_samples, 4, 'the view smooths its edges with four samples');
      const smoothed = await settledView(page, viewport);
      await toggleSmoothing(page, 1);
      const jagged = await settledView(page, viewport);
      await toggleSmoothing(page, 4);
      const smoothedAgain = await settledView(page, viewport);
      await toggleSmoothing(page, 1);
      const jaggedAgain = await settledView(page, viewport);
      await toggleSmoothing(page, 4);
      writeFileSync(join(artifacts, `editor-${backend}-view-smoothed.png`), smoothed);
      writeFileSync(join(artifacts, `editor-${backend}-view-jagged.png`), jagged);
      const { differing, inside } = edgeDifferences(jagged, smoothed, viewport);
      assert.ok(differing > 200, `smoothing changes the edges: ${differing} pixels differ`);
      assert.deepEqual(inside, [], 'and nothing inside a surface');
      assert.equal(edgeDifferences(smoothedAgain, smoothed, viewport).differing, 0, 'smoothed again, the view is the first picture');
      assert.equal(edgeDifferences(jaggedAgain, jagged, viewport).differing, 0, 'and without smoothing, the same picture each time');

      // An edit is on screen when the GPU has drawn it: the app times the
      // view's draw of the new evaluation past the frame that submits it
      // (on WebGPU submitting does not wait), and the status line's frame
      // is what a frame costs, the UI thread's part and the view's GPU time.
      const before = await appTimings(page);
      await menu(page, 'Examples', 'paper-fig3');
      const edited = await waitForTimings(page, (t) => t.generation > before.generation && t.instances === 13 && t.edit_to_frame_drawn_ms != null, { what: 'the edit drawn' });
      assert.ok(edited.edit_to_frame_ms > 0 && edited.edit_to_frame_drawn_ms >= edited.edit_to_frame_ms,
        `the edit ends no sooner than its frame: ${JSON.stringify(edited)}`);
      assert.ok(edited.views_drawn > before.views_drawn && edited.view_gpu_ms > 0 && edited.ui_ms > 0,
        `the view's draw and the frame are timed: ${JSON.stringify(edited)}`);
      console.log(`${backend}: edit to frame ${edited.edit_to_frame_ms.toFixed(1)} ms, drawn ${edited.edit_to_frame_drawn_ms.toFixed(1)} ms, view ${edited.view_gpu_ms.toFixed(1)} ms, UI ${edited.ui_ms.toFixed(1)} ms`);
      assert.deepEqual(errors.filter((e) => !e.includes('favicon')), [], 'no errors in the console');
    } finally {
      await browser.close();
    }
  });
}


for (const backend of Object.keys(BACKENDS)) test(`an artist opens an example, adds and edits a node, saves, reopens and exports (${backend})`, { skip: !url && 'GREEBLE_URL not set' }, async () => {
  const browser = await launch(backend);
  try {
    const context = await browser.newContext({ viewport: { width: 1280, height: 720 }, acceptDownloads: true });
    const page = await context.newPage();
    const shot = async (name) => {
      await page.waitForTimeout(600);
      const png = await page.screenshot({ path: join(artifacts, `flow-${backend}-${name}.png`) });
      return png;
    };
    await page.goto(url);
    await page.waitForSelector('#loading', { state: 'detached', timeout: 120_000 });
    await waitForStatus(page, /618 instances/);
    const tower = await shot('01-loaded');

    const VIEWPORT = await viewportRect(page);
    // Examples > paper-fig3.
    await menu(page, 'Examples', 'paper-fig3');
    await waitForStatus(page, /^13 instances/);
    const fig3 = await shot('02-example');
    assert.ok(changedShare(tower, fig3, VIEWPORT) > 0.05, 'the picture changed to the example');

    // Select the cube loop (click it), add a sphere below it from the menu (Space, search, Enter).
    await clickOn(page, 'node/cube-segment');
    await addFromMenu(page, 'Space', 'sphere', /^Sphere$/, async () => {}, [200, 500]);
    const added = await waitForStatus(page, /^25 instances/);
    assert.match(added, /25 instances/, 'a sphere on each of the 12 cubes');
    const withSpheres = await shot('03-added');
    assert.ok(changedShare(fig3, withSpheres, VIEWPORT) > 0.0002, 'the spheres are drawn');

    // Change a parameter of the new node: drag its scale in the properties panel.
    const scale = await centreOf(page, 'field/scale/u');
    await drag(page, scale, [scale[0] + 100, scale[1]], 10);
    const edited = await shot('04-parameter');
    assert.ok(changedShare(withSpheres, edited, VIEWPORT) > 0.002, 'dragging the scale changes the picture');

    // Save: the document downloads as JSON holding the new node.
    const [download] = await Promise.all([page.waitForEvent('download'), menu(page, 'File', 'Save')]);
    const saved = join(artifacts, `flow-${backend}-saved.json`);
    await download.saveAs(saved);
    const doc = JSON.parse(readFileSync(saved, 'utf8'));
    assert.equal(doc.format, 'greeble');
    assert.ok(doc.nodes.some((n) => n.kind === 'detail' && n.shape === 'sphere'), 'the saved document has the sphere');

    // Open something else, then reopen the saved file through the file picker.
    await menu(page, 'Examples', 'scifi-panel');
    await waitForStatus(page, /^129 instances/);
    const [chooser] = await Promise.all([page.waitForEvent('filechooser'), menu(page, 'File', 'Open')]);
    await chooser.setFiles(saved);
    await waitForStatus(page, /^25 instances/);
    await shot('05-reopened');

    // Export a GLB (the dialog's defaults) and validate it.
    await menu(page, 'File', 'Export');
    const [glb] = await Promise.all([page.waitForEvent('download'), clickToClose(page, 'export/Export')]);
    const glbPath = join(artifacts, `flow-${backend}-export.glb`);
    await glb.saveAs(glbPath);
    const report = await validator.validateBytes(new Uint8Array(readFileSync(glbPath)));
    assert.equal(report.issues.numErrors, 0);
    assert.equal(report.issues.numWarnings, 0);
    // Its nodes are the `greeble` command's for the same document: named as
    // the artist named the graph nodes, their extras tracing the nodes' ids.
    const cliPath = join(artifacts, `flow-${backend}-export-cli.glb`);
    execFileSync(greeble, ['export', saved, '-o', cliPath], { stdio: ['ignore', 'pipe', 'pipe'] });
    const nodesOf = (path) => glbJson(readFileSync(path)).nodes.map((n) => ({ name: n.name, extras: n.extras }));
    assert.deepEqual(nodesOf(glbPath), nodesOf(cliPath));
    assert.ok(nodesOf(glbPath).some((n) => n.name.startsWith('Cylinder') && n.extras?.greeble_node === 'trunk'), JSON.stringify(nodesOf(glbPath)));

    // A malformed file: a clear message, and the document stays.
    const bad = join(artifacts, `flow-${backend}-malformed.json`);
    writeFileSync(bad, '{"format": "greeble", "version": 2, "nodes": [');
    const [chooser2] = await Promise.all([page.waitForEvent('filechooser'), menu(page, 'File', 'Open')]);
    await chooser2.setFiles(bad);
    const message = await waitForStatus(page, /Cannot open/);
    assert.match(message, /^25 instances/, 'the current document is intact');
    assert.match(message, /not valid JSON/);
    await shot('06-malformed');
  } finally {
    await browser.close();
  }
});

// Where the page gave the editor no evaluation worker (as after the
// watchdog's restart), the editor starts its own and sends it the module it
// runs in (`wasm_bindgen::module()`, crates/greeble-editor/src/web.rs): that
// worker evaluates the next document, with no restart and no fall-back to
// the UI thread.
test('a worker the editor starts itself runs the editor\'s module', { skip: !url && 'GREEBLE_URL not set' }, async () => {
  const browser = await launch('webgl2');
  try {
    const page = await browser.newPage({ viewport: { width: 1280, height: 720 } });
    const workers = [];
    page.on('worker', (worker) => workers.push(worker.url()));
    // The page still starts its worker, but the editor does not find it.
    await page.addInitScript(() => Object.defineProperty(window, 'greebleEvalWorker', { get: () => undefined, set: () => {} }));
    await page.goto(url);
    await page.waitForSelector('#loading', { state: 'detached', timeout: 120_000 });
    // The tower's first evaluation is quick and runs on the UI thread; the next document's goes to the worker.
    await waitForStatus(page, /618 instances/);
    await menu(page, 'Examples', 'paper-fig3');
    await waitForStatus(page, /^13 instances/);
    assert.equal((await appTimings(page)).worker, true, 'evaluated off the UI thread');
    assert.equal(workers.length, 2, `the page's worker and the editor's own, none restarted: ${workers.join(', ')}`);
  } finally {
    await browser.close();
  }
});
