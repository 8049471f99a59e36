// Exports every example in both glTF layouts with the `greeble` command,
// validates each file with the Khronos glTF Validator, and reads it back
// with two independent readers (glTF Transform, and three.js's GLTFLoader,
// which artists' web viewers use) to check the instance count and every
// world position against the core's placements.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { execFileSync } from 'node:child_process';
import { mkdtempSync, readFileSync, readdirSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join, resolve } from 'node:path';
import validator from 'gltf-validator';
import { NodeIO } from '@gltf-transform/core';
import { ALL_EXTENSIONS } from '@gltf-transform/extensions';
import * as THREE from 'three';
import { GLTFLoader } from 'three/addons/loaders/GLTFLoader.js';

const root = resolve(import.meta.dirname, '../..');
const greeble = process.env.GREEBLE_BIN ?? join(root, 'target/debug/greeble');
const examples = join(root, 'assets/examples');
const out = mkdtempSync(join(tmpdir(), 'greeble-gltf-'));
const io = new NodeIO().registerExtensions(ALL_EXTENSIONS);

function run(...args) {
  return execFileSync(greeble, args, { encoding: 'utf8', stdio: ['ignore', 'pipe', 'pipe'] });
}

/** The core's world positions (matrix translations), as sorted strings. */
function corePositions(file) {
  const placements = JSON.parse(run('placements', file, '--json'));
  return placements.map((p) => p.matrix.slice(12, 15));
}

/** Instance count and world positions as read by glTF Transform. */
async function readBack(path) {
  const doc = await io.read(path);
  const positions = [];
  for (const node of doc.getRoot().listNodes()) {
    const instancing = node.getExtension('EXT_mesh_gpu_instancing');
    if (instancing) {
      const world = node.getWorldMatrix();
      const t = instancing.getAttribute('TRANSLATION');
      for (let i = 0; i < t.getCount(); i++) {
        const [x, y, z] = t.getElement(i, []);
        // Apply the instancing node's own world transform.
        positions.push([
          world[0] * x + world[4] * y + world[8] * z + world[12],
          world[1] * x + world[5] * y + world[9] * z + world[13],
          world[2] * x + world[6] * y + world[10] * z + world[14],
        ]);
      }
    } else if (node.getExtras().index !== undefined) {
      // A placement node (a sheared one holds its mesh in a child node).
      assert.equal(typeof node.getExtras().greeble_node, 'string', 'placements name their graph node');
      positions.push(node.getWorldTranslation());
    }
  }
  return positions;
}

/** Instance count and world positions as three.js's GLTFLoader reads them. */
function readBackWithThree(path) {
  const bytes = readFileSync(path);
  const buffer = bytes.buffer.slice(bytes.byteOffset, bytes.byteOffset + bytes.byteLength);
  return new Promise((done, fail) => {
    new GLTFLoader().parse(buffer, '', (gltf) => {
      gltf.scene.updateMatrixWorld(true);
      const positions = [];
      const local = new THREE.Matrix4();
      const at = new THREE.Vector3();
      gltf.scene.traverse((object) => {
        if (object.isInstancedMesh) {
          for (let i = 0; i < object.count; i++) {
            object.getMatrixAt(i, local);
            at.setFromMatrixPosition(local.premultiply(object.matrixWorld));
            positions.push(at.toArray());
          }
        } else if (object.isMesh) {
          positions.push(at.setFromMatrixPosition(object.matrixWorld).toArray());
        }
      });
      done(positions);
    }, fail);
  });
}

/** Asserts that `got` and `expected` hold the same points, each within
 * `tolerance` (per coordinate) of its partner, in any order. Matched through
 * a grid of cells larger than the tolerance, not by rounding both sides:
 * two values a rounding boundary apart (the file's float32 decomposed and
 * composed again) would round apart however close they are. */
function assertSamePoints(got, expected, message, tolerance = 1e-4) {
  assert.equal(got.length, expected.length, `${message}: count`);
  const cell = 1e-3;
  const key = (p) => p.map((v) => Math.floor(v / cell));
  const unmatched = new Map();
  for (const p of expected) {
    const k = key(p).join(',');
    unmatched.set(k, [...(unmatched.get(k) ?? []), p]);
  }
  const near = (a, b) => a.every((v, i) => Math.abs(v - b[i]) <= tolerance);
  for (const p of got) {
    const [x, y, z] = key(p);
    let found = false;
    for (let dx = -1; dx <= 1 && !found; dx++) {
      for (let dy = -1; dy <= 1 && !found; dy++) {
        for (let dz = -1; dz <= 1 && !found; dz++) {
          const k = [x + dx, y + dy, z + dz].join(',');
          const candidates = unmatched.get(k) ?? [];
          const i = candidates.findIndex((q) => near(p, q));
          if (i >= 0) {
            candidates.splice(i, 1);
            found = true;
          }
        }
      }
    }
    assert.ok(found, `${message}: ${p} has no partner within ${tolerance} among the core's placements`);
  }
}

for (const name of readdirSync(examples).filter((f) => f.endsWith('.json'))) {
  const file = join(examples, name);
  for (const layout of ['instanced', 'nodes']) {
    test(`${name} (${layout}) is valid glTF and reads back the core's placements`, async () => {
      const glb = join(out, `${name}.${layout}.glb`);
      run('export', file, '-o', glb, '--layout', layout);
      const report = await validator.validateBytes(new Uint8Array(readFileSync(glb)));
      const problems = report.issues.messages.filter((m) => m.severity <= 1);
      assert.equal(report.issues.numErrors, 0, JSON.stringify(problems, null, 1));
      assert.equal(report.issues.numWarnings, 0, JSON.stringify(problems, null, 1));

      const expected = corePositions(file);
      const stats = JSON.parse(run('stats', file, '--json'));
      const got = await readBack(glb);
      assert.equal(got.length, stats.instances, 'instance count');
      assert.equal(got.length, expected.length);
      assertSamePoints(got, expected, 'world positions');
      const three = await readBackWithThree(glb);
      assert.equal(three.length, stats.instances, 'three.js: instance count');
      assertSamePoints(three, expected, 'three.js: world positions');
    });
  }
}

test('.gltf with a separate .bin validates and reads back', async () => {
  const file = join(examples, 'greebled-tower.json');
  const gltf = join(out, 'tower.gltf');
  run('export', file, '-o', gltf, '--colors', 'depth');
  const report = await validator.validateBytes(new Uint8Array(readFileSync(gltf)), {
    uri: 'tower.gltf',
    externalResourceFunction: (uri) => Promise.resolve(new Uint8Array(readFileSync(join(out, decodeURIComponent(uri))))),
  });
  assert.equal(report.issues.numErrors, 0);
  assert.equal(report.issues.numWarnings, 0);
  const got = await readBack(gltf);
  assert.equal(got.length, JSON.parse(run('stats', file, '--json')).instances);
});
