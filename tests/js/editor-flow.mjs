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

export const MENU = { file: [19, 11], examples: [69, 11] };
export const FILE_ITEMS = { new: 36, open: 57, save: 78, export: 99, import: 129, share: 150 };
export const EXAMPLE_ITEMS = { 'greebled-tower': 36, 'scifi-panel': 57, railing: 78, 'paper-fig2': 99, 'paper-fig3': 120 };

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

/** The 3D viewport's region of the 1280x720 page. */
export const VIEWPORT = { x: 450, y: 32, width: 520, height: 655 };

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

export async function menu(page, which, y) {
  await page.mouse.click(...MENU[which]);
  await page.waitForTimeout(400);
  await page.mouse.click(which === 'file' ? 40 : 78, y);
  await page.waitForTimeout(400);
}
