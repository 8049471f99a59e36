// The start of the web editor, for docs/performance.md (a benchmark, not a
// test: it asserts nothing it measures). Loads the app in a fresh headless
// Chromium each time (an empty profile: no cached module, no compiled code)
// at 1280x720 and prints the app's own `first_geometry_ms` (#timings: from
// the navigation's start to the frame after the one that first drew
// instances), per backend. With more than one URL (BENCH_COMPARE, comma
// separated, beside GREEBLE_URL) the builds are loaded in turn, so that the
// hour's drift on a shared VM falls on both alike, and the pairs'
// differences are printed: one build against another is compared this way.
// Usage:
//   GREEBLE_URL=http://127.0.0.1:8123/ node bench-start.mjs [LOADS] [webgl2,webgpu]
import { APP_URL, BACKENDS, launch } from './editor-flow.mjs';

const loads = Number(process.argv[2] ?? 8);
const backends = (process.argv[3] ?? Object.keys(BACKENDS).join(',')).split(',');
const urls = [APP_URL, ...(process.env.BENCH_COMPARE ? process.env.BENCH_COMPARE.split(',') : [])];
if (!APP_URL) throw new Error('GREEBLE_URL names the served app');

/** One load: the app's first_geometry_ms, polled from #timings (up to a minute). */
async function firstGeometryMs(url, backend) {
  const browser = await launch(backend);
  try {
    const page = await browser.newPage({ viewport: { width: 1280, height: 720 } });
    await page.goto(url);
    for (const end = Date.now() + 60_000; Date.now() < end; await page.waitForTimeout(100)) {
      const text = await page.textContent('#timings');
      const ms = text ? JSON.parse(text).first_geometry_ms : null;
      if (ms != null) return ms;
    }
    throw new Error(`${url} (${backend}) drew no geometry within a minute`);
  } finally {
    await browser.close();
  }
}

const median = (values) => {
  const sorted = [...values].sort((a, b) => a - b);
  const mid = sorted.length >> 1;
  return sorted.length % 2 ? sorted[mid] : (sorted[mid - 1] + sorted[mid]) / 2;
};
for (const backend of backends) {
  const times = urls.map(() => []);
  for (let i = 0; i < loads; i++) {
    for (const [u, url] of urls.entries()) times[u].push(Math.round(await firstGeometryMs(url, backend)));
  }
  for (const [u, url] of urls.entries()) {
    console.log(`${backend} ${url}: first_geometry_ms ${times[u].join(', ')} (median ${median(times[u])})`);
    if (u > 0) {
      const differences = times[u].map((t, i) => t - times[0][i]);
      console.log(`  minus ${urls[0]}, pair by pair: ${differences.join(', ')} (median ${median(differences)})`);
    }
  }
}
