// The editor's everyday flow in a real browser (headless Chromium, WebGL2 on
// SwiftShader), as a new user meets it: the add menu from the keyboard,
// errors that say what the viewport shows, the selection's highlight,
// opening over unsaved work, the title naming saves, and the export dialog.
// GREEBLE_URL is the served app (`cargo xtask test`). Screenshots go to
// tests/artifacts/everyday-*.png.
import assert from 'node:assert/strict';
import { mkdirSync, readFileSync } from 'node:fs';
import { join, resolve } from 'node:path';
import { addFromMenu, changedShare, clickOn, clickToClose, glbJson, layout, menu, pageTest, rectOf, status, viewportRect, waitForStatus } from './editor-flow.mjs';

const artifacts = resolve(import.meta.dirname, '../artifacts');
mkdirSync(artifacts, { recursive: true });

/** A test with its own page of the app, which may download files. */
function browserTest(name, body) {
  pageTest(name, { acceptDownloads: true }, body);
}

async function shot(page, name) {
  await page.waitForTimeout(600);
  return page.screenshot({ path: join(artifacts, `everyday-${name}.png`) });
}

/** Replaces the text of a field (a property, the title) by typing, as a person does. */
async function typeInto(page, name, text) {
  await clickOn(page, name);
  await page.keyboard.press('Control+a');
  await page.keyboard.type(text);
  await page.waitForTimeout(300);
}

/** A click on an empty part of the node editor: text fields lose the keyboard. */
async function clickEmptyGraph(page) {
  const graph = await rectOf(page, 'graph');
  await page.mouse.click(graph.x + 20, graph.y + graph.height - 20);
  await page.waitForTimeout(300);
}

function errorCount(text) {
  return Number(/(\d+) errors/.exec(text)?.[1]);
}

browserTest('Shift+A and Tab open the add menu, whose search finds selections', async (page) => {
  await menu(page, 'Examples', 'paper-fig3');
  await waitForStatus(page, /^13 instances/);
  await clickOn(page, 'node/cube-segment');
  // "scatter" is a selection, not a node kind: the search offers a detail scattered on its parent.
  await addFromMenu(page, 'Shift+A', 'scatter', /scatter/i, () => shot(page, '01-shift-a'));
  const added = await waitForStatus(page, /add /);
  const count = Number(/^(\d+) instances/.exec(added)?.[1]);
  assert.ok(count > 13, `the scattered details are drawn: ${added}`);
  // Tab opens it too.
  await addFromMenu(page, 'Tab', 'sphere', /^Sphere$/, () => shot(page, '02-tab'));
  const second = await waitForStatus(page, /add sphere/);
  assert.ok(Number(/^(\d+) instances/.exec(second)?.[1]) > count, `Tab's menu added a sphere: ${second}`);
});

browserTest('errors are counted and the viewport says it shows an older result, naming the node', async (page) => {
  await menu(page, 'Examples', 'paper-fig3');
  await waitForStatus(page, /^13 instances/);
  await clickOn(page, 'node/cube-segment');
  const before = await shot(page, '03-before-error');
  assert.equal(errorCount(await status(page)), 0);

  // An unknown name: the evaluation fails, the last good picture stays, and says so.
  await typeInto(page, 'field/h', 'heigth');
  const unknown = await waitForStatus(page, /Showing the last good result/);
  assert.match(unknown, /Showing the last good result: cubeSegment: .*heigth/);
  assert.equal(errorCount(unknown), 1);
  const notice = await rectOf(page, 'stale-notice');
  const viewport = await viewportRect(page);
  assert.ok(notice.y > viewport.y && notice.y + notice.height <= viewport.y + viewport.height, 'over the viewport');
  const stale = await shot(page, '04-stale-notice');
  const region = { x: Math.round(notice.x), y: Math.round(notice.y), width: Math.floor(notice.width), height: Math.floor(notice.height) };
  assert.ok(changedShare(before, stale, region) > 0.05, 'the notice is drawn over the picture');

  // A syntax error: counted too, and the notice says the edit is not applied.
  // First a valid value (applied, so the unknown name's error goes), then
  // the rest typed after it: typed at once, whether the valid prefix was
  // applied on the way depended on how many frames ran while typing.
  await typeInto(page, 'field/h', '0.2');
  await waitForStatus(page, /^13 instances.*\b0 errors/);
  await page.keyboard.press('End');
  await page.keyboard.type(' *');
  const syntax = await waitForStatus(page, /Showing the value before the edit/);
  assert.match(syntax, /cubeSegment: h \(-1 to 1\): cannot read the expression `0.2 \*`/);
  assert.equal(errorCount(syntax), 1, 'the syntax error counts, the earlier message is gone');
  await shot(page, '05-syntax-error');

  // Fixed: no errors, no notice.
  await typeInto(page, 'field/h', 'height');
  const fixed = await waitForStatus(page, /^13 instances/);
  assert.equal(errorCount(fixed), 0);
  assert.doesNotMatch(fixed, /Showing/);
  assert.equal((await layout(page))['stale-notice'], undefined, 'the notice is gone');
});

browserTest('the selected node glows without losing its colour', async (page) => {
  await menu(page, 'Examples', 'paper-fig3');
  await waitForStatus(page, /^13 instances/);
  await clickEmptyGraph(page);
  const viewport = await viewportRect(page);
  const plain = await shot(page, '06-nothing-selected');
  await clickOn(page, 'node/trunk');
  const selected = await shot(page, '07-trunk-selected');
  const share = changedShare(plain, selected, viewport);
  assert.ok(share > 0.002, `the selection shows in the viewport (${share})`);
});

browserTest('opening over unsaved changes asks; the title names the saved file; Ctrl+S saves', async (page) => {
  await menu(page, 'Examples', 'paper-fig3');
  await waitForStatus(page, /^13 instances/);
  await typeInto(page, 'title', 'Bolt tower');
  await page.keyboard.press('Enter');
  await clickEmptyGraph(page);

  // Unsaved: opening another example asks first, and Cancel keeps the work.
  await menu(page, 'Examples', 'railing');
  await rectOf(page, 'open-dialog/Open');
  await shot(page, '08-open-dialog');
  await clickOn(page, 'open-dialog/Cancel');
  assert.match(await waitForStatus(page, /nothing opened/), /^13 instances/);

  // Ctrl+S saves under the title.
  const [download] = await Promise.all([page.waitForEvent('download'), page.keyboard.press('Control+s')]);
  assert.equal(download.suggestedFilename(), 'bolt-tower.json');
  const saved = join(artifacts, 'everyday-saved.json');
  await download.saveAs(saved);
  assert.equal(JSON.parse(readFileSync(saved, 'utf8')).name, 'Bolt tower');

  // Saved: the next open does not ask, and Ctrl+Z goes back.
  await menu(page, 'Examples', 'railing');
  const railing = await waitForStatus(page, /opened railing/);
  assert.doesNotMatch(railing, /^13 instances/);
  assert.equal((await layout(page))['open-dialog/Open'], undefined, 'no question');
  await clickEmptyGraph(page);
  await page.keyboard.press('Control+z');
  await waitForStatus(page, /^13 instances/);

  // Changed again: the question's Open replaces it, and says how to go back.
  await typeInto(page, 'title', 'Bolt tower 2');
  await page.keyboard.press('Enter');
  await clickEmptyGraph(page);
  await menu(page, 'Examples', 'railing');
  await clickOn(page, 'open-dialog/Open');
  assert.match(await waitForStatus(page, /opened railing/), /Ctrl\+Z goes back/);
});

browserTest('the export dialog offers the layouts and names nodes as the artist does', async (page) => {
  await menu(page, 'Examples', 'paper-fig3');
  await waitForStatus(page, /^13 instances/);
  await menu(page, 'File', 'Export');
  await rectOf(page, 'export/Export');
  await shot(page, '09-export-dialog');
  await clickOn(page, 'export/layout/nodes');
  const [download] = await Promise.all([page.waitForEvent('download'), clickToClose(page, 'export/Export')]);
  assert.equal(download.suggestedFilename(), 'paper-fig-3.glb');
  const path = join(artifacts, 'everyday-export.glb');
  await download.saveAs(path);
  const gltf = glbJson(readFileSync(path));
  assert.ok(!(gltf.extensionsUsed ?? []).includes('EXT_mesh_gpu_instancing'), 'one node per placement');
  const names = gltf.nodes.map((n) => n.name ?? '');
  assert.equal(names.filter((n) => n.startsWith('cubeSegment')).length, 12, `named by the artist: ${names.slice(0, 20)}`);
  assert.equal(names.filter((n) => n.startsWith('Cylinder')).length, 1);
  const traced = gltf.nodes.filter((n) => n.extras?.greeble_node === 'cube-segment');
  assert.equal(traced.length, 12, 'the extras trace each placement to its node by id');
  assert.ok(traced.every((n) => n.name.startsWith('cubeSegment #')), `${traced.map((n) => n.name)}`);
});
