// End-to-end tests of the browser calculator in headless Chromium (Debian's package,
// driven by playwright-core), against the page that `cargo xtask www` built and that
// `cargo xtask test` serves on an ephemeral port. The numbers are compared with the
// CLI (`cablestab pose --json`, `cablestab study paper --json`).
//
// Environment: CABLESTAB_URL, CABLESTAB_CLI, CABLESTAB_SCREENSHOTS, CABLESTAB_CHROMIUM.

import { after, before, test } from 'node:test';
import assert from 'node:assert/strict';
import { execFileSync } from 'node:child_process';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { fileURLToPath } from 'node:url';
import { chromium } from 'playwright-core';

const URL_BASE = process.env.CABLESTAB_URL || 'http://127.0.0.1:8000/';
const CLI = process.env.CABLESTAB_CLI || 'target/release/cablestab';
const SHOTS = process.env.CABLESTAB_SCREENSHOTS || 'target/screenshots';
const CHROMIUM = process.env.CABLESTAB_CHROMIUM || '/usr/bin/chromium';
const WWW = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '../../target/www');

let context;
let page;
let userDir;
const problems = [];
const measured = {};

function cli(args) {
  return execFileSync(CLI, args, { encoding: 'utf8', stdio: ['ignore', 'pipe', 'pipe'] });
}

function cliError(args) {
  try {
    execFileSync(CLI, args, { encoding: 'utf8', stdio: ['ignore', 'pipe', 'pipe'] });
  } catch (e) {
    return String(e.stderr);
  }
  assert.fail(`cablestab ${args.join(' ')} did not fail`);
}

function closeRel(got, want, rel, what) {
  const scale = Math.max(Math.abs(want), 1e-300);
  assert.ok(Number.isFinite(got), `${what}: ${got}`);
  assert.ok(Math.abs(got - want) <= rel * scale || got === want, `${what}: page ${got} vs CLI ${want} (rel ${Math.abs(got - want) / scale})`);
}

function watch(p, label) {
  p.on('console', (m) => { if (m.type() === 'error' || m.type() === 'warning') problems.push(`${label} console.${m.type()}: ${m.text()}`); });
  p.on('pageerror', (e) => problems.push(`${label} page error: ${e.message}`));
  p.on('requestfailed', (r) => problems.push(`${label} request failed: ${r.url()} ${r.failure() && r.failure().errorText}`));
  p.on('response', (r) => { if (r.status() >= 400) problems.push(`${label} HTTP ${r.status()}: ${r.url()}`); });
}

async function ready(p) {
  await p.waitForFunction(() => window.cablestab && window.cablestab.ready && window.cablestab.timings.firstNumbers !== null, null, { timeout: 20000 });
}

async function shot(name) {
  await page.waitForTimeout(150);
  await page.screenshot({ path: path.join(SHOTS, `${name}.png`), fullPage: true });
}

const exported = (p, kind, format = 'json') => p.evaluate(([k, f]) => window.cablestab.export(k, f), [kind, format]);

async function fill(selector, value) {
  await page.fill(selector, String(value));
}

before(async () => {
  fs.mkdirSync(SHOTS, { recursive: true });
  userDir = fs.mkdtempSync(path.join(os.tmpdir(), 'cablestab-chromium-'));
  context = await chromium.launchPersistentContext(userDir, {
    executablePath: CHROMIUM,
    headless: true,
    args: ['--no-sandbox', '--disable-gpu', '--disable-background-networking', '--disable-component-update', '--disable-sync', '--no-first-run', '--disable-quic'],
    viewport: { width: 1500, height: 1000 },
  });
  page = context.pages()[0] || (await context.newPage());
  watch(page, 'page');
});

after(async () => {
  if (context) await context.close();
  if (userDir) fs.rmSync(userDir, { recursive: true, force: true });
  fs.writeFileSync(path.join(SHOTS, 'timings.json'), JSON.stringify(measured, null, 2));
  console.log('browser measurements:', JSON.stringify(measured));
});

test('the page loads with no console error and shows numbers within 1 s', async () => {
  await page.goto(URL_BASE, { waitUntil: 'domcontentloaded', timeout: 60000 });
  await ready(page);
  const t = await page.evaluate(() => window.cablestab.timings);
  measured.wasm_init_ms = t.load;
  measured.first_numbers_ms = t.firstNumbers;
  const wasm = fs.statSync(path.join(WWW, 'pkg/cablestab_wasm_bg.wasm')).size;
  measured.wasm_bytes = wasm;
  assert.ok(t.firstNumbers < 1000, `first numbers after ${t.firstNumbers} ms`);
  assert.ok(wasm <= 300 * 1024, `wasm module is ${wasm} bytes`);
  const cells = await page.$$eval('#cable-table td[data-value]', (tds) => tds.length);
  assert.equal(cells, 2 * 4 * 9);
  await shot('pose');
  assert.deepEqual(problems, []);
});

test('a pose typed into the form matches `cablestab pose --json`', async () => {
  const pose = { position: [61.3, 37.7, 8.25], velocity: [1.2, -0.7, 0.3], acceleration: [0.4, -0.25, 0.1], external_force: [5, -3, 2] };
  const names = ['position', 'velocity', 'acceleration', 'external_force'];
  for (const key of names) {
    for (const [k, axis] of ['x', 'y', 'z'].entries()) await fill(`#pose-${key}-${axis}`, pose[key][k]);
  }
  await page.waitForFunction((want) => {
    const text = window.cablestab.export('pose', 'json');
    const got = text && JSON.parse(text).catenary.pose;
    return got && Object.keys(want).every((k) => JSON.stringify(got[k]) === JSON.stringify(want[k]));
  }, pose, { timeout: 5000 });
  const both = JSON.parse(await exported(page, 'pose'));
  const flags = ['--x', '--y', '--z', '--vx', '--vy', '--vz', '--ax', '--ay', '--az', '--fex', '--fey', '--fez'];
  const values = names.flatMap((k) => pose[k]);
  for (const model of ['straight', 'catenary']) {
    const args = ['pose', ...flags.flatMap((f, i) => [f, String(values[i])]), '--model', model, '--json'];
    const want = JSON.parse(cli(args));
    const got = both[model];
    assert.ok(want.distribution && got.distribution, `${model} should be feasible here`);
    for (let i = 0; i < 4; i++) {
      for (const key of ['tension_effector', 'tension_pulley', 'horizontal_force', 'length', 'sag']) {
        closeRel(got.distribution.cables[i][key], want.distribution.cables[i][key], 1e-9, `${model} cable ${i + 1} ${key}`);
      }
    }
    for (const key of ['omega_s', 'velocity_factor', 'omega_d']) closeRel(got.stability[key], want.stability[key], 1e-9, `${model} ${key}`);
    // What is on screen carries the same numbers.
    const shown = await page.$eval(`[data-key="${model}.tension_effector.0"]`, (td) => Number(td.dataset.value));
    closeRel(shown, want.distribution.cables[0].tension_effector, 1e-9, `${model} T_P,1 on screen`);
    const omega = await page.$eval(`[data-key="${model}.omega_d"]`, (td) => Number(td.dataset.value));
    closeRel(omega, want.stability.omega_d, 1e-9, `${model} Omega_d on screen`);
  }
  // The 3D view orbits under the mouse.
  const image = () => page.$eval('#view3d', (c) => c.toDataURL());
  const before = await image();
  const box = await page.$eval('#view3d', (c) => { const r = c.getBoundingClientRect(); return [r.left + r.width / 2, r.top + r.height / 2]; });
  await page.mouse.move(box[0], box[1]);
  await page.mouse.down();
  await page.mouse.move(box[0] + 120, box[1] + 30, { steps: 5 });
  await page.mouse.up();
  assert.notEqual(await image(), before, 'dragging should orbit the 3D view');
  await page.dblclick('#view3d');
  assert.deepEqual(problems, []);
});

test('a bad value shows the core message beside the field and the page keeps working', async () => {
  const before = await exported(page, 'pose');
  await fill('[data-field="robot.tension_min"]', '-5');
  const slot = '[data-error="robot.tension_min"]';
  await page.waitForFunction((s) => document.querySelector(s).textContent.length > 0, slot);
  const message = await page.$eval(slot, (e) => e.textContent);
  fs.writeFileSync(path.join(os.tmpdir(), 'cablestab-bad-robot.json'), JSON.stringify({ tension_min: -5 }));
  const core = cliError(['pose', '--config', path.join(os.tmpdir(), 'cablestab-bad-robot.json'), '--x', '50', '--y', '45', '--z', '10']);
  assert.equal(message, 'robot.tension_min: must be positive, got -5');
  assert.ok(core.includes(message), `CLI says ${core}`);
  assert.ok(await page.$eval('[data-field="robot.tension_min"]', (e) => e.classList.contains('invalid')));
  await shot('bad-value');
  // The last good numbers stay on screen; fixing the value clears the message.
  assert.equal(await exported(page, 'pose'), before);
  await fill('[data-field="robot.tension_min"]', '10');
  await page.waitForFunction((s) => document.querySelector(s).textContent === '', slot);
  // A robot file with a typo: the core's message names the file and the field.
  const bad = path.join(os.tmpdir(), 'cablestab-typo-robot.json');
  fs.writeFileSync(bad, JSON.stringify({ end_effector_mas: 60 }));
  await page.setInputFiles('#robot-file', bad);
  await page.waitForFunction(() => document.querySelector('[data-error="robot"]').textContent.includes('unknown field'));
  const good = path.join(os.tmpdir(), 'cablestab-good-robot.json');
  fs.writeFileSync(good, JSON.stringify({ end_effector_mass: 50 }));
  await page.setInputFiles('#robot-file', good);
  await page.waitForFunction(() => !document.body.classList.contains('robot-invalid'));
  // A junk pose value: the core's message at the pose, then recovery.
  await fill('#pose-position-x', 'abc');
  await page.waitForFunction(() => document.querySelector('[data-error="pose.position"]').textContent.length > 0);
  const poseMessage = await page.$eval('[data-error="pose.position"]', (e) => e.textContent);
  assert.match(poseMessage, /^pose\.position\.x: must be a finite number/);
  await fill('#pose-position-x', '0');
  await fill('#pose-position-y', '0');
  await page.waitForFunction(() => document.querySelector('[data-error="pose.position"]').textContent.includes('directly under pulley 1'));
  await fill('#pose-position-y', '37.7');
  await fill('#pose-position-x', '61.3');
  await page.waitForFunction(() => document.querySelector('[data-error="pose.position"]').textContent === '');
  assert.equal(await exported(page, 'pose'), before);
  assert.deepEqual(problems, []);
});

test("the study's GRA table matches `cablestab study paper --json`, recomputes fast", async () => {
  await page.click('#tabs button[data-view="study"]');
  await page.waitForFunction(() => window.cablestab.results.study !== null, null, { timeout: 10000 });
  const want = JSON.parse(cli(['study', 'paper', '--json']));
  const table = JSON.parse(await exported(page, 'table4'));
  assert.equal(table.length, want.sensitivity.length);
  table.forEach((t, k) => {
    assert.equal(t.zeta, want.sensitivity[k].zeta);
    assert.deepEqual(t.factors, want.sensitivity[k].factors);
    assert.deepEqual(t.ranks, want.sensitivity[k].ranks);
    t.degrees.forEach((d, i) => closeRel(d, want.sensitivity[k].degrees[i], 1e-9, `zeta ${t.zeta} ${t.factors[i]}`));
  });
  const t3 = JSON.parse(await exported(page, 'table3'));
  t3.forEach((m, k) => { closeRel(m.max, want.tensions[k].max, 1e-9, `${m.model} max`); closeRel(m.min, want.tensions[k].min, 1e-9, `${m.model} min`); });
  // The zeta slider recomputes the bars from the series: at 0.6 they match the table.
  await page.$eval('#zeta', (e) => { e.value = '0.6'; e.dispatchEvent(new Event('input', { bubbles: true })); });
  const gra = JSON.parse(await exported(page, 'gra'));
  assert.equal(gra.zeta, 0.6);
  gra.degrees.forEach((d, i) => closeRel(d, want.sensitivity[1].degrees[i], 1e-9, `slider ${gra.factors[i]}`));
  await page.$eval('#zeta', (e) => { e.value = '0.5'; e.dispatchEvent(new Event('input', { bubbles: true })); });
  // A bad study value: the core's message, then recovery.
  await fill('#study-spiral-radius', 'x');
  await page.waitForFunction(() => document.querySelector('[data-error="study"]').textContent.length > 0);
  assert.match(await page.$eval('[data-error="study"]', (e) => e.textContent), /^spiral\.radius: must be a finite number/);
  assert.ok(await page.$eval('#study-spiral-radius', (e) => e.classList.contains('invalid')));
  await fill('#study-spiral-radius', '10');
  await page.waitForFunction(() => document.querySelector('[data-error="study"]').textContent === '');
  // Recompute after parameter changes.
  for (const a of [-0.21, -0.19, -0.2, -0.22, -0.2]) {
    const n = await page.evaluate(() => window.cablestab.timings.study.length);
    await fill('#study-spiral-acceleration', a);
    await page.waitForFunction((k) => window.cablestab.timings.study.length > k, n, { timeout: 10000 });
  }
  const t = await page.evaluate(() => window.cablestab.timings);
  const median = (xs) => [...xs].sort((p, q) => p - q)[Math.floor(xs.length / 2)];
  measured.study_compute_ms = t.study.slice(1);
  measured.study_compute_median_ms = median(t.study.slice(1));
  measured.study_render_median_ms = median(t.studyRender.slice(1));
  assert.ok(measured.study_compute_median_ms < 250, `study recompute ${measured.study_compute_median_ms} ms`);
  const [download] = await Promise.all([page.waitForEvent('download'), page.click('[data-export="study"][data-format="csv"]')]);
  const series = fs.readFileSync(await download.path(), 'utf8').trim().split('\n');
  assert.equal(series.length, 1002);
  assert.match(series[0], /^times,x,y,z,speed,omega_d11,omega_d12,omega_d21,omega_d22,epsilon,straight_T1/);
  await shot('study');
  assert.deepEqual(problems, []);
});

test('the workspace map finishes in the worker with the right cell count', async () => {
  await page.click('#tabs button[data-view="workspace"]');
  await page.waitForFunction(() => document.querySelector('#heatmap').dataset.state === 'running', null, { timeout: 5000 });
  // The page answers while the worker computes.
  const started = Date.now();
  await page.evaluate(() => new Promise((r) => requestAnimationFrame(() => r())));
  measured.frame_during_map_ms = Date.now() - started;
  await page.waitForFunction(() => document.querySelector('#heatmap').dataset.state === 'done', null, { timeout: 60000 });
  const cells = await page.$eval('#heatmap', (c) => Number(c.dataset.cells));
  const state = await page.evaluate(() => window.cablestab.state().workspace);
  assert.equal(cells, state.nx * state.ny);
  assert.equal(cells, 201 * 181);
  const feasible = await page.$eval('#heatmap', (c) => Number(c.dataset.feasible));
  assert.ok(feasible > 0 && feasible < cells, `feasible cells ${feasible}`);
  const t = await page.evaluate(() => window.cablestab.timings.workspace);
  measured.workspace_201x181_worker_ms = t.worker;
  measured.workspace_201x181_wall_ms = t.wall;
  assert.ok(t.worker < 6000, `the map took ${t.worker} ms in the worker`);
  assert.ok(measured.frame_during_map_ms < 500, `a frame took ${measured.frame_during_map_ms} ms during the map`);
  const csvText = await exported(page, 'workspace', 'csv');
  assert.equal(csvText.trim().split('\n').length, cells + 1);
  // The CSV button downloads the same text.
  const [download] = await Promise.all([page.waitForEvent('download'), page.click('[data-export="workspace"][data-format="csv"]')]);
  assert.equal(download.suggestedFilename(), 'cablestab-workspace.csv');
  assert.equal(fs.readFileSync(await download.path(), 'utf8'), csvText);
  await shot('workspace');
  // Clicking a cell opens it as a pose.
  const box = await page.$eval('#heatmap', (c) => { const r = c.getBoundingClientRect(); return [r.left, r.top, r.width, r.height]; });
  await page.mouse.click(box[0] + box[2] * 0.5, box[1] + box[3] * 0.5);
  await page.waitForFunction(() => window.cablestab.state().view === 'pose');
  const z = await page.$eval('#pose-position-z', (e) => Number(e.value));
  assert.equal(z, state.height);
  assert.deepEqual(problems, []);
});

test('the single-cable calculator gives the worked numbers', async () => {
  await page.click('#tabs button[data-view="cable"]');
  await page.waitForSelector('[data-key="cable.sag"]');
  const value = async (k) => page.$eval(`[data-key="cable.${k}"]`, (td) => Number(td.dataset.value));
  closeRel(await value('tension_pulley'), 824.031882, 1e-8, 'T_B');
  closeRel(await value('sag'), 2.906094, 1e-6, 'sag');
  // Given the length instead, the same cable comes back.
  await page.selectOption('#cable-given', 'length');
  await page.waitForFunction(() => window.cablestab.state().cable.given === 'length');
  closeRel(await value('horizontal_force'), 800, 1e-9, 'H from L');
  await shot('cable');
  assert.deepEqual(problems, []);
});

test('a link with state restores the same numbers', async () => {
  await page.click('#tabs button[data-view="pose"]');
  await fill('[data-field="robot.end_effector_mass"]', '62.5');
  await fill('#pose-position-z', '6.5');
  await page.selectOption('#view3d-model', 'straight');
  await page.waitForFunction(() => JSON.parse(window.cablestab.export('pose', 'json')).catenary.pose.position[2] === 6.5);
  await page.waitForFunction(() => location.hash.includes('62.5') && location.hash.includes('6.5') && location.hash.includes('model3d=straight'));
  const link = await page.evaluate(() => location.href);
  const original = await exported(page, 'pose');
  const robot = await exported(page, 'robot');
  const other = await context.newPage();
  watch(other, 'linked page');
  await other.goto(link, { waitUntil: 'domcontentloaded', timeout: 60000 });
  await ready(other);
  assert.equal(await exported(other, 'pose'), original);
  assert.equal(await exported(other, 'robot'), robot);
  assert.equal(await other.$eval('#view3d-model', (s) => s.value), 'straight');
  await other.screenshot({ path: path.join(SHOTS, 'linked-pose.png'), fullPage: true });
  // A study link keeps its parameters and slider.
  await other.click('#tabs button[data-view="study"]');
  await other.waitForFunction(() => window.cablestab.results.study !== null);
  await other.$eval('#zeta', (e) => { e.value = '0.7'; e.dispatchEvent(new Event('input', { bubbles: true })); });
  await other.fill('#study-duration', '8');
  await other.waitForFunction(() => location.hash.includes('duration') && location.hash.includes('zeta=0.7'));
  const studyLink = await other.evaluate(() => location.href);
  const gra = await exported(other, 'gra');
  await other.close();
  const third = await context.newPage();
  watch(third, 'study link');
  await third.goto(studyLink, { waitUntil: 'domcontentloaded', timeout: 60000 });
  await ready(third);
  await third.waitForFunction(() => window.cablestab.results.gra !== null);
  assert.equal(await exported(third, 'gra'), gra);
  await third.close();
  assert.deepEqual(problems, []);
});
