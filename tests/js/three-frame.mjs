// The other half of the side-by-side frame benchmark (tests/js/bench-web.mjs):
// the same instanced cubes drawn by three.js (InstancedMesh, lit, 4x MSAA)
// in a page of the same browser, on a canvas the size of Greeble's viewport,
// from the same camera as Greeble frames them with (its OrbitCamera: yaw 0.6,
// pitch 0.45, 40 degree field of view, the bounds' sphere at 1.05x). three.js
// comes from tests/js/node_modules, served to the page by Playwright routes.
import { readFileSync } from 'node:fs';
import { join, resolve } from 'node:path';

const THREE_DIR = resolve(import.meta.dirname, 'node_modules/three/build');
const ORIGIN = 'http://three.bench';

const PAGE = `<!doctype html><html><body style="margin:0;background:#202226">
<canvas id="c"></canvas>
<script type="module">
import * as THREE from './three.module.js';
window.measure = async ({ width, height, antialias, frames }) => {
  const matrices = new Float32Array(await (await fetch('./matrices.bin')).arrayBuffer());
  const count = matrices.length / 16;
  const canvas = document.getElementById('c');
  const renderer = new THREE.WebGLRenderer({ canvas, antialias });
  renderer.setPixelRatio(1);
  renderer.setSize(width, height, true);
  const scene = new THREE.Scene();
  scene.background = new THREE.Color(0x202226);
  scene.add(new THREE.HemisphereLight(0xdde6f0, 0x30343a, 1.2));
  const sun = new THREE.DirectionalLight(0xffffff, 2.0);
  sun.position.set(3, 5, 4);
  scene.add(sun);
  // Greeble's cube is the unit frame's: half-extent 1.
  const mesh = new THREE.InstancedMesh(new THREE.BoxGeometry(2, 2, 2), new THREE.MeshStandardMaterial({ color: 0x8fa7c4, roughness: 0.6 }), count);
  mesh.instanceMatrix.array.set(matrices);
  mesh.instanceMatrix.needsUpdate = true;
  mesh.computeBoundingBox();
  mesh.computeBoundingSphere();
  mesh.frustumCulled = false;
  scene.add(mesh);
  const box = mesh.boundingBox;
  const centre = box.getCenter(new THREE.Vector3());
  const radius = Math.max(box.getSize(new THREE.Vector3()).length() * 0.5, 1e-3);
  const fov = 40 * Math.PI / 180;
  const aspect = width / height;
  const half = Math.max(Math.min(fov / 2, Math.atan2(Math.tan(fov / 2), 1 / aspect)), 1e-3);
  const distance = radius / Math.sin(half) * 1.05;
  const [yaw, pitch] = [0.6, 0.45];
  const camera = new THREE.PerspectiveCamera(40, aspect, Math.max(distance - 2 * radius, distance * 1e-4), distance + 2 * radius);
  camera.position.set(centre.x + distance * Math.sin(yaw) * Math.cos(pitch), centre.y + distance * Math.sin(pitch), centre.z + distance * Math.cos(yaw) * Math.cos(pitch));
  camera.lookAt(centre);
  // Frame intervals of a continuously redrawn view, as Greeble's status bar counts them.
  const intervals = [];
  await new Promise((done) => {
    let last = performance.now();
    const frame = () => {
      renderer.render(scene, camera);
      const now = performance.now();
      intervals.push(now - last);
      last = now;
      if (intervals.length < frames) requestAnimationFrame(frame); else done();
    };
    requestAnimationFrame(frame);
  });
  // The first two include compiling shaders and uploading.
  const steady = intervals.slice(2).sort((a, b) => a - b);
  return { instances: count, frame_ms: steady[Math.floor(steady.length / 2)], samples: renderer.getContext().getParameter(renderer.getContext().SAMPLES) };
};
window.ready = true;
</script></body></html>`;

/** The median frame time of three.js drawing `matrices` (a Float32Array of
 * column-major 4x4s) on a `width` x `height` canvas in a new page of
 * `browser`; with `screenshot`, the page is saved there afterwards. */
export async function threeFrame(browser, { width, height, matrices, antialias = true, frames = 10, screenshot = null }) {
  const page = await browser.newPage({ viewport: { width: width + 20, height: height + 20 } });
  try {
    await page.route(`${ORIGIN}/**`, (route) => {
      const name = new URL(route.request().url()).pathname.slice(1);
      if (name === '' || name === 'index.html') return route.fulfill({ contentType: 'text/html', body: PAGE });
      if (name === 'matrices.bin') return route.fulfill({ contentType: 'application/octet-stream', body: Buffer.from(matrices.buffer, matrices.byteOffset, matrices.byteLength) });
      return route.fulfill({ contentType: 'text/javascript', body: readFileSync(join(THREE_DIR, name)) });
    });
    await page.goto(`${ORIGIN}/index.html`);
    await page.waitForFunction(() => window.ready === true);
    const measured = await page.evaluate((options) => window.measure(options), { width, height, antialias, frames });
    if (screenshot) await page.screenshot({ path: screenshot, timeout: 120_000 });
    return measured;
  } finally {
    await page.close();
  }
}
