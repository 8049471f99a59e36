// Shared steps of the editor's browser tests: where things are on the egui
// canvas (egui draws everything, so a person's clicks are coordinates) and
// how to read what the app says (its status line is mirrored into the
// page's aria-live region #status).
import { PNG } from 'pngjs';
import { chromium } from 'playwright-core';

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

/** Where the app drew its named parts last frame (`#layout`): name -> [x, y, w, h]. */
export async function layout(page) {
  return JSON.parse((await page.textContent('#layout')) || '{}');
}

/** The rect of a named part of the UI ({x, y, width, height}), once it is drawn. */
export async function rectOf(page, name, timeout = 15_000) {
  const end = Date.now() + timeout;
  while (Date.now() < end) {
    const r = (await layout(page))[name];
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

/** Clicks a named part of the UI, as a person would. */
export async function clickOn(page, name, options = {}) {
  const [x, y] = await centreOf(page, name);
  await page.mouse.click(x, y, options);
  await page.waitForTimeout(300);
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
