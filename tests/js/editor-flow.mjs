// Shared steps of the editor's browser tests: where things are on the egui
// canvas (egui draws everything, so a person's clicks are coordinates) and
// how to read what the app says (its status line is mirrored into the
// page's aria-live region #status).
export const MENU = { file: [19, 11], examples: [69, 11] };
export const FILE_ITEMS = { new: 36, open: 57, save: 78, export: 99 };
export const EXAMPLE_ITEMS = { 'greebled-tower': 36, 'scifi-panel': 57, railing: 78, 'paper-fig2': 99, 'paper-fig3': 120 };

export async function status(page) {
  return (await page.textContent('#status')) ?? '';
}

/** Waits until the status line matches `pattern`; returns it. */
export async function waitForStatus(page, pattern, timeout = 60_000) {
  const end = Date.now() + timeout;
  let text = '';
  while (Date.now() < end) {
    text = await status(page);
    if (pattern.test(text)) return text;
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
