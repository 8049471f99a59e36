// The node editor as a new artist meets it, in a real browser (headless
// Chromium, WebGL2 on SwiftShader): the theme follows the system's light or
// dark preference (and its changes), the shortcuts overlay opens and closes
// from the keyboard, Ctrl+J frames the selection (dragging the frame moves
// its nodes, not the canvas), a wire dragged onto
// empty space adds the node asked for, wired, and a selected detail draws
// its points and normals in the viewport. GREEBLE_URL is the served app
// (`cargo xtask test`). Screenshots go to tests/artifacts/node-editor-*.png.
import assert from 'node:assert/strict';
import { mkdirSync } from 'node:fs';
import { join, resolve } from 'node:path';
import { clickOn, drag, layout, pageTest, rectOf, regionSum, settledRects, status, viewportRect, waitForStatus } from './editor-flow.mjs';

const artifacts = resolve(import.meta.dirname, '../artifacts');
mkdirSync(artifacts, { recursive: true });

/** A test with its own page of the app, the system preferring `colorScheme`. */
function browserTest(name, colorScheme, body) {
  pageTest(name, { colorScheme }, body);
}

async function shot(page, name) {
  await page.waitForTimeout(600);
  return page.screenshot({ path: join(artifacts, `node-editor-${name}.png`) });
}

/** The mean brightness (0-255) of a region of a screenshot. */
function brightness(png, rect) {
  return regionSum(png, rect, (r, g, b) => (r + g + b) / 3) / (rect.width * rect.height);
}

/** The bottom-left corner of the node editor, where no node is drawn. */
async function emptyGraphCorner(page) {
  const graph = await rectOf(page, 'graph');
  return { x: Math.round(graph.x) + 6, y: Math.round(graph.y + graph.height) - 36, width: 30, height: 30 };
}

browserTest('the theme follows the system preference, and its change', 'dark', async (page) => {
  const corner = await emptyGraphCorner(page);
  const dark = brightness(await shot(page, 'dark'), corner);
  assert.ok(dark < 90, `a dark system gives a dark editor: brightness ${dark}`);
  await page.emulateMedia({ colorScheme: 'light' });
  let light = dark;
  for (let i = 0; i < 40 && light < 160; i++) {
    await page.waitForTimeout(250);
    light = brightness(await page.screenshot(), corner);
  }
  await shot(page, 'light');
  assert.ok(light >= 160, `switching the system to light turns the editor light: brightness ${light}`);
});

browserTest('? opens the shortcuts overlay and Escape closes it', 'light', async (page) => {
  const viewport = await rectOf(page, 'viewport');
  await page.mouse.move(viewport.x + viewport.width / 2, viewport.y + viewport.height / 2);
  await page.keyboard.press('?');
  const overlay = await rectOf(page, 'shortcuts', 10_000);
  assert.ok(overlay.width > 300 && overlay.height > 300, `a readable overlay: ${JSON.stringify(overlay)}`);
  await shot(page, 'shortcuts');
  await page.keyboard.press('Escape');
  const end = Date.now() + 10_000;
  while ('shortcuts' in (await layout(page)) && Date.now() < end) await page.waitForTimeout(100);
  assert.ok(!('shortcuts' in (await layout(page))), 'Escape closed it');
});

browserTest('a wire dropped on empty space adds the node typed, wired to it', 'dark', async (page) => {
  const before = Number(/(\d+) instances/.exec(await status(page))[1]);
  // The tower opens readable, from its entry: the core's output pin is on screen.
  const pin = await rectOf(page, 'pin-out/core');
  const graph = await rectOf(page, 'graph');
  // Nodes, and the minimap over the canvas's corner.
  const nodes = Object.entries(await layout(page))
    .filter(([n]) => n.startsWith('node/') || n === 'graph/minimap')
    .map(([, r]) => r);
  // An empty spot of the node editor, as near the pin as there is.
  let spot = null;
  let best = Infinity;
  for (let y = graph.y + 40; y < graph.y + graph.height - 40; y += 20) {
    for (let x = graph.x + 40; x < graph.x + graph.width - 40; x += 20) {
      const covered = nodes.some(([nx, ny, w, h]) => x > nx - 30 && x < nx + w + 30 && y > ny - 30 && y < ny + h + 30);
      const d = Math.hypot(x - pin.x, y - pin.y);
      if (!covered && d < best && d > 80) [spot, best] = [[x, y], d];
    }
  }
  assert.ok(spot, 'an empty spot in the node editor');
  await drag(page, [pin.x + pin.width / 2, pin.y + pin.height / 2], spot, 20);
  await rectOf(page, 'add-menu/search', 10_000);
  await shot(page, 'dropped-wire-menu');
  await page.keyboard.type('sphere');
  await page.waitForTimeout(500);
  await page.keyboard.press('Enter');
  // A sphere on the core's top face: one more instance.
  const text = await waitForStatus(page, new RegExp(`\\b${before + 1} instances`));
  await shot(page, 'dropped-wire-added');
  assert.match(text, /instances/);
});

/** How many pixels of a region are the markers' magenta (255, 60, 230). */
function markerPixels(png, rect) {
  return regionSum(png, rect, (r, g, b) => (r > 200 && g < 120 && b > 180 ? 1 : 0));
}

browserTest('selecting a detail draws where it stands in the viewport: points and normals', 'dark', async (page) => {
  const viewport = await viewportRect(page);
  const before = markerPixels(await shot(page, 'markers-none'), viewport);
  // Home fits the whole graph in the node editor; then the posts' node is on screen.
  const graph = await rectOf(page, 'graph');
  await page.mouse.move(graph.x + graph.width / 2, graph.y + 20);
  await page.keyboard.press('Home');
  await page.waitForTimeout(800);
  await clickOn(page, 'node/posts');
  let after = before;
  for (let i = 0; i < 40 && after < before + 300; i++) {
    await page.waitForTimeout(250);
    after = markerPixels(await page.screenshot(), viewport);
  }
  await shot(page, 'markers-posts');
  assert.ok(after >= before + 300, `the 36 posts' markers are drawn: ${before} -> ${after} marker pixels`);
  // Clicking empty canvas clears the selection, and the markers go.
  const corner = await emptyGraphCorner(page);
  await page.mouse.click(corner.x + 10, corner.y + 10);
  let cleared = after;
  for (let i = 0; i < 40 && cleared > before + 50; i++) {
    await page.waitForTimeout(250);
    cleared = markerPixels(await page.screenshot(), viewport);
  }
  assert.ok(cleared <= before + 50, `no selection, no markers: ${cleared} marker pixels`);
});

browserTest('Ctrl+J frames the selected nodes and dragging the frame moves them', 'dark', async (page) => {
  // The tower opens from its entry: the root and the core are in view.
  await clickOn(page, 'node/core');
  await page.keyboard.down('Shift');
  await clickOn(page, 'node/root');
  await page.keyboard.up('Shift');
  const graph = await rectOf(page, 'graph');
  await page.mouse.move(graph.x + 30, graph.y + graph.height - 40);
  await page.keyboard.press('Control+j');
  await rectOf(page, 'frame/frame-1', 10_000);
  // Where the title is once drawn (an area's first frame is laid out, not placed).
  const spot = [graph.x + 30, graph.y + graph.height - 40];
  const [title, core, deck, root] = await settledRects(page, ['frame/frame-1', 'node/core', 'node/deck', 'node/root'], spot);
  await shot(page, 'framed');
  // The title sits above the framed nodes, at the left of the leftmost.
  assert.ok(title.y < Math.min(core.y, root.y) && title.x <= root.x + 10, `the frame's title: ${JSON.stringify(title)}`);
  assert.match(await status(page), /1 undo steps/, 'framing is one undo step');
  // A quick drag: the browser sends the press and several moves in one frame.
  const from = [title.x + title.width / 2, title.y + title.height / 2];
  await drag(page, from, [from[0] + 40, from[1] + 80], 16);
  const [movedCore, movedDeck, movedRoot] = await settledRects(page, ['node/core', 'node/deck', 'node/root'], spot);
  await shot(page, 'frame-dragged');
  const by = (a, b) => `${JSON.stringify(a)} -> ${JSON.stringify(b)}`;
  assert.ok(Math.abs(movedCore.x - core.x - 40) < 2 && Math.abs(movedCore.y - core.y - 80) < 2, `the framed core moved with the pointer: ${by(core, movedCore)}`);
  assert.ok(Math.abs(movedRoot.x - root.x - 40) < 2 && Math.abs(movedRoot.y - root.y - 80) < 2, `the framed root too: ${by(root, movedRoot)}`);
  assert.ok(Math.abs(movedDeck.x - deck.x) < 1 && Math.abs(movedDeck.y - deck.y) < 1, `the deck, outside it, stayed (the canvas did not pan): ${by(deck, movedDeck)}`);
  assert.match(await status(page), /2 undo steps/, 'framing and the move, one step each');
});
