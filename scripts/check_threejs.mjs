// Loads cooked .glb files in three.js (GLTFLoader + DRACOLoader) inside
// headless Chromium and plays their first clip: SPEC.md's "loads and plays in
// three.js", checked by an outside client rather than by rigcook's own reader.
//
//   node scripts/check_threejs.mjs FILE.glb...
//
// scripts/setup.sh installs three.js in tools/threejs and Debian's chromium
// (or set CHROMIUM to a browser binary). A file passes when three.js decodes
// it and finds a skinned mesh, and its clips, each played to a quarter, half,
// three quarters and the end of its length, keep every skinned vertex finite
// and move some vertex (a file without clips only has to load). Prints one
// line per file and a total line. Exit status: 0 when every file passes, 1
// when any fails or the browser cannot run, 2 on usage.

import { spawn } from 'node:child_process';
import { existsSync, mkdtempSync, rmSync } from 'node:fs';
import { readFile } from 'node:fs/promises';
import { createServer } from 'node:http';
import { tmpdir } from 'node:os';
import path from 'node:path';
import { fileURLToPath } from 'node:url';

const threeRoot = fileURLToPath(new URL('../tools/threejs/node_modules/three/', import.meta.url));
const timeoutMs = 120000;

const files = process.argv.slice(2);
if (files.length === 0) {
  console.error('usage: node scripts/check_threejs.mjs FILE.glb...');
  process.exit(2);
}
if (!existsSync(path.join(threeRoot, 'build/three.module.js'))) {
  console.error(`check_threejs: three.js is not installed in ${threeRoot}; run scripts/setup.sh`);
  process.exit(1);
}

function findBrowser() {
  const candidates = [process.env.CHROMIUM, '/usr/bin/chromium', '/usr/bin/chromium-browser'].filter(Boolean);
  return candidates.find((candidate) => existsSync(candidate));
}
const browser = findBrowser();
if (!browser) {
  console.error('check_threejs: no Chromium found (install Debian\'s chromium or set CHROMIUM)');
  process.exit(1);
}

// The page: loads every file in turn and posts one result per file.
const page = `<!doctype html><html><head><meta charset="utf-8">
<script type="importmap">{"imports": {"three": "/three/build/three.module.js",
  "three/addons/": "/three/examples/jsm/"}}</script></head><body><script type="module">
import * as THREE from 'three';
import { GLTFLoader } from 'three/addons/loaders/GLTFLoader.js';
import { DRACOLoader } from 'three/addons/loaders/DRACOLoader.js';
const draco = new DRACOLoader();
draco.setDecoderPath('/three/examples/jsm/libs/draco/gltf/');
const loader = new GLTFLoader();
loader.setDRACOLoader(draco);
function skinnedPositions(meshes) {
  const out = [];
  const v = new THREE.Vector3();
  for (const mesh of meshes) {
    const position = mesh.geometry.attributes.position;
    for (let i = 0; i < position.count; ++i) {
      v.fromBufferAttribute(position, i);
      mesh.applyBoneTransform(i, v);
      v.applyMatrix4(mesh.matrixWorld);
      out.push(v.x, v.y, v.z);
    }
  }
  return out;
}
async function check(index) {
  const gltf = await loader.loadAsync('/files/' + index);
  const meshes = [];
  gltf.scene.traverse((object) => { if (object.isSkinnedMesh) meshes.push(object); });
  if (meshes.length === 0) throw new Error('no skinned mesh');
  for (const mesh of meshes) {
    const attributes = mesh.geometry.attributes;
    if (!attributes.skinIndex || !attributes.skinWeight) throw new Error('a skinned mesh without JOINTS_0/WEIGHTS_0');
  }
  gltf.scene.updateMatrixWorld(true);
  const bind = skinnedPositions(meshes);
  // Every clip at a quarter, half, three quarters and the end of its length.
  let moved = 0;
  for (const clip of gltf.animations) {
    const mixer = new THREE.AnimationMixer(gltf.scene);
    mixer.clipAction(clip).play();
    for (const fraction of [0.25, 0.5, 0.75, 1.0]) {
      mixer.setTime(fraction * clip.duration);
      gltf.scene.updateMatrixWorld(true);
      const posed = skinnedPositions(meshes);
      for (let i = 0; i < posed.length; ++i) {
        if (!Number.isFinite(posed[i])) throw new Error("clip '" + clip.name + "': a skinned position is not finite");
        moved = Math.max(moved, Math.abs(posed[i] - bind[i]));
      }
    }
    mixer.stopAllAction();
    mixer.uncacheRoot(gltf.scene);
  }
  const low = [Infinity, Infinity, Infinity], high = [-Infinity, -Infinity, -Infinity];
  for (let i = 0; i < bind.length; ++i) { low[i % 3] = Math.min(low[i % 3], bind[i]); high[i % 3] = Math.max(high[i % 3], bind[i]); }
  const bones = meshes[0].skeleton.bones.length;
  const playsSomething = gltf.animations.length === 0 || moved > 0;
  return { ok: playsSomething, vertices: bind.length / 3, bones, clips: gltf.animations.length, moved,
           size: Math.max(high[0] - low[0], high[1] - low[1], high[2] - low[2]),
           error: playsSomething ? undefined : 'no clip moves any vertex' };
}
for (let index = 0; index < ${files.length}; ++index) {
  let result;
  try { result = await check(index); } catch (error) { result = { ok: false, error: String(error && error.message || error) }; }
  await fetch('/result/' + index, { method: 'POST', body: JSON.stringify(result) });
}
draco.dispose();
await fetch('/done', { method: 'POST' });
</script></body></html>`;

const types = { '.js': 'text/javascript', '.wasm': 'application/wasm', '.html': 'text/html' };
const results = new Array(files.length);
let finish;
const finished = new Promise((resolve) => { finish = resolve; });

const server = createServer(async (request, response) => {
  const url = new URL(request.url, 'http://localhost');
  try {
    if (request.method === 'POST') {
      let body = '';
      for await (const chunk of request) body += chunk;
      const match = /^\/result\/(\d+)$/.exec(url.pathname);
      if (match) results[Number(match[1])] = JSON.parse(body);
      response.end();
      if (url.pathname === '/done') finish();
      return;
    }
    if (url.pathname === '/check.html') {
      response.setHeader('content-type', 'text/html');
      response.end(page);
      return;
    }
    const fileMatch = /^\/files\/(\d+)$/.exec(url.pathname);
    if (fileMatch && Number(fileMatch[1]) < files.length) {
      response.setHeader('content-type', 'model/gltf-binary');
      response.end(await readFile(files[Number(fileMatch[1])]));
      return;
    }
    if (url.pathname.startsWith('/three/')) {
      // Only files inside the three.js package are served.
      const resolved = path.resolve(threeRoot, '.' + decodeURIComponent(url.pathname.slice('/three'.length)));
      if (resolved.startsWith(threeRoot)) {
        response.setHeader('content-type', types[path.extname(resolved)] || 'application/octet-stream');
        response.end(await readFile(resolved));
        return;
      }
    }
    response.statusCode = 404;
    response.end();
  } catch (error) {
    response.statusCode = 500;
    response.end(String(error));
  }
});

await new Promise((resolve) => server.listen(0, '127.0.0.1', resolve));
const port = server.address().port;
const profile = mkdtempSync(path.join(tmpdir(), 'rigcook-chromium-'));
const chromium = spawn(browser, [
  '--headless=new', '--no-sandbox', '--disable-gpu', '--disable-dev-shm-usage', '--no-first-run',
  '--disable-extensions', `--user-data-dir=${profile}`, `http://127.0.0.1:${port}/check.html`,
], { stdio: ['ignore', 'ignore', 'pipe'] });
let browserLog = '';
chromium.stderr.on('data', (chunk) => { browserLog += chunk; });
const exited = new Promise((resolve) => chromium.on('exit', resolve));

const outcome = await Promise.race([
  finished.then(() => 'done'),
  exited.then(() => 'exited'),
  new Promise((resolve) => setTimeout(() => resolve('timeout'), timeoutMs)),
]);
chromium.kill('SIGKILL');
// Chromium's helper processes may still be writing into the profile: wait for
// the browser to go, then remove the profile, retrying while it empties.
await Promise.race([exited, new Promise((resolve) => setTimeout(resolve, 5000))]);
server.close();
try {
  rmSync(profile, { recursive: true, force: true, maxRetries: 10, retryDelay: 200 });
} catch (error) {
  console.error(`check_threejs: could not remove the browser profile ${profile}: ${error.message}`);
}

let failed = 0;
files.forEach((file, index) => {
  const result = results[index];
  if (!result) {
    ++failed;
    console.log(`${file}: three.js: no result (${outcome === 'timeout' ? 'timed out' : 'the browser stopped'})`);
  } else if (!result.ok) {
    ++failed;
    console.log(`${file}: three.js: failed: ${result.error}`);
  } else {
    console.log(`${file}: three.js: loads and plays: ${result.vertices} vertices, ${result.bones} joints, ` +
      `${result.clips} clips moving vertices by up to ${result.moved.toFixed(3)} (bind pose ${result.size.toFixed(3)} across)`);
  }
});
if (outcome !== 'done' && browserLog) console.error(browserLog.split('\n').slice(-20).join('\n'));
console.log(`total: ${files.length} files, ${failed} failed (three.js ${JSON.parse(await readFile(path.join(threeRoot, 'package.json'))).version})`);
process.exit(failed === 0 ? 0 : 1);
