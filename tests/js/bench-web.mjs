// Browser numbers for docs/performance.md (a benchmark, not a test: it
// asserts nothing). For 10k and 100k cube instances it opens a grid document
// from a share link, then edits it (a link with another stud scale, opened in
// the same tab: evaluation, upload and the frame that shows it) and reads the
// app's timings: edit to frame (to the frame that submits it, and to the
// GPU's finish of the view's draw of it), and while the pointer orbits the
// camera the view's frame (the time between frames that draw the view
// again), the GPU's time for each draw, and the intervals between updates.
// Beside each, in the same browser, three.js draws the same cubes (the
// placements the served module makes of the same document) on a
// canvas the size of Greeble's viewport (tests/js/three-frame.mjs), with 4x
// MSAA as asked and without it (Greeble's viewport draws with one sample,
// into its view texture). `cargo xtask bench-web` builds and serves the app and runs this.
import { deflateRawSync } from 'node:zlib';
import { mkdirSync, writeFileSync } from 'node:fs';
import { join, resolve } from 'node:path';
import { appTimings, BACKENDS, launch, readWorkerMessage, rectOf, servedWorker } from './editor-flow.mjs';
import { threeFrame } from './three-frame.mjs';

const url = process.env.GREEBLE_URL;
const artifacts = resolve(import.meta.dirname, '../artifacts');
mkdirSync(artifacts, { recursive: true });
/** A plate with an n x n grid of cubes on top (1 + n² instances). A
 * stud's scale is absolute (0.5: unit cubes every 8/n units), so they
 * overlap deeply: on a software rasteriser, which shades every covered
 * fragment, the frame measures overdraw (docs/performance.md). */
function grid(n, scale) {
  return {
    format: 'greeble', version: 2, name: `grid ${n}x${n}`,
    nodes: [
      { id: 'root', kind: 'root', position: [0, 0] },
      { id: 'plate', kind: 'detail', position: [200, 0], shape: 'cube', selection: { kind: 'centre' }, size: [4, 0.1, 4] },
      { id: 'studs', kind: 'detail', position: [400, 0], shape: 'cube', selection: { kind: 'grid', face: 'up', n, m: n }, scale },
    ],
    wires: [{ from: 'root', to: 'plate' }, { from: 'plate', to: 'studs' }],
  };
}

/** The share-link fragment of `grid(n, scale)`. */
function gridLink(n, scale) {
  return `#g1.${deflateRawSync(Buffer.from(JSON.stringify(grid(n, scale)))).toString('base64url')}`;
}

const worker = await servedWorker();
/** The world matrices of `grid(n, scale)`'s cubes, as the browser's worker places them. */
function gridMatrices(n, scale) {
  const limits = JSON.stringify({ max_instances: 4_000_000, deadline_ms: 60_000 });
  const { header, matrices } = readWorkerMessage(worker.evaluate_json(JSON.stringify(grid(n, scale)), limits));
  if (matrices.slice(1).some((m) => m.length > 0)) throw new Error('the grid is cubes only');
  if (matrices[0].length / 16 !== header.evaluated.report.instances) throw new Error('every instance is read');
  return matrices[0];
}

const median = (xs) => [...xs].sort((a, b) => a - b)[Math.floor(xs.length / 2)];
// A frame of 100k cubes on SwiftShader can take tens of seconds, and the page answers between frames.
const timings = (page) => appTimings(page, 300_000);
/** Grid sides to measure (BENCH_SIZES=1,100,316 by default): 1 is the
 * editor's own frame (panels, node graph, ground grid) with two cubes. */
const SIZES = (process.env.BENCH_SIZES ?? '1,100,316').split(',').map(Number);
/** How many edits (at most 5) and frames each size measures, and which
 * backends (BENCH_EDITS=5, BENCH_FRAMES=12, BENCH_BACKENDS=webgl2,webgpu by
 * default): at 100k cubes a SwiftShader frame takes tens of seconds, so a
 * run that finishes measures fewer of each there. */
const EDITS = Number(process.env.BENCH_EDITS ?? 5);
const FRAMES = Number(process.env.BENCH_FRAMES ?? 12);
const BACKENDS_RUN = (process.env.BENCH_BACKENDS ?? Object.keys(BACKENDS).join(',')).split(',');
for (const backend of BACKENDS_RUN) if (!(backend in BACKENDS)) throw new Error(`unknown backend ${backend}`);
if (!(EDITS >= 1 && EDITS <= 5 && FRAMES >= 1)) throw new Error('BENCH_EDITS must be 1 to 5 and BENCH_FRAMES at least 1');

/** Waits for an evaluation after `generation`, then for the GPU's finish of the view's draw that shows it. */
async function nextEvaluation(page, generation) {
  // Up to ten minutes: at 100k cubes on SwiftShader an edit's frames take minutes.
  for (const end = Date.now() + 600_000; Date.now() < end; ) {
    const t = await timings(page);
    // The document the page opens with has no edit to time when its first
    // evaluation ran on the UI thread (small documents): its frame is enough.
    if (t.generation > generation && (t.edit_to_frame_drawn_ms != null || (generation === 0 && t.first_geometry_ms != null))) {
      await page.waitForTimeout(1000);
      return timings(page);
    }
    await page.waitForTimeout(100);
  }
  throw new Error('no new evaluation');
}

const results = [];
for (const backend of BACKENDS_RUN) {
  const browser = await launch(backend);
  try {
    for (const n of SIZES) {
      const page = await browser.newPage({ viewport: { width: 1280, height: 720 } });
      await page.goto(url + gridLink(n, 0.5));
      await page.waitForSelector('#loading', { state: 'detached', timeout: 120_000 });
      let t = await nextEvaluation(page, 0);
      const edits = [];
      const editsDrawn = [];
      for (const scale of [0.4, 0.6, 0.3, 0.5, 0.45].slice(5 - EDITS)) {
        await page.evaluate((hash) => { location.hash = hash; }, gridLink(n, scale));
        t = await nextEvaluation(page, t.generation);
        edits.push(t.edit_to_frame_ms);
        editsDrawn.push(t.edit_to_frame_drawn_ms);
      }
      // While the pointer orbits the camera (held down, moving a little
      // every 30 ms in one direction), the view's frame: the time between
      // the frames that draw the view again (`views_drawn`; a frame in which
      // nothing the view shows changed only copies the last one, and when a
      // draw is slow, the frames after it that saw no new pointer event are
      // such copies). Beside it the readings of the interval between updates
      // and between the GPU's finishing frames (which WebGPU's updates do
      // not wait for), which count those copies too.
      const frames = [];
      const gpu = [];
      const viewGpu = [];
      const viewport = await rectOf(page, 'viewport', 300_000);
      const [x, y] = [viewport.x + viewport.width / 4, viewport.y + viewport.height / 2];
      await page.mouse.move(x, y);
      await page.mouse.down();
      let orbiting = true;
      const orbit = (async () => {
        for (let step = 0; orbiting; step++) {
          await page.mouse.move(x + (step % 100) * 2, y);
          await page.waitForTimeout(30);
        }
      })();
      // The page answers between frames, so each clock reading is a frame's end.
      const viewClock = () => page.evaluate(() => ({
        at: performance.now(),
        views: JSON.parse(document.getElementById('timings').textContent).views_drawn,
      }));
      await page.waitForTimeout(1000);
      const start = await viewClock();
      let end = start;
      // At least FRAMES readings and five drawn views (up to ten minutes).
      for (let i = 0; i < FRAMES || (end.views - start.views < 5 && end.at - start.at < 600_000); i++) {
        await page.waitForTimeout(400);
        const now = await timings(page);
        if (i < FRAMES) {
          frames.push(now.frame_ms);
          if (now.gpu_frame_ms != null) gpu.push(now.gpu_frame_ms);
          // Each draw's time once (a slow draw stays the last for many readings).
          if (now.view_gpu_ms != null && now.view_gpu_ms !== viewGpu.at(-1)) viewGpu.push(now.view_gpu_ms);
        }
        end = await viewClock();
      }
      const views = end.views - start.views;
      const viewMs = views > 0 ? (end.at - start.at) / views : null;
      // What the measured frames drew, still orbiting.
      await page.screenshot({ path: join(artifacts, `bench-${backend}-${t.instances}-orbit.png`), timeout: 120_000 });
      orbiting = false;
      await orbit;
      await page.mouse.up();
      const size = { width: Math.round(viewport.width), height: Math.round(viewport.height) };
      const matrices = gridMatrices(n, 0.45);
      const screenshot = join(artifacts, `bench-${backend}-${t.instances}-three.png`);
      // three.js's first two frames compile and upload (10 in all by default; BENCH_FRAMES steady ones after them when set).
      const threeFrames = process.env.BENCH_FRAMES ? FRAMES + 2 : 10;
      const three = await threeFrame(browser, { ...size, matrices, antialias: true, frames: threeFrames, screenshot });
      const threeNoMsaa = await threeFrame(browser, { ...size, matrices, antialias: false, frames: threeFrames });
      results.push({
        backend, instances: t.instances, eval_ms: t.eval_ms, edit_to_frame_ms: median(edits),
        edit_to_frame_drawn_ms: median(editsDrawn), view_gpu_ms: viewGpu.length ? median(viewGpu) : null,
        view_ms: viewMs, views_drawn: views, view_window_ms: end.at - start.at,
        frame_ms: median(frames), gpu_frame_ms: gpu.length ? median(gpu) : null,
        // Frames (since the page opened) whose UI egui ran twice.
        repeated_passes: (await timings(page)).repeated_passes, frame_readings: frames, gpu_readings: gpu,
        viewport: size, three_frame_ms: three.frame_ms, three_samples: three.samples, three_no_msaa_frame_ms: threeNoMsaa.frame_ms,
      });
      console.log(JSON.stringify(results.at(-1)));
      writeFileSync(join(artifacts, 'bench-web.json'), JSON.stringify(results, null, 2));
      // A frame can take seconds on SwiftShader at 100k instances.
      await page.screenshot({ path: join(artifacts, `bench-${backend}-${t.instances}.png`), timeout: 120_000 });
      await page.close();
    }
  } finally {
    await browser.close();
  }
}
