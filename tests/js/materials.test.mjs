// Materials in a real browser (headless Chromium, WebGL2 on SwiftShader), as
// an artist uses them: select a node, pick a material preset, see the
// viewport take its colour, undo it. GREEBLE_URL is the served app (`cargo
// xtask test`). Screenshots go to tests/artifacts/materials-*.png.
import assert from 'node:assert/strict';
import { mkdirSync } from 'node:fs';
import { join, resolve } from 'node:path';
import { changedShare, clickOn, menu, pageTest, regionSum, viewportRect, waitForStatus } from './editor-flow.mjs';

const artifacts = resolve(import.meta.dirname, '../artifacts');
mkdirSync(artifacts, { recursive: true });

async function shot(page, name) {
  await page.waitForTimeout(800);
  return page.screenshot({ path: join(artifacts, `materials-${name}.png`) });
}

/** The share of a region's pixels that are a clear blue-cyan (the glow preset's emission). */
function cyanShare(png, rect) {
  const cyan = regionSum(png, rect, (r, g, b) => (b > 150 && g > 100 && b > r + 60 ? 1 : 0));
  return cyan / (rect.width * rect.height);
}

pageTest('a material preset colours the selected node in the viewport, and undo takes it back', {}, async (page) => {
  await menu(page, 'Examples', 'railing');
  const count = (await waitForStatus(page, /^\d+ instances/)).split(' ')[0];
  const viewport = await viewportRect(page);
  await clickOn(page, 'node/wall');
  const plain = await shot(page, '01-wall-selected');
  assert.ok(cyanShare(plain, viewport) < 0.001, 'nothing glows before');

  await clickOn(page, 'material/glow');
  await waitForStatus(page, new RegExp(`^${count} instances`));
  const glowing = await shot(page, '02-wall-glows');
  const changed = changedShare(plain, glowing, viewport);
  assert.ok(changed > 0.02, `the wall's pixels change (${changed})`);
  const cyan = cyanShare(glowing, viewport);
  assert.ok(cyan > 0.02, `the wall glows cyan (${cyan} of the viewport)`);

  await page.keyboard.press('Control+z');
  await waitForStatus(page, new RegExp(`^${count} instances`));
  const undone = await shot(page, '03-undone');
  assert.ok(cyanShare(undone, viewport) < 0.001, 'undo takes the material back');
});
