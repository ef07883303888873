// `topomap view` on large maps: how long the page takes to show a map, and how fast the linked
// cursor follows the pointer, in Debian's Chromium (headless, software WebGL: SwiftShader).
//
// Pairs: the generated torus grids of python_bench.py (a torus sampled on a 250 x 100 grid onto a
// bumpy torus on a grid shifted by half a cell: 25k + 25k vertices) and the same at 354 x 141
// (50k + 50k, about twice the meta-mesh). Each is mapped by `topomap map`, then `topomap view DIR`
// serves it and the page is opened. Measured:
//   load_s        navigation start -> the map fetched (binary arrays), its scene built, both panels
//                 rendered and their pick buffers read back: hovering works (the page's own clock)
//   domain_s      ... and the fundamental-domain panel drawn too (both cut disks, after the panels)
//   hover_hz      cursor updates per second while the pointer sweeps the source for 3 s
//   hover_ms      mean and max time of one update (locate, image on the other side, domain marker)
//   frame_hz      animation frames per second meanwhile
// Goals (issue 17): load <= 3 s for a 25k + 25k map, hovering >= 30 frames per second.
//
// Usage: node benchmarks/view_bench.mjs [--build build] [--csv view_bench.csv] [--quick]
import { spawn, spawnSync } from 'node:child_process';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';

const args = process.argv.slice(2);
const opt = (name, fallback) => (args.includes(name) ? args[args.indexOf(name) + 1] : fallback);
const build = path.resolve(opt('--build', path.join(path.dirname(new URL(import.meta.url).pathname), '..', 'build')));
const csvPath = opt('--csv', 'view_bench.csv');
const binary = path.join(build, 'topomap');
const { chromium } = await import(path.join(build, 'web', 'node_modules', 'playwright-core', 'index.mjs'));
const work = fs.mkdtempSync(path.join(os.tmpdir(), 'topomap_view_bench_'));

function torus(nu, nv, bumps, shift) {
  const lines = [`OFF`, `${nu * nv} ${2 * nu * nv} 0`];
  for (let i = 0; i < nu; ++i)
    for (let j = 0; j < nv; ++j) {
      const u = ((i + shift) * 2 * Math.PI) / nu, v = ((j + shift) * 2 * Math.PI) / nv;
      const r = 0.4 * (1 + bumps * Math.sin(5 * u) * Math.cos(3 * v));
      lines.push(`${(1 + r * Math.cos(v)) * Math.cos(u)} ${(1 + r * Math.cos(v)) * Math.sin(u)} ${r * Math.sin(v)}`);
    }
  for (let i = 0; i < nu; ++i)
    for (let j = 0; j < nv; ++j) {
      const a = i * nv + j, b = ((i + 1) % nu) * nv + j, c = ((i + 1) % nu) * nv + ((j + 1) % nv), d = i * nv + ((j + 1) % nv);
      lines.push(`3 ${a} ${b} ${c}`, `3 ${a} ${c} ${d}`);
    }
  return lines.join('\n') + '\n';
}

const pairs = args.includes('--quick') ? [['torus grid 25k+25k', 250, 100]] : [['torus grid 25k+25k', 250, 100], ['torus grid 50k+50k', 354, 141]];
const browser = await chromium.launch({ executablePath: process.env.CHROMIUM || '/usr/bin/chromium', args: ['--use-angle=swiftshader', '--enable-unsafe-swiftshader', '--ignore-gpu-blocklist'] });
const rows = [['pair', 'vertices', 'metamesh_vertices', 'metamesh_faces', 'bytes', 'map_s', 'load_s', 'domain_s', 'hover_hz', 'hover_ms_mean', 'hover_ms_max', 'frame_hz', 'load_goal_met', 'hover_goal_met']];
for (const [name, nu, nv] of pairs) {
  const a = path.join(work, `a_${nu}.off`), b = path.join(work, `b_${nu}.off`), dir = path.join(work, `map_${nu}`);
  fs.writeFileSync(a, torus(nu, nv, 0, 0));
  fs.writeFileSync(b, torus(nu, nv, 0.15, 0.5));
  const t0 = Date.now();
  const m = spawnSync(binary, ['map', a, b, '-o', dir], { encoding: 'utf8' });
  if (m.status !== 0) throw new Error(m.stderr);
  const mapSeconds = (Date.now() - t0) / 1000;
  const report = JSON.parse(fs.readFileSync(path.join(dir, 'report.json'), 'utf8'));
  const child = spawn(binary, ['view', dir], { stdio: ['ignore', 'pipe', 'inherit'] });
  const url = await new Promise((resolve) => {
    let out = '';
    child.stdout.on('data', (d) => {
      out += d;
      const u = out.match(/http:\/\/127\.0\.0\.1:\d+\//);
      if (u) resolve(u[0]);
    });
  });
  const bytes = Number((await fetch(url + 'api/metamesh.bin')).headers.get('content-length'));
  const page = await browser.newPage({ viewport: { width: 1400, height: 760 } });
  await page.goto(url);
  await page.waitForFunction(() => document.body.dataset.ready, null, { timeout: 120000 });
  const loaded = await page.evaluate(() => window.topomapView.stats());
  const box = await page.locator('#panel-source').boundingBox();
  const before = await page.evaluate(() => window.topomapView.stats());
  const start = Date.now();
  for (let k = 0; Date.now() - start < 3000; ++k)
    await page.mouse.move(box.x + box.width * (0.2 + 0.6 * ((k % 50) / 50)), box.y + box.height * (0.45 + 0.1 * ((k % 7) / 7)), { steps: 3 });
  const after = await page.evaluate(() => window.topomapView.stats());
  const seconds = (Date.now() - start) / 1000;
  const updates = after.hoverFrames - before.hoverFrames;
  const hoverHz = updates / seconds, frameHz = (after.frames - before.frames) / seconds;
  const msMean = (after.hoverMsTotal - before.hoverMsTotal) / updates;
  rows.push([name, `${report.source.vertices}+${report.target.vertices}`, report.metamesh.vertices, report.metamesh.faces, bytes, mapSeconds.toFixed(1),
             loaded.loadSeconds.toFixed(2), loaded.phases.domain.toFixed(2), hoverHz.toFixed(1), msMean.toFixed(2), after.hoverMsMax.toFixed(1), frameHz.toFixed(1),
             report.source.vertices <= 26000 ? loaded.loadSeconds <= 3 : '', hoverHz >= 30 && frameHz >= 30]);
  console.log(`${name}: phases ${JSON.stringify(loaded.phases)}`);
  await page.close();
  child.kill('SIGINT');
  await new Promise((ok) => child.on('exit', ok));
}
await browser.close();
fs.rmSync(work, { recursive: true, force: true });
const widths = rows[0].map((_, i) => Math.max(...rows.map((r) => String(r[i]).length)));
for (const r of rows) console.log(r.map((x, i) => String(x).padEnd(widths[i])).join('  '));
fs.writeFileSync(csvPath, rows.map((r) => r.join(',')).join('\n') + '\n');
console.log(`written to ${csvPath}`);
