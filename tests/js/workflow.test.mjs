// The editor's workflow in a real browser (headless Chromium, WebGL2 on
// SwiftShader): grouping into a subgraph, undo/redo across a drag, copy and
// paste between pages, share links, autosave across a reload, and a
// corrupted link. GREEBLE_URL is the served app (`cargo xtask test`).
// Screenshots go to tests/artifacts/workflow-*.png.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { mkdirSync, readFileSync } from 'node:fs';
import { join, resolve } from 'node:path';
import { centreOf, changedShare, clickOn, drag, launch, layout, menu, rectOf, status, viewportRect, waitForStatus } from './editor-flow.mjs';

const url = process.env.GREEBLE_URL;
const artifacts = resolve(import.meta.dirname, '../artifacts');
mkdirSync(artifacts, { recursive: true });
const PAGE_SIZE = { width: 1280, height: 720 };

/** A test with its own Chromium (WebGL2) and a 1280x720 context that may
 * download files and use the clipboard; the browser closes whatever happens. */
function browserTest(name, body) {
  test(name, { skip: !url && 'GREEBLE_URL not set' }, async () => {
    const browser = await launch();
    try {
      const context = await browser.newContext({ viewport: PAGE_SIZE, acceptDownloads: true });
      await context.grantPermissions(['clipboard-read', 'clipboard-write'], { origin: new URL(url).origin });
      await body({ browser, context });
    } finally {
      await browser.close();
    }
  });
}

async function newPage(context) {
  const page = await context.newPage();
  await page.goto(url);
  await page.waitForSelector('#loading', { state: 'detached', timeout: 120_000 });
  await waitForStatus(page, /instances/);
  return page;
}

async function shot(page, name) {
  await page.waitForTimeout(600);
  return page.screenshot({ path: join(artifacts, `workflow-${name}.png`) });
}

async function openFig3(page) {
  await menu(page, 'Examples', 'paper-fig3');
  await waitForStatus(page, /^13 instances/);
}

/** paper-fig3 with a sphere added below the cube loop (25 instances). */
async function fig3WithSphere(page) {
  await openFig3(page);
  await clickOn(page, 'node/cube-segment');
  await addFromMenu(page, 'sphere');
  await waitForStatus(page, /^25 instances/);
}

/** Adds a node from the add menu below the selected one. */
async function addFromMenu(page, search) {
  await page.mouse.move(200, 500);
  await page.keyboard.press('Space');
  await page.waitForTimeout(400);
  await page.keyboard.type(search);
  await page.keyboard.press('Enter');
}

function undoSteps(text) {
  return Number(/(\d+) undo steps/.exec(text)?.[1]);
}

browserTest('group into a subgraph, instance it twice, undo and redo a drag', async ({ context }) => {
  const page = await newPage(context);
  await openFig3(page);

  // Select the cube loop and group it (Ctrl+G, then Enter in the dialog).
  await clickOn(page, 'node/cube-segment');
  await page.keyboard.press('Control+g');
  await page.waitForTimeout(500);
  await shot(page, '01-group-dialog');
  await page.keyboard.press('Enter');
  const grouped = await waitForStatus(page, /grouped into/);
  assert.match(grouped, /^13 instances/, 'grouping keeps the placements');

  // Two instances of the new subgraph below the cylinder: four cubes each (height 0).
  await clickOn(page, 'node/trunk');
  await addFromMenu(page, 'subgraph');
  await waitForStatus(page, /^17 instances/);
  await clickOn(page, 'node/trunk');
  await addFromMenu(page, 'subgraph');
  await waitForStatus(page, /^21 instances/);
  await shot(page, '02-two-instances');

  // A sphere below the cube loop's instance is placed nowhere (the group has no output), so
  // undo back to fig3 and add the sphere on the cubes for the drag.
  for (let i = 0; i < 3; i++) await page.keyboard.press('Control+z');
  await waitForStatus(page, /^13 instances/);
  await fig3WithSphere(page);
  const VIEWPORT = await viewportRect(page);
  const before = await shot(page, '03-before-drag');
  const stepsBefore = undoSteps(await status(page));

  const scale = await centreOf(page, 'field/scale/u');
  await drag(page, scale, [scale[0] + 100, scale[1]], 10);
  // Off the viewport, where hovering would show a tooltip naming the node under the pointer.
  await page.mouse.move(200, 500);
  const dragged = await shot(page, '04-dragged');
  assert.ok(changedShare(before, dragged, VIEWPORT) > 0.002, 'the drag changes the picture');
  assert.equal(undoSteps(await status(page)), stepsBefore + 1, 'ten drag frames are one undo step');

  await page.keyboard.press('Control+z');
  await waitForStatus(page, /undid edit/);
  const undone = await shot(page, '05-undone');
  assert.ok(changedShare(before, undone, VIEWPORT) < 0.0005, 'one undo puts the whole drag back');
  await page.keyboard.press('Control+Shift+z');
  await waitForStatus(page, /redid edit/);
  const redone = await shot(page, '06-redone');
  assert.ok(changedShare(dragged, redone, VIEWPORT) < 0.0005, 'redo brings the drag back');

  // Picking: hovering the cylinder names it; clicking it selects it (and says the path to it).
  const cylinder = [VIEWPORT.x + VIEWPORT.width / 2, VIEWPORT.y + VIEWPORT.height * 0.6];
  await page.mouse.move(...cylinder);
  await waitForStatus(page, /over Cylinder/);
  await page.mouse.click(...cylinder);
  const picked = await waitForStatus(page, /picked root › Cylinder/);
  assert.match(picked, /^25 instances/);
  await shot(page, '06b-picked');
});

browserTest('copy and paste nodes between two pages, import a library; text that is not nodes is refused', async ({ context }) => {
  const a = await newPage(context);
  await openFig3(a);
  await clickOn(a, 'node/cube-segment');
  await a.keyboard.press('Control+c');
  await waitForStatus(a, /copied 1 node/);
  const copied = await a.evaluate(() => navigator.clipboard.readText());
  assert.equal(JSON.parse(copied).format, 'greeble-fragment', 'the clipboard holds document JSON');

  const b = await newPage(context);
  await openFig3(b);
  await b.mouse.move(200, 500);
  await b.keyboard.press('Control+v');
  await waitForStatus(b, /pasted/);
  await shot(b, '07-pasted');
  const [download] = await Promise.all([b.waitForEvent('download'), menu(b, 'File', 'Save')]);
  const saved = join(artifacts, 'workflow-pasted.json');
  await download.saveAs(saved);
  const doc = JSON.parse(readFileSync(saved, 'utf8'));
  assert.ok(doc.nodes.some((n) => n.id === 'cube-segment-2' && n.kind === 'detail'), 'the pasted node is in the document');

  // Import another file's subgraphs into the library, then place one from the add menu.
  const [chooser] = await Promise.all([b.waitForEvent('filechooser'), menu(b, 'File', 'Import')]);
  await chooser.setFiles(resolve(import.meta.dirname, '../../assets/examples/greebled-tower.json'));
  await waitForStatus(b, /imported the subgraphs of greebled-tower.json/);
  await clickOn(b, 'node/trunk');
  await shot(b, '07a-trunk-selected');
  await addFromMenu(b, 'greeble box');
  const boxes = await waitForStatus(b, /^(?!13 )\d+ instances/);
  assert.ok(Number(/^(\d+)/.exec(boxes)[1]) > 13, `boxes scattered on the cylinder: ${boxes}`);
  await shot(b, '07b-imported');

  await b.evaluate(() => navigator.clipboard.writeText('shopping list: bolts, rivets'));
  await b.keyboard.press('Control+v');
  const refused = await waitForStatus(b, /not hold Greeble nodes/);
  assert.equal(refused.split(' | ')[0], boxes.split(' | ')[0], 'the document is unchanged');
});

browserTest('share links open in a fresh browser; autosave survives a reload; a corrupted link changes nothing', async ({ browser, context }) => {
  const page = await newPage(context);
  await menu(page, 'Examples', 'scifi-panel');
  await waitForStatus(page, /^129 instances/);
  await clickOn(page, 'node/rivets');
  await page.keyboard.press('Delete');
  const edited = await waitForStatus(page, /instances.*deleted/);
  const count = /^(\d+) instances/.exec(edited)[1];

  await menu(page, 'File', 'Share');
  await waitForStatus(page, /share link copied/);
  const link = await page.evaluate(() => navigator.clipboard.readText());
  assert.match(link, /#g1\./);

  // A fresh context: no autosave, no history; the link alone carries the document.
  const fresh = await browser.newContext({ viewport: PAGE_SIZE });
  const other = await fresh.newPage();
  await other.goto(link);
  await other.waitForSelector('#loading', { state: 'detached', timeout: 120_000 });
  const opened = await waitForStatus(other, /^\d+ instances.*opened the shared document/);
  assert.match(opened, new RegExp(`^${count} instances`), 'the same instance count as where it was shared');
  assert.equal(new URL(other.url()).hash, '', 'the link is cleared from the address bar once opened');
  await shot(other, '08-shared');

  // Reload: the autosave brings the edited document back.
  await page.waitForTimeout(1500);
  await page.reload();
  await page.waitForSelector('#loading', { state: 'detached', timeout: 120_000 });
  const restored = await waitForStatus(page, /^\d+ instances.*Restored/);
  assert.match(restored, new RegExp(`^${count} instances`));
  await shot(page, '09-restored');

  // A damaged link: a message, and the work stays.
  await page.goto(link.slice(0, link.length - 40) + 'XYZ');
  const message = await waitForStatus(page, /Cannot open this link/);
  assert.match(message, new RegExp(`^${count} instances`), 'the previous work is intact');
  await shot(page, '10-corrupted');
});

browserTest('wires are dragged between pins, a bad wire is refused, a box selects several nodes', async ({ context }) => {
  const page = await newPage(context);
  await fig3WithSphere(page);
  // The graph is wider than its pane at a readable zoom: Home fits all of it, as a person does to wire far apart nodes.
  const pane = await rectOf(page, 'graph');
  await page.mouse.move(pane.x + pane.width / 2, pane.y + 30);
  await page.keyboard.press('Home');
  await page.waitForTimeout(800);

  // Drag from the cylinder's output pin to the sphere's input pin: a sphere on the cylinder too.
  const sphere = Object.keys(await layout(page)).find((k) => k.startsWith('node/sphere')).slice('node/'.length);
  await drag(page, await centreOf(page, 'pin-out/trunk'), await centreOf(page, `pin-in/${sphere}`));
  await waitForStatus(page, /^26 instances/);
  await shot(page, '11-wired');

  // From the cube loop back up into the cylinder: a cycle, refused with the reason.
  await drag(page, await centreOf(page, 'pin-out/cube-segment'), await centreOf(page, 'pin-in/trunk'));
  const refused = await waitForStatus(page, /refused/);
  assert.match(refused, /^26 instances/, 'the document is unchanged');
  assert.match(refused, /cycle/);

  // Shift+drag a box around the values node, the cube loop and the sphere, then delete them.
  const [first, last] = [await rectOf(page, 'node/segment'), await rectOf(page, `node/${sphere}`)];
  const graph = await rectOf(page, 'graph');
  const boxFrom = [first.x - 8, Math.max(graph.y + 4, Math.min(first.y, last.y) - 8)];
  const boxTo = [Math.min(graph.x + graph.width - 4, last.x + last.width + 8), Math.max(first.y + first.height, last.y + last.height) + 8];
  await page.keyboard.down('Shift');
  await drag(page, boxFrom, boxTo);
  await page.keyboard.up('Shift');
  await page.waitForTimeout(300);
  await shot(page, '12-box-selected');
  await page.mouse.move(200, 550);
  await page.keyboard.press('Delete');
  await waitForStatus(page, /^1 instances/);
  await page.keyboard.press('Control+z');
  await waitForStatus(page, /^26 instances/);
});

browserTest('a library thumbnail dragged onto the node editor adds an instance', async ({ context }) => {
  const page = await newPage(context);
  // The greebled tower opens first; its library's first thumbnail is the greeble box.
  await waitForStatus(page, /^618 instances \| 0 undo steps/);
  await page.waitForTimeout(1500);
  await shot(page, '13-library');
  const graph = await rectOf(page, 'graph');
  await drag(page, await centreOf(page, 'library/greeble-box'), [graph.x + 40, graph.y + graph.height - 60], 20);
  const added = await waitForStatus(page, /1 undo steps/);
  assert.match(added, /0 errors, 1 warnings/, 'the new instance is not wired yet, and says so');
  await shot(page, '14-dropped');
});
