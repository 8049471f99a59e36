// The artist's own meshes in a real browser (headless Chromium, WebGL2 on
// SwiftShader): a hull dropped onto the editor becomes an asset in the
// library, is placed at the root, a kit part dropped next is put on the
// hull's up-facing faces through the add menu, and the export holds each
// mesh once with the part instanced. GREEBLE_URL is the served app (`cargo
// xtask test`). Screenshots go to tests/artifacts/meshes-*.png.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { mkdirSync, readFileSync } from 'node:fs';
import { join, resolve } from 'node:path';
import { changedShare, clickOn, clickToClose, glbJson, launch, layout, menu, rectOf, regionSum, viewportRect, waitForStatus } from './editor-flow.mjs';

const url = process.env.GREEBLE_URL;
const root = resolve(import.meta.dirname, '../..');
const artifacts = resolve(import.meta.dirname, '../artifacts');
mkdirSync(artifacts, { recursive: true });

async function shot(page, name) {
  await page.waitForTimeout(600);
  return page.screenshot({ path: join(artifacts, `meshes-${name}.png`) });
}

/** Drops a file of the repository onto the editor's canvas, as a file manager would. */
async function dropFile(page, path) {
  const bytes = [...readFileSync(join(root, path))];
  const name = path.split('/').pop();
  await page.evaluate(({ bytes, name }) => {
    const transfer = new DataTransfer();
    transfer.items.add(new File([new Uint8Array(bytes)], name));
    const canvas = document.querySelector('canvas');
    for (const type of ['dragenter', 'dragover', 'drop']) {
      canvas.dispatchEvent(new DragEvent(type, { dataTransfer: transfer, bubbles: true, cancelable: true }));
    }
  }, { bytes, name });
}

/** The id of the one node whose layout name starts with `node/<stem>`. */
async function nodeId(page, stem) {
  const names = Object.keys(await layout(page)).filter((n) => n.startsWith(`node/${stem}`) && n.split('/').length === 2);
  assert.equal(names.length, 1, `one ${stem} node: ${names}`);
  return names[0];
}

test('a dropped hull is greebled with a dropped kit part on its up-facing faces, and exported', { skip: !url && 'GREEBLE_URL not set' }, async () => {
  const browser = await launch();
  try {
    const context = await browser.newContext({ viewport: { width: 1280, height: 720 }, acceptDownloads: true });
    const page = await context.newPage();
    await page.goto(url);
    await page.waitForSelector('#loading', { state: 'detached', timeout: 120_000 });
    await waitForStatus(page, /instances/);
    await menu(page, 'File', 'New');
    await waitForStatus(page, /^0 instances/);
    const empty = await page.screenshot();

    await dropFile(page, 'assets/kit/hull.glb');
    await rectOf(page, 'library/asset/hull/add');
    await shot(page, '01-hull-in-library');
    // Placed below the root (selected), at its centre.
    await clickOn(page, 'node/root');
    await clickOn(page, 'library/asset/hull/add');
    await waitForStatus(page, /^1 instances/);
    const hullShot = await shot(page, '02-hull-placed');
    const view = await viewportRect(page);
    assert.ok(changedShare(empty, hullShot, view) > 0.05, 'the hull is drawn');
    // The library's thumbnail shows the hull on the viewport's background:
    // its corner is the colour of the viewport's top corner (above the grid).
    const thumbnail = await rectOf(page, 'library/asset/hull');
    const mean = (x, y) => [0, 1, 2].map((c) => regionSum(hullShot, { x, y, width: 4, height: 4 }, (...rgb) => rgb[c]) / 16);
    const [inThumbnail, inView] = [mean(Math.ceil(thumbnail.x) + 2, Math.ceil(thumbnail.y) + 2), mean(view.x + 8, view.y + 8)];
    assert.ok(inThumbnail.every((c, k) => Math.abs(c - inView[k]) <= 4), `thumbnail background ${inThumbnail}, viewport's ${inView}`);

    // The kit part: dropped, then put on the hull's up-facing faces from the add menu.
    await dropFile(page, 'assets/kit/bolt.obj');
    await rectOf(page, 'library/asset/bolt/add');
    const graph = await rectOf(page, 'graph');
    // Frame the graph (Home) so that the new node is in view, then select it.
    await page.mouse.move(graph.x + graph.width / 2, graph.y + graph.height / 2);
    await page.keyboard.press('Home');
    await page.waitForTimeout(500);
    await clickOn(page, await nodeId(page, 'hull'));
    await page.mouse.move(graph.x + graph.width / 2, graph.y + graph.height - 60);
    await page.keyboard.press('Shift+A');
    await page.waitForTimeout(400);
    await page.keyboard.type('bolt faces');
    await page.keyboard.press('Enter');
    const placed = await waitForStatus(page, /^([2-9]|\d\d+) instances/);
    const count = Number(/^(\d+) instances/.exec(placed)[1]);
    assert.ok(count > 2, `bolts on the hull's up-facing faces: ${placed}`);
    assert.match(placed, /0 errors, 0 warnings/, 'faces follow the mesh (a bounding-box selection would warn)');
    const greebled = await shot(page, '03-greebled');
    assert.ok(changedShare(hullShot, greebled, await viewportRect(page)) > 0.001, 'the bolts are drawn');

    // Exported: each mesh once, the bolts instanced on it.
    await menu(page, 'File', 'Export');
    const [download] = await Promise.all([page.waitForEvent('download'), clickToClose(page, 'export/Export')]);
    const path = join(artifacts, 'meshes-export.glb');
    await download.saveAs(path);
    const gltf = glbJson(readFileSync(path));
    const meshNames = gltf.meshes.map((m) => m.name);
    assert.equal(meshNames.filter((n) => n === 'hull').length, 1, `${meshNames}`);
    assert.equal(meshNames.filter((n) => n === 'bolt').length, 1, `${meshNames}`);
    const bolts = gltf.nodes.filter((n) => n.extras?.shape === 'bolt').reduce((sum, n) => sum + n.extras.instances, 0);
    assert.equal(bolts, count - 1, 'every bolt is an instance of the one bolt mesh');
    // On the up-facing faces: every bolt stands above the hull's middle, turned upright.
    const bin = readFileSync(path);
    const binAt = 20 + bin.readUInt32LE(12);
    const data = bin.subarray(binAt + 8);
    const group = gltf.nodes.find((n) => n.extras?.shape === 'bolt');
    const attributes = group.extensions.EXT_mesh_gpu_instancing.attributes;
    const read = (accessor, i, size) => {
      const view = gltf.bufferViews[gltf.accessors[accessor].bufferView];
      return [...Array(size).keys()].map((k) => data.readFloatLE((view.byteOffset ?? 0) + 4 * (size * i + k)));
    };
    for (let i = 0; i < bolts; i++) {
      const [, y] = read(attributes.TRANSLATION, i, 3);
      assert.ok(y > 0, `bolt ${i} is on top: y = ${y}`);
    }
  } finally {
    await browser.close();
  }
});
