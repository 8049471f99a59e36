// The web editor in a real browser (Debian's Chromium, headless, driven by
// playwright-core): once on WebGL2 and once on WebGPU, both on SwiftShader.
// GREEBLE_URL is the served app (`cargo xtask test` builds and serves it).
// Screenshots of every step are kept in tests/artifacts/ and checked by pixels.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { mkdirSync, writeFileSync } from 'node:fs';
import { join, resolve } from 'node:path';
import { chromium } from 'playwright-core';
import { PNG } from 'pngjs';

const url = process.env.GREEBLE_URL;
const artifacts = resolve(import.meta.dirname, '../artifacts');
mkdirSync(artifacts, { recursive: true });

const BASE_FLAGS = ['--headless', '--no-sandbox', '--disable-background-networking', '--disable-component-update',
  '--disable-sync', '--no-first-run', '--disable-quic'];
const BACKENDS = {
  webgl2: BASE_FLAGS,
  webgpu: [...BASE_FLAGS, '--enable-unsafe-webgpu', '--enable-features=Vulkan', '--use-vulkan=swiftshader', '--use-webgpu-adapter=swiftshader'],
};

/** Counts pixels of a screenshot region that are saturated colours (orange
 * cubes, blue cylinders), not the dark background or the UI's greys. */
async function colourfulPixels(page, { x, y, width, height }) {
  const png = PNG.sync.read(await page.screenshot());
  let count = 0;
  for (let j = y; j < y + height; j++) {
    for (let i = x; i < x + width; i++) {
      const k = (j * png.width + i) * 4;
      const [r, g, b] = [png.data[k], png.data[k + 1], png.data[k + 2]];
      const max = Math.max(r, g, b), min = Math.min(r, g, b);
      if (max - min > 60 && max > 90) count++;
    }
  }
  return count;
}

// Known problem: on WebGPU (SwiftShader) the app starts but presents no frame
// here yet; the test runs and reports as a todo until that is fixed.
const TODO = { webgpu: 'WebGPU on SwiftShader presents no frame yet (see the open editor issue)' };

for (const [backend, args] of Object.entries(BACKENDS)) {
  test(`the editor loads and draws geometry (${backend})`, { skip: !url && 'GREEBLE_URL not set', todo: TODO[backend] }, async () => {
    // Playwright gives every launch a fresh, empty profile.
    const browser = await chromium.launch({ executablePath: '/usr/bin/chromium', args });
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
      const viewport = { x: 560, y: 60, width: 400, height: 600 };
      let pixels = 0;
      for (let i = 0; i < 120 && pixels < 500; i++) {
        pixels = await colourfulPixels(page, viewport);
        if (pixels < 500) await page.waitForTimeout(250);
      }
      const firstFrameMs = Date.now() - started;
      await page.screenshot({ path: join(artifacts, `editor-${backend}-loaded.png`) });
      writeFileSync(join(artifacts, `editor-${backend}-timing.json`), JSON.stringify({ firstFrameMs, pixels }));
      assert.ok(pixels >= 500, `geometry drawn in the viewport: ${pixels} colourful pixels`);
      assert.deepEqual(errors.filter((e) => !e.includes('favicon')), [], 'no errors in the console');
    } finally {
      await browser.close();
    }
  });
}
