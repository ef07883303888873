// `topomap view` end to end: the real command serving the page to Debian's Chromium (headless,
// driven by playwright-core from the build tree's npm packages).
//   node test_view_browser.mjs TOPOMAP_BINARY DATA_DIR EXTERNAL_DATA_DIR NODE_MODULES WORK_DIR
// Checks: the page loads with no console errors; the canvases are not blank; hovering the source
// marks the image on the target and in the polygon; the morph slider and the heat map redraw;
// changing tau recomputes a map with a different f*; picking two curves and saving gives a
// feature file that `topomap map --features` certifies; Ctrl-C stops the server, also while it
// computes; it listens on the loopback only; usage errors are one line. Exit 77 (skipped) only
// when Chromium is missing. Prints the hover rate and the load time it measured.
import { spawn, spawnSync } from 'node:child_process';
import fs from 'node:fs';
import net from 'node:net';
import os from 'node:os';
import path from 'node:path';
import assert from 'node:assert/strict';

const [binary, dataDir, externalDir, modules, work] = process.argv.slice(2);
const chromiumPath = process.env.CHROMIUM || '/usr/bin/chromium';
if (!fs.existsSync(chromiumPath)) {
  console.log(`SKIP: no Chromium at ${chromiumPath} (setup.sh installs Debian's chromium)`);
  process.exit(77);
}
const { chromium } = await import(path.join(modules, 'playwright-core', 'index.mjs'));
fs.rmSync(work, { recursive: true, force: true });
fs.mkdirSync(work, { recursive: true });

function run(args) {
  const r = spawnSync(binary, args, { encoding: 'utf8' });
  return { code: r.status, out: r.stdout, err: r.stderr };
}

// Servers still running when a check fails are killed on the way out.
const children = new Set();
process.on('exit', () => children.forEach((c) => c.kill('SIGKILL')));

// Starts `topomap view ARGS`, resolves once it printed its URL.
function startView(args) {
  return new Promise((resolve, reject) => {
    const child = spawn(binary, ['view', ...args], { stdio: ['ignore', 'pipe', 'pipe'] });
    children.add(child);
    child.on('exit', () => children.delete(child));
    let out = '', err = '';
    child.stdout.on('data', (d) => {
      out += d;
      const m = out.match(/http:\/\/127\.0\.0\.1:(\d+)\//);
      if (m) resolve({ child, url: m[0], port: Number(m[1]), output: () => out, errors: () => err });
    });
    child.stderr.on('data', (d) => (err += d));
    child.on('exit', (code) => reject(new Error(`topomap view exited with ${code}: ${err}`)));
  });
}

function stopView(view, timeoutMs = 10000) {
  return new Promise((resolve, reject) => {
    const timer = setTimeout(() => reject(new Error('topomap view did not stop on SIGINT')), timeoutMs);
    view.child.removeAllListeners('exit');
    view.child.on('exit', (code, signal) => {
      clearTimeout(timer);
      resolve({ code, signal });
    });
    view.child.kill('SIGINT');
  });
}

const browser = await chromium.launch({ executablePath: chromiumPath, args: ['--use-angle=swiftshader', '--enable-unsafe-swiftshader', '--ignore-gpu-blocklist'] });

async function openPage(url) {
  const page = await browser.newPage({ viewport: { width: 1400, height: 760 } });
  const problems = [];
  page.on('console', (m) => m.type() === 'error' && problems.push(`console: ${m.text()}`));
  page.on('pageerror', (e) => problems.push(`page error: ${e.message}`));
  await page.goto(url);
  await page.waitForFunction(() => document.body.dataset.ready, null, { timeout: 60000 });
  assert.equal(await page.evaluate(() => document.body.dataset.ready), 'true', await page.textContent('#status'));
  return { page, problems };
}

// Pixel variance and distinct colours of a canvas, or of the part of the 3-D canvas under a panel.
async function canvasStats(page, selector) {
  return page.evaluate((sel) => {
    const panel = sel.startsWith('#panel-') ? document.querySelector(sel) : null;
    const c = panel ? document.getElementById('gl') : document.querySelector(sel);
    const x = panel ? panel.offsetLeft : 0, w = panel ? panel.clientWidth : c.width, h = c.height;
    const copy = document.createElement('canvas');
    copy.width = w;
    copy.height = h;
    const ctx = copy.getContext('2d');
    ctx.drawImage(c, x, 0, w, h, 0, 0, w, h);
    const d = ctx.getImageData(0, 0, w, h).data;
    let sum = 0, sum2 = 0;
    const colours = new Set();
    for (let i = 0; i < d.length; i += 4) {
      const g = (d[i] + d[i + 1] + d[i + 2]) / 3;
      sum += g;
      sum2 += g * g;
      if (colours.size < 5000) colours.add((d[i] << 16) | (d[i + 1] << 8) | d[i + 2]);
    }
    const n = d.length / 4;
    return { variance: sum2 / n - (sum / n) ** 2, colours: colours.size, hash: sum };
  }, selector);
}

async function overlayInk(page, selector, x, y, r = 8) {
  return page.evaluate(
    ({ sel, x, y, r }) => {
      const c = document.querySelector(sel);
      const d = c.getContext('2d').getImageData(Math.max(0, Math.round(x - r)), Math.max(0, Math.round(y - r)), 2 * r, 2 * r).data;
      let ink = 0;
      for (let i = 3; i < d.length; i += 4) ink += d[i] > 0 ? 1 : 0;
      return ink;
    },
    { sel: selector, x, y, r },
  );
}

const report = {};

// Sets tau on the page, computes the map there (the server's first run) and returns its report.
async function recompute(page, rotate) {
  await page.locator('#rotate').fill(String(rotate));
  await page.locator('#compute').click();
  await page.waitForFunction(() => /map 1 loaded|error|failed/.test(document.getElementById('status').textContent), null, { timeout: 120000 });
  assert.equal(await page.textContent('#status'), 'map 1 loaded');
  return page.evaluate(() => window.topomapView.state().report);
}

// ---------------------------------------------------------------- a torus map
{
  const source = path.join(dataDir, 'torus.off'), target = path.join(dataDir, 'bumpy_torus.off');
  const dir = path.join(work, 'torus');
  assert.equal(run(['map', source, target, '-o', dir]).code, 0);
  const view = await startView([dir]);
  const { page, problems } = await openPage(view.url);
  const first = await page.evaluate(() => window.topomapView.state().report.homology_matrix_measured);
  report.load_seconds_torus = await page.evaluate(() => window.topomapView.stats().loadSeconds);

  for (const side of ['source', 'target']) {
    const s = await canvasStats(page, `#panel-${side}`);
    assert.ok(s.variance > 50 && s.colours > 20, `the ${side} canvas looks blank: ${JSON.stringify(s)}`);
  }
  const dom = await canvasStats(page, '#domain');
  assert.ok(dom.variance > 50, `the domain panel looks blank: ${JSON.stringify(dom)}`);

  // Hovering the source marks the image on the target (and in the polygon).
  const box = await page.locator('#panel-source').boundingBox();
  let cursor = null;
  for (let i = 0; i < 40 && !cursor?.image; ++i) {
    await page.mouse.move(box.x + box.width * (0.3 + 0.01 * i), box.y + box.height * (0.35 + 0.005 * i));
    await page.waitForTimeout(40);
    cursor = await page.evaluate(() => window.topomapView.cursor());
  }
  assert.ok(cursor?.image, 'hovering the source gave no image on the target');
  assert.equal(cursor.side, 0);
  assert.ok((await overlayInk(page, '#panel-target canvas.overlay', cursor.image.x, cursor.image.y)) > 10, 'no marker drawn at the image on the target');
  assert.ok(cursor.domain, 'no place in the polygon for the hovered point');

  // The hover rate while the pointer sweeps the source for two seconds.
  const before = await page.evaluate(() => window.topomapView.stats().hoverFrames);
  const t0 = Date.now();
  for (let k = 0; Date.now() - t0 < 2000; ++k)
    await page.mouse.move(box.x + box.width * (0.25 + 0.5 * ((k % 40) / 40)), box.y + box.height * 0.5, { steps: 4 });
  const stats = await page.evaluate(() => window.topomapView.stats());
  report.hover_updates_per_second = ((stats.hoverFrames - before) * 1000) / (Date.now() - t0);
  report.hover_ms_mean = stats.hoverMsTotal / stats.hoverFrames;
  report.hover_ms_max = stats.hoverMsMax;
  assert.ok(stats.hoverFrames - before > 10, 'the cursor did not follow the pointer');

  // The morph slider and the heat map redraw the target.
  const plain = await canvasStats(page, '#panel-target');
  await page.locator('#morph').fill('0.5');
  await page.waitForTimeout(200);
  assert.equal(await page.textContent('#target-label'), 'morph t = 0.50');
  const half = await canvasStats(page, '#panel-target');
  assert.ok(half.variance > 50 && half.hash !== plain.hash, 'the morph did not redraw');
  await page.locator('#morph').fill('0.25');  // (moved in place, not rebuilt)
  await page.waitForTimeout(200);
  assert.equal(await page.textContent('#target-label'), 'morph t = 0.25');
  const quarter = await canvasStats(page, '#panel-target');
  assert.ok(quarter.variance > 50 && quarter.hash !== half.hash, 'the morph did not move in place');
  await page.locator('#morph').fill('1');
  await page.locator('#layer-distortion').check();
  await page.waitForTimeout(200);
  const hot = await canvasStats(page, '#panel-target');
  assert.ok(hot.variance > 10 && hot.hash !== plain.hash, 'the heat map did not redraw');

  // Another class: tau = one quarter turn, recomputed by the server, reloaded, f* different.
  const second = await recompute(page, 1);
  assert.equal(second.rotate, 1);
  assert.equal(second.certificate.valid, true);
  assert.notDeepEqual(second.homology_matrix_measured, first);
  assert.ok(fs.existsSync(path.join(dir, 'view_runs', 'run_1', 'metamesh.ply')));
  assert.deepEqual(problems, []);
  await page.close();

  // Listening on the loopback only: another address of this machine refuses the connection.
  const other = Object.values(os.networkInterfaces()).flat().find((a) => a && a.family === 'IPv4' && !a.internal);
  if (other) {
    const reached = await new Promise((resolve) => {
      const s = net.connect({ host: other.address, port: view.port, timeout: 2000 });
      s.on('connect', () => (s.destroy(), resolve(true)));
      s.on('error', () => resolve(false));
      s.on('timeout', () => (s.destroy(), resolve(false)));
    });
    assert.equal(reached, false, `reachable on ${other.address}`);
  }

  // Ctrl-C while a map is being computed: the computation stops and so does the server.
  const started = await fetch(view.url + 'api/map', { method: 'POST', body: JSON.stringify({ rotate: 2 }) });
  assert.equal(started.status, 202);
  const t1 = Date.now();
  const stopped = await stopView(view);
  report.stop_seconds_while_computing = (Date.now() - t1) / 1000;
  assert.equal(stopped.code, 0, view.errors());
  assert.match(view.output(), /topomap view: stopped/);
}

// ---------------------------------------------------------------- a feature map turned
// A map made with a feature file: recomputing in another class keeps its features (":map").
{
  const dir = path.join(work, 'elk');
  assert.equal(run(['map', path.join(dataDir, 'torus.off'), path.join(externalDir, 'elk.off'), '--features', path.join(dataDir, 'features', 'torus_elk.json'), '-o', dir]).code, 0);
  const view = await startView([dir]);
  const { page, problems } = await openPage(view.url);
  assert.equal(await page.inputValue('#features-file'), ':map');
  const r = await recompute(page, 2);
  assert.equal(r.rotate, 2);
  assert.equal(r.feature_curves, 2);
  assert.equal(r.certificate.valid, true);
  assert.deepEqual(r.homology_matrix_measured, [[-1, 0], [0, -1]]);
  assert.deepEqual(problems, []);
  await page.close();
  assert.equal((await stopView(view)).code, 0);
}

// ---------------------------------------------------------------- picking features (genus 0)
{
  const source = path.join(externalDir, 'sphere966.off'), target = path.join(externalDir, 'cow.off');
  const dir = path.join(work, 'pick');
  const view = await startView([source, target, '-o', dir]);
  const { page, problems } = await openPage(view.url);
  assert.equal(await page.evaluate(() => window.topomapView.display()), 'inputs');
  await page.locator('#pick').check();

  // Two short curves far apart on each side, picked by clicking where their vertices show.
  const plan = [];
  for (const side of [0, 1]) {
    const vs = await page.evaluate((s) => window.topomapView.visibleVertices(s, 60), side);
    assert.ok(vs.length >= 8, `too few visible vertices on side ${side}`);
    const pos = await page.evaluate(({ s, vs }) => vs.map((v) => window.topomapView.position(s, v)), { s: side, vs });
    const d = (i, j) => Math.hypot(...[0, 1, 2].map((k) => pos[i][k] - pos[j][k]));
    const nearest = (i) => vs.map((_, j) => j).filter((j) => j !== i).sort((a, b) => d(i, a) - d(i, b))[0];
    const far = vs.map((_, j) => j).sort((a, b) => d(0, b) - d(0, a))[0];
    plan.push([[vs[0], vs[nearest(0)]], [vs[far], vs[nearest(far)]]]);
  }
  const click = async (side, v) => {
    const p = await page.evaluate(({ s, v }) => window.topomapView.screenOfVertex(s, v), { s: side, v });
    await page.mouse.click(p.x, p.y);
  };
  for (let c = 0; c < 2; ++c) {
    await page.locator('#curve-name').fill(`curve ${c + 1}`);
    await page.locator('#new-curve').click();
    for (const side of [0, 1]) for (const v of plan[side][c]) await click(side, v);
  }
  // Undo takes back the last pick only.
  const picked = await page.evaluate(() => window.topomapView.picked());
  await click(0, plan[0][0][0]);
  await page.locator('#undo').click();
  assert.deepEqual(await page.evaluate(() => window.topomapView.picked()), picked);

  assert.equal(picked.features.length, 2);
  const fileNumber = async (side, v) => page.evaluate(({ s, v }) => window.topomapView.fileVertex(s, v), { s: side, v });
  for (let c = 0; c < 2; ++c)
    for (const [side, key] of [[0, 'source'], [1, 'target']]) {
      const vs = picked.features[c][key].vertices;
      assert.ok(vs.length >= 2, `curve ${c + 1} has ${vs.length} ${key} vertices`);
      assert.equal(vs[0], await fileNumber(side, plan[side][c][0]));
      assert.equal(vs[vs.length - 1], await fileNumber(side, plan[side][c][1]));
    }
  await page.locator('#save-features').click();
  await page.waitForFunction(() => /saved|error/.test(document.getElementById('status').textContent));
  assert.equal(await page.textContent('#status'), 'saved features_1.json');
  assert.deepEqual(problems, []);
  await page.close();
  assert.equal((await stopView(view)).code, 0);

  const saved = path.join(dir, 'features_1.json');
  const mapped = run(['map', source, target, '--features', saved, '-o', path.join(dir, 'mapped')]);
  assert.equal(mapped.code, 0, mapped.err);
  assert.match(mapped.out, /certified, every feature aligned/);
  const rep = JSON.parse(fs.readFileSync(path.join(dir, 'mapped', 'report.json'), 'utf8'));
  assert.equal(rep.feature_curves, 2);
  assert.equal(rep.certificate.valid, true);
}

// ---------------------------------------------------------------- usage errors, one line each
for (const [args, code, says] of [
  [['view'], 2, /expects/],
  [['view', 'a', 'b', 'c'], 2, /expects/],
  [['view', path.join(work, 'missing')], 1, /no report\.json/],
  [['view', path.join(work, 'torus'), '--port', '70000'], 2, /port/],
  [['view', path.join(work, 'torus'), '-o', work], 2, /-o is for SOURCE TARGET/],
  [['view', path.join(dataDir, 'bad', 'garbage.off'), path.join(dataDir, 'torus.off'), '-o', path.join(work, 'bad')], 1, /garbage\.off/],
]) {
  const r = run(args);
  assert.equal(r.code, code, `${args.join(' ')}: ${r.err}`);
  assert.match(r.err, says);
  assert.ok(r.err.trim().split('\n').length <= 2, `more than one line (and a hint): ${r.err}`);
}

await browser.close();
console.log('measured: ' + JSON.stringify(report));
console.log('test_view_browser: all checks passed');
