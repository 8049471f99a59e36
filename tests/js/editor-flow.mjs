// Shared steps of the editor's browser tests: where things are on the egui
// canvas (egui draws everything, so a person's clicks are coordinates) and
// how to read what the app says (its status line is mirrored into the
// page's aria-live region #status).
import assert from 'node:assert/strict';
import { mkdtempSync, readFileSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { test } from 'node:test';
import { pathToFileURL } from 'node:url';
import { PNG } from 'pngjs';
import { chromium } from 'playwright-core';

/** The served app (`cargo xtask test` sets it); without it the browser tests are skipped. */
export const APP_URL = process.env.GREEBLE_URL;

/** Chromium flags per graphics backend, both on SwiftShader. WebGPU needs
 * ANGLE on SwiftShader too (--use-angle=swiftshader): without it the canvas
 * is never composited and every frame reads back empty. */
const BASE_FLAGS = ['--headless', '--no-sandbox', '--disable-background-networking', '--disable-component-update',
  '--disable-sync', '--no-first-run', '--disable-quic'];
export const BACKENDS = {
  webgl2: BASE_FLAGS,
  webgpu: [...BASE_FLAGS, '--enable-unsafe-webgpu', '--enable-features=Vulkan', '--use-vulkan=swiftshader', '--use-webgpu-adapter=swiftshader', '--use-angle=swiftshader'],
};

/** Debian's Chromium, headless, with a fresh profile. */
export function launch(backend = 'webgl2') {
  return chromium.launch({ executablePath: '/usr/bin/chromium', args: BACKENDS[backend] });
}

/** Presses the primary button at `from`, moves to `to` in steps, releases. */
export async function drag(page, from, to, steps = 12) {
  await page.mouse.move(...from);
  await page.waitForTimeout(200);
  await page.mouse.down();
  await page.mouse.move(to[0], to[1], { steps });
  await page.waitForTimeout(200);
  await page.mouse.up();
}

/** Where the app drew its named parts last frame (`#layout`): name -> [x, y, w, h].
 * `timeout` bounds the wait for the page to answer (a frame of 100k cubes
 * on SwiftShader can take longer than Playwright's default 30 s). */
export async function layout(page, timeout = 30_000) {
  return JSON.parse((await page.textContent('#layout', { timeout })) || '{}');
}

/** The rect of a named part of the UI ({x, y, width, height}), once it is drawn. */
export async function rectOf(page, name, timeout = 15_000) {
  const end = Date.now() + timeout;
  while (Date.now() < end) {
    const r = (await layout(page, Math.max(end - Date.now(), 30_000)))[name];
    if (r) return { x: r[0], y: r[1], width: r[2], height: r[3] };
    await page.waitForTimeout(100);
  }
  throw new Error(`${name} is never drawn; drawn: ${Object.keys(await layout(page)).join(', ')}`);
}

/** The middle of a named part of the UI, once it has stopped moving: a
 * click can re-lay out a panel (selecting a node shows its properties above
 * the library) and a new window sizes itself over a frame or two, so a rect
 * read at once may be where the part was, not where it is. */
export async function centreOf(page, name) {
  if (/^(node|pin-in|pin-out)\//.test(name)) await bringIntoView(page, name);
  let r = await rectOf(page, name);
  for (let i = 0; i < 20; i++) {
    await page.waitForTimeout(100);
    const next = await rectOf(page, name);
    const same = next.x === r.x && next.y === r.y && next.width === r.width && next.height === r.height;
    r = next;
    if (same) break;
  }
  return [r.x + r.width / 2, r.y + r.height / 2];
}

/** Pans the node editor, as a person would, until a node (or a pin) is
 * inside it: the editor opens graphs at a readable zoom, so a graph wider
 * than its pane is partly out of view. Drags an empty spot of the canvas. */
export async function bringIntoView(page, name) {
  for (let attempt = 0; attempt < 4; attempt++) {
    const [r, graph] = [await rectOf(page, name), await rectOf(page, 'graph')];
    const margin = 24;
    const inside = r.x >= graph.x + margin && r.y >= graph.y + margin &&
      r.x + r.width <= graph.x + graph.width - margin && r.y + r.height <= graph.y + graph.height - margin;
    if (inside) return;
    const drawn = await layout(page);
    const covers = Object.entries(drawn)
      .filter(([n]) => /^(node|comment|frame)\//.test(n) || n === 'graph/minimap')
      .map(([, q]) => q);
    const free = (x, y) => x > graph.x + 10 && x < graph.x + graph.width - 10 && y > graph.y + 10 &&
      y < graph.y + graph.height - 10 && !covers.some(([qx, qy, w, h]) => x > qx - 12 && x < qx + w + 12 && y > qy - 12 && y < qy + h + 12);
    // Move the part's centre to the pane's, as far as one drag from a free spot allows.
    const [dx, dy] = [graph.x + graph.width / 2 - (r.x + r.width / 2), graph.y + graph.height / 2 - (r.y + r.height / 2)];
    let from = null;
    for (let y = graph.y + 20; y < graph.y + graph.height - 20 && !from; y += 16) {
      for (let x = graph.x + 20; x < graph.x + graph.width - 20 && !from; x += 16) {
        if (free(x, y) && free(x + dx, y + dy)) from = [x, y];
      }
    }
    if (!from) {
      // No free spot allows the whole move: go half way and look again.
      for (let y = graph.y + 20; y < graph.y + graph.height - 20 && !from; y += 16) {
        for (let x = graph.x + 20; x < graph.x + graph.width - 20 && !from; x += 16) {
          if (free(x, y) && free(x + dx / 2, y + dy / 2)) from = [x, y];
        }
      }
      if (!from) throw new Error(`no free spot in the node editor to pan ${name} into view`);
      await drag(page, from, [from[0] + dx / 2, from[1] + dy / 2], 10);
    } else {
      await drag(page, from, [from[0] + dx, from[1] + dy], 10);
    }
    await page.waitForTimeout(300);
  }
}

/** Clicks a named part of the UI, as a person would. */
export async function clickOn(page, name, options = {}) {
  const [x, y] = await centreOf(page, name);
  await page.mouse.click(x, y, options);
  await page.waitForTimeout(300);
}

/** Opens the add menu with `key` over the node editor, as a person does once
 * they see it open: waits for its search field, types `query`, waits until
 * the first entry (the one Enter takes) matches `first`, then presses Enter.
 * `whenOpen` runs once the menu shows (a screenshot); `at` is where the
 * pointer is (by default low in the middle of the node editor). */
export async function addFromMenu(page, key, query, first, whenOpen = async () => {}, at = null) {
  const graph = await rectOf(page, 'graph');
  const [x, y] = at ?? [graph.x + graph.width / 2, graph.y + graph.height - 60];
  await page.mouse.move(x, y);
  await page.keyboard.press(key);
  try {
    await rectOf(page, 'add-menu/search', 10_000);
  } catch (e) {
    const focused = await page.evaluate(() => `${document.activeElement?.tagName}#${document.activeElement?.id}`);
    throw new Error(`${key} over the node editor opened no add menu (the page's focus is on ${focused}): ${e.message}`);
  }
  await whenOpen();
  await page.keyboard.type(query);
  const end = Date.now() + 15_000;
  let entries = [];
  while (Date.now() < end) {
    entries = Object.keys(await layout(page)).filter((n) => n.startsWith('add-menu/0/'));
    if (entries.some((n) => first.test(n.slice('add-menu/0/'.length)))) break;
    await page.waitForTimeout(100);
  }
  if (!entries.some((n) => first.test(n.slice('add-menu/0/'.length)))) {
    throw new Error(`typing "${query}" never put ${first} first: ${entries}`);
  }
  await page.keyboard.press('Enter');
}

/** Clicks a button of a dialog that closes it (Export, OK), again if the
 * dialog is still there a few seconds later, as a person would when a click
 * did not take (a slow frame can swallow it); fails if it never closes. */
export async function clickToClose(page, name, tries = 3) {
  for (let attempt = 0; attempt < tries; attempt++) {
    await clickOn(page, name);
    const end = Date.now() + 4_000;
    while (Date.now() < end) {
      if (!(name in (await layout(page)))) return;
      await page.waitForTimeout(100);
    }
  }
  throw new Error(`clicking ${name} ${tries} times never closed its dialog`);
}

/** A test with its own Chromium (WebGL2) and a 1280x720 page of the app,
 * opened and evaluated; `contextOptions` go to the browser context (a colour
 * scheme, downloads). The browser closes whatever happens. */
export function pageTest(name, contextOptions, body) {
  test(name, { skip: !APP_URL && 'GREEBLE_URL not set' }, async () => {
    const browser = await launch();
    try {
      const context = await browser.newContext({ viewport: { width: 1280, height: 720 }, ...contextOptions });
      const page = await context.newPage();
      await page.goto(APP_URL);
      await page.waitForSelector('#loading', { state: 'detached', timeout: 120_000 });
      await waitForStatus(page, /instances/);
      await body(page);
    } finally {
      await browser.close();
    }
  });
}

/** The sum of `value(r, g, b)` over a region of a screenshot (a PNG's bytes):
 * with a 0/1 value, how many pixels are of a kind. */
export function regionSum(png, { x, y, width, height }, value) {
  const image = PNG.sync.read(png);
  let sum = 0;
  for (let j = y; j < y + height; j++) {
    for (let i = x; i < x + width; i++) {
      const k = (j * image.width + i) * 4;
      sum += value(image.data[k], image.data[k + 1], image.data[k + 2]);
    }
  }
  return sum;
}

/** The rects of named parts once the drawing has settled: the page's layout
 * is a frame or two behind what was done (each frame draws what the last one
 * changed, and mirrors the frame before it), and a slow renderer may fold
 * several inputs into one frame, so the pointer is nudged (at `spot`, away
 * from what is read) until two reads in a row agree. */
export async function settledRects(page, names, spot) {
  let last = null;
  for (let round = 0; round < 20; round++) {
    await page.mouse.move(spot[0] + (round % 2) * 6, spot[1]);
    await page.waitForTimeout(300);
    const now = await Promise.all(names.map((name) => rectOf(page, name)));
    if (round >= 2 && JSON.stringify(now) === JSON.stringify(last)) return now;
    last = now;
  }
  return last;
}

/** The share of pixels that differ between two screenshots in a region. */
export function changedShare(a, b, { x, y, width, height }) {
  const [pa, pb] = [PNG.sync.read(a), PNG.sync.read(b)];
  let changed = 0;
  for (let j = y; j < y + height; j++) {
    for (let i = x; i < x + width; i++) {
      const k = (j * pa.width + i) * 4;
      if (Math.abs(pa.data[k] - pb.data[k]) + Math.abs(pa.data[k + 1] - pb.data[k + 1]) + Math.abs(pa.data[k + 2] - pb.data[k + 2]) > 60) changed++;
    }
  }
  return changed / (width * height);
}

/** The 3D viewport's region of the page. */
export async function viewportRect(page) {
  const r = await rectOf(page, 'viewport');
  return { x: Math.round(r.x), y: Math.round(r.y), width: Math.floor(r.width), height: Math.floor(r.height) };
}

/** The app's own timings (`#timings`, JSON; `{}` before its first frame).
 * A page busy with a long frame answers only after it, hence `timeout`. */
export async function appTimings(page, timeout = 30_000) {
  return JSON.parse((await page.textContent('#timings', { timeout })) || '{}');
}

/** Polls the app's timings every `every` ms until `ready` holds; returns
 * them, or throws naming `what` after `timeout` ms. */
export async function waitForTimings(page, ready, { timeout = 60_000, every = 250, what = 'the page' } = {}) {
  for (const end = Date.now() + timeout; Date.now() < end; await page.waitForTimeout(every)) {
    const timings = await appTimings(page, timeout);
    if (ready(timings)) return timings;
  }
  throw new Error(`timed out waiting for ${what}`);
}

export async function status(page) {
  return (await page.textContent('#status')) ?? '';
}

/** Waits until the status line matches `pattern` and no evaluation is
 * running (the instance count is the current document's); returns it. */
export async function waitForStatus(page, pattern, timeout = 60_000) {
  const end = Date.now() + timeout;
  let text = '';
  while (Date.now() < end) {
    text = await status(page);
    if (pattern.test(text) && !text.split(' | ').includes('evaluating')) return text;
    await page.waitForTimeout(200);
  }
  throw new Error(`status never matched ${pattern}: "${text}"`);
}

/** Opens a menu of the menu bar and clicks one of its entries ("File", "Save"). */
export async function menu(page, which, entry) {
  await clickOn(page, `menu/${which}`);
  await clickOn(page, `menu/${which}/${entry}`);
  await page.waitForTimeout(200);
}

/** The served app's module (WebAssembly), loaded into Node from its bytes:
 * what the browser's evaluation worker runs (its `evaluate_json` and
 * `variations_json`; the editor itself starts only when `start` is called). */
export async function servedWorker() {
  const dir = mkdtempSync(join(tmpdir(), 'greeble-worker-'));
  for (const name of ['greeble_editor.js', 'greeble_editor_bg.wasm']) {
    const response = await fetch(new URL(name, APP_URL));
    assert.ok(response.ok, `the app serves ${name}`);
    writeFileSync(join(dir, name), Buffer.from(await response.arrayBuffer()));
  }
  const module = await import(pathToFileURL(join(dir, 'greeble_editor.js')).href);
  await module.default({ module_or_path: readFileSync(join(dir, 'greeble_editor_bg.wasm')) });
  return module;
}

/** A worker message's JSON header, and where the lists after it begin. */
export function readWorkerHeader(bytes) {
  const view = new DataView(bytes.buffer, bytes.byteOffset, bytes.byteLength);
  const length = view.getUint32(0, true);
  return { header: JSON.parse(new TextDecoder().decode(bytes.subarray(4, 4 + length))), listsAt: 4 + length };
}

/** A worker message (crates/greeble-worker `encode`) read: its JSON header
 * and, per shape slot, its world matrices (16 floats each, column-major). */
export function readWorkerMessage(bytes) {
  const { header, listsAt } = readWorkerHeader(bytes);
  let at = listsAt;
  const matrices = [];
  // Per shape: matrices (64 bytes), infos (12 bytes), sequence numbers (4 bytes).
  for (const count of header.evaluated?.counts ?? []) {
    matrices.push(new Float32Array(bytes.slice(at, at + count * 64).buffer));
    at += count * (64 + 12 + 4);
  }
  assert.equal(at, bytes.length, 'the message is read to its end');
  return { header, matrices };
}

/** The JSON chunk of a GLB (a file's bytes, as a Buffer). */
export function glbJson(bytes) {
  const length = bytes.readUInt32LE(12);
  return JSON.parse(bytes.subarray(20, 20 + length).toString('utf8'));
}
