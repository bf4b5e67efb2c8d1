// The built-in page in headless Chromium (Debian's chromium, driven by playwright-core), served
// by tauguard_viz during a real-time run of Experiment #2 (1 kHz, as a user watches it) (DDS domain 142): it connects over the
// Foxglove protocol, loads the URDF, draws the robot (a screenshot whose robot region is not
// background: coloured pixels, where background and grid are grey), the pair lines change as
// the right hand passes the left, and the plots update. The screenshot is kept:
// BUILD/tests/viz/page/page.png.
// Usage: node test_viz_page.js BUILD_DIR SOURCE_DIR WORK_DIR
'use strict';
const test = require('node:test');
const assert = require('node:assert/strict');
const fs = require('node:fs');
const path = require('node:path');
const { chromium } = require('playwright-core');
const { Processes, sceneQ0 } = require('./process_support.js');

const [bin, source, workRoot] = process.argv.slice(2);
const work = path.join(workRoot, 'page');
fs.rmSync(work, { recursive: true, force: true });
fs.mkdirSync(work, { recursive: true });
const kDomain = '142';
const kSteps = 6000;  // 6 s: 1 s still, the right hand over the left one and back (exp2)
const scene = path.join(source, 'config/scenes/exp2.yaml');
const urdf = path.join(source, 'config/robots/justin19.urdf');
const procs = new Processes(bin, work);
let browser, page, bridgeCode;
const samples = [];  // the page's counters over the run

async function waitFor(fn, what, timeoutMs = 120000) {
  const deadline = Date.now() + timeoutMs;
  for (;;) {
    const v = await page.evaluate(fn);
    if (v) return v;
    if (Date.now() > deadline) throw new Error(`page: ${what} not within ${timeoutMs} ms`);
    await new Promise((r) => setTimeout(r, 100));  // polling the page, not timing the system
  }
}

test.before(async () => {
  const viz = procs.start('viz', 'tauguard_viz', ['--port', '0', '--domain', kDomain,
    '--robot', 'justin19']);
  const port = (await procs.waitForOutput(viz, /listening on port (\d+)/))[1];
  browser = await chromium.launch({
    executablePath: process.env.TAUGUARD_CHROMIUM || '/usr/bin/chromium',
    args: ['--no-sandbox', '--use-angle=swiftshader', '--enable-unsafe-swiftshader'],
  });
  page = await browser.newPage({ viewport: { width: 1280, height: 720 } });
  page.on('console', (m) => { if (m.type() === 'error') fs.appendFileSync(path.join(work, 'console.log'), `${m.text()}\n`); });
  await page.goto(`http://127.0.0.1:${port}/`);
  await waitFor(() => window.tauguardViz && window.tauguardViz.connected && window.tauguardViz.robotLoaded, 'connect and load the URDF');
  procs.start('collision_server', 'tauguard_collision_server', ['--robot', 'justin19', '--domain', kDomain]);
  procs.start('controller', 'tauguard_controller', ['--robot', urdf, '--scene', scene,
    '--status-every', '1', '--domain', kDomain]);
  const bridge = procs.start('sim_bridge', 'tauguard_sim_bridge', ['--robot', urdf, '--q0',
    sceneQ0(scene), '--steps', String(kSteps), '--wait-subscribers', '3',
    '--domain', kDomain]);
  let done = false;
  bridge.exited.then((c) => { bridgeCode = c; done = true; });
  while (!done) {
    samples.push(await page.evaluate(() => {
      const v = window.tauguardViz;
      return { statuses: v.statuses, scenes: v.scenes, plotPoints: v.plotPoints };
    }));
    await new Promise((r) => setTimeout(r, 250));
  }
  // The page applies what it received (it works at most 10 times a second).
  await waitFor(() => window.tauguardViz.statuses === window.tauguardViz.statusesReceived,
    'apply every status received');
  await page.screenshot({ path: path.join(work, 'page.png'), timeout: 120000 });
});

test.after(async () => {
  if (browser) await browser.close();
  await procs.stopAll();
});

test('the run completed and the page saw it without errors', async () => {
  assert.equal(bridgeCode, 0, procs.log('sim_bridge'));
  const s = await page.evaluate(() => window.tauguardViz);
  assert.deepEqual(s.errors, []);
  assert.ok(s.connected);
  assert.equal(s.robotJoints > 19, true, `${s.robotJoints} URDF joints`);
});

test('the robot is drawn: the 3D view is not background where the robot stands', async () => {
  const png = await page.locator('#view canvas').screenshot({ timeout: 120000 });
  fs.writeFileSync(path.join(work, 'view.png'), png);
  const coloured = await page.evaluate(async (b64) => {
    const img = new Image();
    img.src = `data:image/png;base64,${b64}`;
    await img.decode();
    const c = document.createElement('canvas');
    c.width = img.width; c.height = img.height;
    const g = c.getContext('2d');
    g.drawImage(img, 0, 0);
    // The middle third of the view, where the camera looks at the robot.
    const x0 = Math.floor(img.width / 3), y0 = Math.floor(img.height / 4);
    const d = g.getImageData(x0, y0, Math.floor(img.width / 3), Math.floor(img.height / 2)).data;
    let n = 0;
    for (let i = 0; i < d.length; i += 4) {
      const [r, gg, bb] = [d[i], d[i + 1], d[i + 2]];
      if (Math.abs(r - gg) + Math.abs(gg - bb) + Math.abs(r - bb) > 60) ++n;  // grey: background, grid
    }
    return n / (d.length / 4);
  }, png.toString('base64'));
  assert.ok(coloured > 0.02, `${(100 * coloured).toFixed(2)} % coloured pixels in the robot region`);
});

test('volumes are drawn and the pair lines change as the hands approach', async () => {
  const s = await page.evaluate(() => window.tauguardViz);
  assert.ok(s.volumes > 10, `${s.volumes} volume primitives`);
  assert.ok(s.scenes >= 5, `${s.scenes} scene updates applied (${s.scenesReceived} received)`);
  const h = s.pairHistory;
  assert.ok(Math.max(...h) > 0, 'pair lines appear');
  // The right hand passes over the left one: the count of pairs in range changes.
  assert.ok(Math.max(...h) > Math.min(...h), `pair lines ${Math.min(...h)}..${Math.max(...h)}`);
});

test('the plots update during the run', async () => {
  const final = await page.evaluate(() => window.tauguardViz.plotPoints);
  const during = samples.map((x) => x.plotPoints);
  fs.writeFileSync(path.join(work, 'samples.json'), JSON.stringify(samples));
  assert.ok(final > 40, `${final} plot points`);
  // Updated as the statuses came, not once at the end (a loaded machine may look rarely).
  assert.ok(during.some((p) => p > 0 && p < final), `plot points during the run: ${during}, at the end ${final}`);
});
