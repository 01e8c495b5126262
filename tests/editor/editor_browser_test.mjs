// The landmark editor in a real browser: headless Chromium (Debian's), driven
// through the page's own controls by puppeteer-core (mouse clicks, drags and
// keys over the DevTools protocol).
//
//   node tests/editor/editor_browser_test.mjs --cli build/bin/rigcook \
//        --make-humanoids build/bin/rigcook-make-humanoids --out OUTPUT_DIR
//
// 1. On a static humanoid with no landmarks file, with the procedural
//    reference beside it: clears the automatic set, then places every
//    landmark of a truth file (the generator's exact landmarks) by clicking
//    at its projected screen position (turning the view until it shows),
//    places one off and drags it home, deletes one and places it again,
//    draws a loop, saves, and checks the saved file against the truth: every
//    landmark within 1% of the height. Runs a preview of the clone.
// 2. The server refuses requests without the token or for another host, and
//    stops cleanly (exit status 0) on SIGINT.
// 3. Restarted over the automatic set: one drag and one save move one
//    landmark and leave the others as they were.
// Screenshots land in OUTPUT_DIR. Exit status 0 when every check passes.
import { spawn, spawnSync } from 'node:child_process';
import { copyFileSync, existsSync, mkdirSync, readFileSync, rmSync } from 'node:fs';
import path from 'node:path';
import { fileURLToPath } from 'node:url';

const args = Object.fromEntries(process.argv.slice(2).reduce((pairs, a, i, all) => (a.startsWith('--') ? [...pairs, [a.slice(2), all[i + 1]]] : pairs), []));
const here = path.dirname(fileURLToPath(import.meta.url));
const puppeteerPath = path.join(here, '../../tools/editor-test/node_modules/puppeteer-core/lib/esm/puppeteer/puppeteer-core.js');
const browserPath = [process.env.CHROMIUM, '/usr/bin/chromium', '/usr/bin/chromium-browser'].filter(Boolean).find((p) => existsSync(p));
if (!args.cli || !args['make-humanoids'] || !args.out) { console.error('usage: editor_browser_test.mjs --cli RIGCOOK --make-humanoids TOOL --out DIR'); process.exit(2); }
if (!existsSync(puppeteerPath)) { console.error(`editor test: puppeteer-core is not installed (${puppeteerPath}); run scripts/setup.sh`); process.exit(1); }
if (!browserPath) { console.error('editor test: no Chromium (install Debian\'s chromium or set CHROMIUM)'); process.exit(1); }
const puppeteer = (await import(puppeteerPath)).default;

let failures = 0;
function check(ok, what) {
  console.log(`${ok ? 'ok  ' : 'FAIL'} ${what}`);
  if (!ok) failures += 1;
}

// The procedural humanoid: a reference and a heavy variant; the variant is
// copied alone into the work folder, its exact landmarks kept aside as truth.
const out = path.resolve(args.out);
rmSync(out, { recursive: true, force: true });
mkdirSync(out, { recursive: true });
const assets = path.join(out, 'assets');
const made = spawnSync(args['make-humanoids'], [assets, '--variants', 'heavy'], { encoding: 'utf8' });
if (made.status !== 0) { console.error(made.stderr); process.exit(1); }
const work = path.join(out, 'work');
mkdirSync(work);
copyFileSync(path.join(assets, 'heavy.obj'), path.join(work, 'heavy.obj'));
const truth = JSON.parse(readFileSync(path.join(assets, 'heavy.landmarks.json'), 'utf8'));
const truthHeight = JSON.parse(readFileSync(path.join(assets, 'heavy.truth.json'), 'utf8')).height_m;

function startEditor() {
  const child = spawn(args.cli, ['landmarks', 'edit', path.join(work, 'heavy.obj'), '--like', path.join(assets, 'reference.gltf'),
                                 '--port', '0', '--no-open'], { stdio: ['ignore', 'pipe', 'pipe'] });
  let stderr = '';
  child.stderr.on('data', (d) => { stderr += d; });
  const url = new Promise((resolve, reject) => {
    let stdout = '';
    child.stdout.on('data', (d) => { stdout += d; const line = stdout.split('\n'); if (line.length > 1) resolve(line[0]); });
    child.on('exit', (code) => reject(new Error(`the editor exited (${code}): ${stderr}`)));
  });
  const exited = new Promise((resolve) => child.on('exit', (code, signal) => resolve({ code, signal })));
  return { child, url, exited };
}

const browser = await puppeteer.launch({
  executablePath: browserPath, headless: true,
  args: ['--no-sandbox', '--use-angle=swiftshader', '--enable-unsafe-swiftshader', '--ignore-gpu-blocklist'],
});

async function openPage(url) {
  const page = await browser.newPage();
  await page.setViewport({ width: 1100, height: 760 });
  page.on('pageerror', (error) => { console.log('page error:', error.message); failures += 1; });
  await page.goto(url);
  await page.waitForFunction(() => window.rigcookEditor && window.rigcookEditor.ready, { timeout: 60000 });
  return page;
}
const editorState = (page) => page.evaluate(() => window.rigcookEditor.state());
const landmarkNamed = (state, name) => state.landmarks.find((l) => l.name === name);
// A drag with the left button, through `steps` even moves.
async function drag(page, [x0, y0], [x1, y1], steps) {
  await page.mouse.move(x0, y0);
  await page.mouse.down();
  for (let k = 1; k <= steps; ++k) await page.mouse.move(x0 + (x1 - x0) * k / steps, y0 + (y1 - y0) * k / steps);
  await page.mouse.up();
}
async function save(page) {
  await page.click('#save');
  await page.waitForFunction(() => window.rigcookEditor.saves > 0, { timeout: 20000 }).catch(() => {});
}
// Turns the view (with the view buttons: front, then eight turns of 45
// degrees at three tilts) until the point shows; its screen position.
async function showPoint(page, position) {
  const seen = async () => {
    // Shown, and the whole pixel a click lands on still hits it (not a silhouette's edge).
    const p = await page.evaluate((q) => window.rigcookEditor.project(q), position);
    if (!p.visible) return null;
    const x = Math.round(p.x), y = Math.round(p.y);
    const hit = await page.evaluate((a, b) => window.rigcookEditor.pick(a, b), x, y);
    return hit && distance(hit, position) < 0.006 * truthHeight ? { x, y } : null;
  };
  const here = await seen();
  if (here) return here;
  for (const tilt of [0, -1, 1]) {
    await page.click('#view-front');
    if (tilt < 0) await page.click('#tilt-down');
    if (tilt > 0) await page.click('#tilt-up');
    for (let turn = 0; turn < 8; ++turn) {
      if (turn > 0) await page.click('#turn-left');
      const p = await seen();
      if (p) return p;
    }
  }
  return null;
}
const distance = (a, b) => Math.hypot(a[0] - b[0], a[1] - b[1], a[2] - b[2]);

// ---- 1. Place a truth file's landmarks through the page.
let editor = startEditor();
const url = await editor.url;
check(/^http:\/\/127\.0\.0\.1:\d+\/[0-9a-f]{32}\/$/.test(url), `the first line of stdout is the page's URL (${url})`);
let page = await openPage(url);
await page.screenshot({ path: path.join(out, '1-automatic.png') });
await page.click('#clear');
check((await editorState(page)).landmarks.length === 0, 'Clear all empties the set');
const truthOf = new Map(truth.landmarks.map((l) => [l.name, l.position]));
let unplaceable = [];
for (let guard = 0; guard < 200; ++guard) {
  const { next } = await editorState(page);
  if (!next) break;
  if (!truthOf.has(next)) { unplaceable.push(next); break; }
  const p = await showPoint(page, truthOf.get(next));
  if (!p) { unplaceable.push(next); break; }
  await page.mouse.click(p.x, p.y);
  if ((await editorState(page)).next === next) { unplaceable.push(next + ' (the click did not place it)'); break; }
}
check(unplaceable.length === 0, `every truth landmark placed by a click (${unplaceable.join(', ') || 'none left'})`);
// One placed off, then dragged home: pick one, delete it, click 14 px above
// its true place (up the thigh), drag it back.
const moved = truth.landmarks.find((l) => l.name === 'l_knee_front') || truth.landmarks[0];
let p = await showPoint(page, moved.position);
await page.mouse.click(p.x, p.y);  // selects it
let s = await editorState(page);
check(s.selected === moved.name, `a click on ${moved.name}'s marker selects it (${s.selected})`);
await page.keyboard.press('Delete');
s = await editorState(page);
check(!s.landmarks.some((l) => l.name === moved.name) && s.next === moved.name, `Delete removes ${moved.name} and makes it the next to place`);
await page.mouse.click(p.x, p.y - 14);
s = await editorState(page);
const off = landmarkNamed(s, moved.name);
check(off && distance(off.position, moved.position) > 0.01 * truthHeight, `${moved.name} placed off by ${off ? (100 * distance(off.position, moved.position) / truthHeight).toFixed(1) : '?'}% of the height`);
await drag(page, [p.x, p.y - 14], [p.x, p.y], 7);
s = await editorState(page);
const home = landmarkNamed(s, moved.name);
check(home && distance(home.position, moved.position) < 0.01 * truthHeight, `dragged home: ${(100 * distance(home.position, moved.position) / truthHeight).toFixed(2)}% of the height from the truth`);
// Undo, then redo by hand: Ctrl+Z puts it back where it was dragged from.
await page.keyboard.down('Control'); await page.keyboard.press('z'); await page.keyboard.up('Control');
s = await editorState(page);
const undone = landmarkNamed(s, moved.name);
check(undone && distance(undone.position, off.position) < 1e-6, 'Ctrl+Z undoes the drag');
await drag(page, [p.x, p.y - 14], [p.x, p.y], 7);
s = await editorState(page);
const again = landmarkNamed(s, moved.name);
check(again && distance(again.position, moved.position) < 0.01 * truthHeight, 'dragged home again after the undo');
// The loops shown to start from removed with their buttons, then the truth
// file's own silhouette loop drawn by clicking its landmarks in order.
while ((await editorState(page)).cuts.length > 0) await page.click('#loops button');
const loopNames = truth.cuts[0];
await page.click('#view-front');
await page.click('#loop');
for (const name of loopNames) {
  const q = await showPoint(page, truthOf.get(name));
  if (q) await page.mouse.click(q.x, q.y);
}
await page.click('#close-loop');
s = await editorState(page);
check(s.cuts.length >= 1 && s.cuts[s.cuts.length - 1].length >= 3, `a loop drawn through ${s.cuts.length ? s.cuts[s.cuts.length - 1].join(', ') : 'nothing'}`);
await page.click('#view-front');
await page.screenshot({ path: path.join(out, '2-placed-from-truth.png') });
await save(page);
const savedPath = path.join(work, 'heavy.landmarks.json');
check(existsSync(savedPath), 'Save writes heavy.landmarks.json beside the mesh');
if (existsSync(savedPath)) {
  const saved = JSON.parse(readFileSync(savedPath, 'utf8'));
  let worst = 0, worstName = '';
  let missing = 0;
  for (const l of truth.landmarks) {
    const mine = saved.landmarks.find((m) => m.name === l.name);
    if (!mine) { missing += 1; continue; }
    const d = 100 * distance(mine.position, l.position) / truthHeight;
    if (d > worst) { worst = d; worstName = l.name; }
  }
  check(missing === 0 && saved.landmarks.length === truth.landmarks.length, `the saved file names every truth landmark (${saved.landmarks.length} of ${truth.landmarks.length})`);
  check(worst <= 1.0, `every saved landmark within 1% of the height of the truth (worst ${worst.toFixed(2)}%, ${worstName})`);
  check(saved.cuts.length === 1 && JSON.stringify(saved.cuts[0]) === JSON.stringify(truth.cuts[0]), 'the saved file holds the loop as drawn');
}
// A preview of the clone with these landmarks.
await page.click('#preview');
await page.waitForFunction(() => window.rigcookEditor.previews > 0, { timeout: 120000 }).catch(() => {});
check(await page.evaluate(() => window.rigcookEditor.previews > 0),
      `Preview clones and plays the result (${await page.$eval('#status', (e) => e.textContent)})`);
await new Promise((r) => setTimeout(r, 1500));
await page.screenshot({ path: path.join(out, '3-preview.png') });

// ---- 2. Refusals, and a clean stop.
const base = new URL(url);
const refused = await fetch(`${base.origin}/`).then((r) => r.status);
check(refused === 403, `a request without the token is refused (${refused})`);
const badToken = await fetch(`${base.origin}/0123456789abcdef0123456789abcdef/api/state`).then((r) => r.status);
check(badToken === 403, `a wrong token is refused (${badToken})`);
const rebinding = spawnSync('curl', ['-s', '-o', '/dev/null', '-w', '%{http_code}', '-H', 'Host: attacker.example', `${url}api/state`], { encoding: 'utf8' });
check(rebinding.stdout === '403' || rebinding.error, `another Host is refused (${rebinding.stdout})`);
const crossSite = await fetch(`${url}api/save`, { method: 'POST', headers: { origin: 'http://attacker.example', 'content-type': 'application/json' }, body: '{"landmarks": []}' }).then((r) => r.status);
check(crossSite === 403, `a POST from another origin is refused (${crossSite})`);
await page.close();
editor.child.kill('SIGINT');
let ended = await editor.exited;
check(ended.code === 0, `SIGINT stops the server cleanly (exit ${ended.code}, signal ${ended.signal})`);

// ---- 3. The automatic set, one landmark fixed by one drag and one save.
rmSync(savedPath);
editor = startEditor();
page = await openPage(await editor.url);
const before = await editorState(page);
// --like's landmarks file names the layout: the automatic set places those names.
check(before.landmarks.length === truth.landmarks.length, `the automatic set is shown to start from (${before.landmarks.length} landmarks)`);
const fix = before.landmarks.find((l) => l.name === 'l_knee_front') || before.landmarks[0];
p = await showPoint(page, fix.position);
await drag(page, [p.x, p.y], [p.x - 12, p.y], 4);
await save(page);
await page.screenshot({ path: path.join(out, '4-one-drag-fix.png') });
const after = JSON.parse(readFileSync(savedPath, 'utf8'));
const changed = after.landmarks.filter((l) => {
  const was = before.landmarks.find((b) => b.name === l.name);
  return !was || distance(was.position, l.position) > 1e-6;
}).map((l) => l.name);
check(after.landmarks.length === before.landmarks.length && changed.length === 1 && changed[0] === fix.name,
      `one drag and one save moved ${changed.join(', ') || 'nothing'} and kept the other ${after.landmarks.length - changed.length}`);
await page.close();
editor.child.kill('SIGINT');
ended = await editor.exited;
check(ended.code === 0, 'the second session stops cleanly too');
await browser.close();
console.log(`editor test: ${failures === 0 ? 'passed' : failures + ' failed'}; screenshots in ${out}`);
process.exit(failures === 0 ? 0 : 1);
