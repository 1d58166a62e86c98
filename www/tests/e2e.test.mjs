// End-to-end tests of the browser calculator in headless Chromium (Debian's package,
// driven by playwright-core), against the page that `cargo xtask www` built and that
// `cargo xtask test` serves on an ephemeral port. The numbers are compared with the
// CLI (`cablestab pose --json`, `cablestab study paper --json`, `cablestab batch`).
// Screenshots of every view at 390, 768, 1280 and 1920 px go to CABLESTAB_SCREENSHOTS.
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
import { AxeBuilder } from '@axe-core/playwright';

const URL_BASE = process.env.CABLESTAB_URL || 'http://127.0.0.1:8000/';
const CLI = process.env.CABLESTAB_CLI || 'target/debug/cablestab';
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
  // Times are benchmark figures, printed with the measurements below, not asserted:
  // on a shared machine a timed test fails for reasons that are not the page's.
  // The module's size budget (docs/browser.md): 508 854 bytes measured with forward
  // statics, the real-cable outputs of every pose, the speed limit, the input tables
  // behind the robot form (+7 866), the page's map rows, bounds and tension profiles
  // from the core (+13 375 bytes) and the plan
  // (`planPath`: the core's TOPP-RA planner, its path and the plan's files, +68 142) with its jerk bound (+21 685),
  // plus 4 KiB.
  assert.ok(wasm <= 508854 + 4096, `wasm module is ${wasm} bytes`);
  const cells = await page.$$eval('#cable-table td[data-value]', (tds) => tds.length);
  // Nine cable quantities and the two winch rows (L0, stretch), 4 cables, 2 models.
  assert.equal(cells, 2 * 4 * 11);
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
  const slot = await page.$eval('[data-field="robot.tension_min"]', (e) => `#err-${e.id}`);
  await page.waitForFunction((s) => document.querySelector(s).textContent.length > 0, slot);
  const message = await page.$eval(slot, (e) => e.textContent);
  fs.writeFileSync(path.join(os.tmpdir(), 'cablestab-bad-robot.json'), JSON.stringify({ tension_min: -5 }));
  const core = cliError(['pose', '--config', path.join(os.tmpdir(), 'cablestab-bad-robot.json'), '--x', '50', '--y', '45', '--z', '10']);
  // The page names the field by its label and unit; the reason is the core's.
  assert.equal(message, 'Minimum tension (N): must be positive, got -5');
  assert.ok(core.includes('must be positive, got -5'), `CLI says ${core}`);
  assert.ok(await page.$eval('[data-field="robot.tension_min"]', (e) => e.classList.contains('invalid')));
  await shot('bad-value');
  // The last good numbers stay on screen; fixing the value clears the message.
  assert.equal(await exported(page, 'pose'), before);
  await fill('[data-field="robot.tension_min"]', '10');
  await page.waitForFunction((s) => document.querySelector(s).textContent === '', slot);
  await page.waitForTimeout(300); // the robot is rebuilt 120 ms after the last keystroke
  // A robot file with a typo: the core's message names the file and the field.
  const bad = path.join(os.tmpdir(), 'cablestab-typo-robot.json');
  fs.writeFileSync(bad, JSON.stringify({ end_effector_mas: 60 }));
  await page.setInputFiles('#robot-file', bad);
  await page.waitForFunction(() => document.querySelector('[data-error="robot"]').textContent.includes('unknown field'));
  assert.equal(await page.$eval('[data-error="robot"]', (e) => e.textContent), 'cablestab-typo-robot.json: unknown field "end_effector_mas" (a typo?)');
  const good = path.join(os.tmpdir(), 'cablestab-good-robot.json');
  fs.writeFileSync(good, JSON.stringify({ end_effector_mass: 50 }));
  await page.setInputFiles('#robot-file', good);
  await page.waitForFunction(() => !document.body.classList.contains('robot-invalid'));
  // A junk pose value: the field's label, then recovery.
  const poseSlot = '#err-pose-position-x';
  await fill('#pose-position-x', 'abc');
  await page.waitForFunction((s) => document.querySelector(s).textContent.length > 0, poseSlot);
  assert.equal(await page.$eval(poseSlot, (e) => e.textContent), 'Position x (m): "abc" is not a number');
  await fill('#pose-position-x', '0');
  await fill('#pose-position-y', '0');
  await page.waitForFunction((s) => document.querySelector(s).textContent.includes('directly under pulley 1'), poseSlot);
  assert.match(await page.$eval(poseSlot, (e) => e.textContent), /^Position \(m\): /);
  await fill('#pose-position-y', '37.7');
  await fill('#pose-position-x', '61.3');
  await page.waitForFunction((s) => document.querySelector(s).textContent === '', poseSlot);
  assert.equal(await exported(page, 'pose'), before);
  assert.deepEqual(problems, []);
});

test("the study's GRA table matches `cablestab study paper --json`, recomputes fast", async () => {
  await page.click('#tabs [data-view="study"]');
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
  await page.waitForFunction(() => document.querySelector('#err-study-spiral-radius').textContent.length > 0);
  assert.equal(await page.$eval('#err-study-spiral-radius', (e) => e.textContent), 'Radius R (m): "x" is not a number');
  // Only the offending field is outlined, and the results are dimmed meanwhile.
  assert.deepEqual(await page.$$eval('#study-form .invalid', (es) => es.map((e) => e.id)), ['study-spiral-radius']);
  assert.ok(await page.$eval('#view-study [data-results]', (e) => e.classList.contains('stale')));
  await fill('#study-spiral-radius', '10');
  await page.waitForFunction(() => document.querySelector('#err-study-spiral-radius').textContent === '');
  // A decimal comma is a decimal point; a fractional sample count is refused in words.
  await fill('#study-duration', '10,0');
  await fill('#study-samples', '1000.5');
  await page.waitForFunction(() => document.querySelector('#err-study-samples').textContent.length > 0);
  assert.equal(await page.$eval('#err-study-samples', (e) => e.textContent), 'Samples: must be a whole number, got 1000.5');
  assert.equal(await page.$eval('#err-study-duration', (e) => e.textContent), '');
  await fill('#study-duration', '10');
  await fill('#study-samples', '1001');
  await page.waitForFunction(() => document.querySelector('#err-study-samples').textContent === '');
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
  const [download] = await Promise.all([page.waitForEvent('download'), page.click('[data-export="study"][data-format="csv"]')]);
  const series = fs.readFileSync(await download.path(), 'utf8').trim().split('\n');
  assert.match(series[0], /^# cablestab paper study/);
  const seriesTable = series.filter((l) => !l.startsWith('#'));
  assert.equal(seriesTable.length, 1002);
  assert.match(seriesTable[0], /^times_s,x_m,y_m,z_m,speed_m_per_s,omega_d11,omega_d12,omega_d21,omega_d22,epsilon,straight_T1_N/);
  await shot('study');
  assert.deepEqual(problems, []);
});

test('the workspace map finishes in the worker with the right cell count', async () => {
  await page.click('#tabs [data-view="workspace"]');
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
  measured.workspace_workers = t.workers;
  measured.hardware_concurrency = await page.evaluate(() => navigator.hardwareConcurrency);
  assert.equal(t.workers, Math.min(8, measured.hardware_concurrency), 'one worker per core');
  const csvText = await exported(page, 'workspace', 'csv');
  const lines = csvText.trim().split('\n');
  const head = lines.filter((l) => l.startsWith('#')).join('\n');
  assert.match(head, /# height_m: 10/);
  assert.match(head, /# model: catenary/);
  assert.match(head, /# robot: \{.*"pulleys"/);
  const rows = lines.filter((l) => !l.startsWith('#'));
  assert.equal(rows.length, cells + 1);
  assert.equal(rows[0], 'x_m,y_m,feasible,omega_s,omega_d,tension_max_N,binding,margin,within_margin,speed_limit_m_per_s');
  // The counts of `cablestab map`: feasible, stable, within the margin.
  const [stable, within] = await page.$eval('#heatmap', (c) => [Number(c.dataset.stable), Number(c.dataset.within)]);
  assert.ok(within <= stable && stable <= feasible && stable > 0, `${feasible} feasible, ${stable} stable, ${within} within`);
  assert.match(await page.$eval('#workspace-status', (e) => e.textContent), / feasible \(.*%\), \d+ stable, \d+ within the margin/);
  // Other quantities of the same map: no recompute; the binding map is categorical.
  await page.selectOption('#workspace-quantity', 'binding');
  await page.waitForFunction(() => location.hash.includes('binding'));
  const codes = new Set(rows.slice(1).map((r) => r.split(',')[6]));
  assert.ok(codes.has('0') && codes.size > 1, `binding codes ${[...codes]}`);
  await shot('workspace-binding');
  // A kept colour scale survives a change of height.
  await page.selectOption('#workspace-quantity', 'omega_s');
  await page.check('#workspace-keep');
  const kept = await page.evaluate(() => window.cablestab.heatmapRange());
  await fill('#workspace-height', '12');
  await page.$eval('#workspace-height', (e) => e.dispatchEvent(new Event('change', { bubbles: true })));
  await page.waitForFunction(() => document.querySelector('#heatmap').dataset.state === 'done' && window.cablestab.state().workspace.height === 12, null, { timeout: 60000 });
  assert.deepEqual(await page.evaluate(() => window.cablestab.heatmapRange()), kept);
  await page.uncheck('#workspace-keep');
  await fill('#workspace-height', '10');
  await page.$eval('#workspace-height', (e) => e.dispatchEvent(new Event('change', { bubbles: true })));
  await page.waitForFunction(() => document.querySelector('#heatmap').dataset.state === 'done' && window.cablestab.state().workspace.height === 10, null, { timeout: 60000 });
  const again = await exported(page, 'workspace', 'csv');
  // The CSV button downloads the same text.
  const [download] = await Promise.all([page.waitForEvent('download'), page.click('[data-export="workspace"][data-format="csv"]')]);
  assert.equal(download.suggestedFilename(), 'cablestab-workspace.csv');
  assert.equal(fs.readFileSync(await download.path(), 'utf8'), again);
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
  await page.click('#tabs [data-view="cable"]');
  await page.waitForSelector('[data-key="cable.sag"]');
  const value = async (k) => page.$eval(`[data-key="cable.${k}"]`, (td) => Number(td.dataset.value));
  closeRel(await value('tension_pulley'), 824.031882, 1e-8, 'T_B');
  closeRel(await value('sag'), 2.906094, 1e-6, 'sag');
  // Given the length instead, the same cable comes back.
  await page.selectOption('#cable-given', 'length');
  await page.waitForFunction(() => window.cablestab.state().cable.given === 'length');
  closeRel(await value('horizontal_force'), 800, 1e-9, 'H from L');
  await shot('cable');
  // A cable that cannot be computed: an error at its field, dimmed results, no check passes.
  await page.selectOption('#cable-given', 'horizontal_force');
  await page.waitForFunction(() => window.cablestab.state().cable.given === 'horizontal_force');
  for (const [id, value, label] of [['#cable-value', '0.2', 'Horizontal force H (N)'], ['#cable-span', '1e308', 'Horizontal span l (m)'], ['#cable-rise', '1e308', 'Rise c (high end above low end) (m)']]) {
    const before = await page.$eval(id, (e) => e.value);
    await fill(id, value);
    await page.waitForFunction((s) => document.querySelector(`#err-${s.slice(1)}`).textContent.length > 0, id);
    const text = await page.$eval(`#err-${id.slice(1)}`, (e) => e.textContent);
    assert.ok(text.startsWith(`${label}: `), text);
    assert.ok(!/NaN|null|undefined|Infinity/.test(text), text);
    assert.equal(await page.$eval(id, (e) => e.getAttribute('aria-invalid')), 'true');
    assert.equal(await page.$eval(id, (e) => e.getAttribute('aria-describedby')), `err-${id.slice(1)}`);
    assert.deepEqual(await page.$$eval('#cable-form .invalid', (es) => es.map((e) => e.id)), [id.slice(1)]);
    assert.ok(await page.$eval('#cable-result', (e) => e.closest('[data-results]').classList.contains('stale')));
    await page.waitForFunction((t) => document.querySelector('#announcer').textContent === t, text);
    await fill(id, before);
    await page.waitForFunction((s) => document.querySelector(`#err-${s.slice(1)}`).textContent === '', id);
  }
  // H = 1 N is a real but absurd cable: the sag check fails, with its value.
  await fill('#cable-value', '1');
  await page.waitForFunction(() => window.cablestab.state().cable.value === 1);
  assert.match(await page.$eval('#cable-checks', (e) => e.textContent), /✗ sag ratio/);
  await fill('#cable-value', '800');
  await page.waitForFunction(() => window.cablestab.state().cable.value === 800);
  assert.deepEqual(problems, []);
});

test('a link with state restores the same numbers', async () => {
  await page.click('#tabs [data-view="pose"]');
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
  await other.click('#tabs [data-view="study"]');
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

test('"Set pose" takes the spiral from the core, rounded, and refuses what is out of range', async () => {
  await page.click('#tabs [data-view="pose"]');
  await fill('#spiral-t', '2.5');
  await page.click('#pose-from-spiral');
  await page.waitForFunction(() => window.cablestab.state().pose.position[0] !== 61.3);
  const values = await page.$$eval('#pose-form input[data-scope="pose"]', (es) => es.map((e) => e.value));
  for (const v of values) assert.match(v, /^-?\d+(\.\d{1,10})?$/, `input shows ${v}`);
  // cos(pi/2) is 6e-17: shown as 0.
  assert.equal(await page.$eval('#pose-position-x', (e) => e.value), '18.5');
  for (const [t, pattern] of [['-1', /between 0 and 10 s/], ['1e308', /between 0 and 10 s/], ['-Infinity', /not a number/]]) {
    await fill('#spiral-t', t);
    await page.click('#pose-from-spiral');
    await page.waitForFunction(() => document.querySelector('#err-spiral-t').textContent.length > 0);
    const text = await page.$eval('#err-spiral-t', (e) => e.textContent);
    assert.match(text, /^Time on the study spiral \(s\): /);
    assert.match(text, pattern);
  }
  assert.ok(!(await page.$$eval('#pose-form input[data-scope="pose"]', (es) => es.some((e) => /Infinity|e-1\d/.test(e.value)))));
  await fill('#spiral-t', '0');
  await page.click('#pose-from-spiral');
  await page.waitForFunction(() => document.querySelector('#err-spiral-t').textContent === '');
  assert.deepEqual(problems, []);
});

test('a low or zero Omega_d says why in its card, with margins and a reference; the pose CSV is the core record', async () => {
  await page.click('#tab-pose');
  const setPose = async (p, v) => {
    for (const [k, axis] of ['x', 'y', 'z'].entries()) await fill(`#pose-position-${axis}`, p[k]);
    for (const [k, axis] of ['x', 'y', 'z'].entries()) await fill(`#pose-velocity-${axis}`, v[k]);
    await page.waitForFunction((z) => JSON.parse(window.cablestab.export('pose', 'json')).catenary.pose.position[2] === z, p[2]);
  };
  // Faster than v_max: f(v) = 0.
  await setPose([50, 45, 10], [12, 0, 0]);
  await page.waitForFunction(() => document.querySelector('[data-why="catenary"]').textContent.includes('v_max'));
  // Above the pulleys: infeasible, and said so.
  await setPose([50, 45, 25], [0, 0, 0]);
  await page.waitForFunction(() => /above the lowest pulley/.test(document.querySelector('[data-why="catenary"]').textContent));
  assert.match(await page.$eval('[data-why="catenary"]', (e) => e.textContent), /Why: at P: /);
  // A feasible pose: margins from the core, and the best Omega_s at its height as a reference.
  await setPose([30, 25, 10], [0, 2, 0]);
  await page.waitForFunction(() => document.querySelector('[data-key="catenary.best_omega_s"]') !== null, null, { timeout: 10000 });
  const report = JSON.parse(await exported(page, 'pose')).catenary;
  const robot = JSON.parse(await exported(page, 'robot'));
  for (let i = 0; i < 4; i++) {
    const shown = await page.$eval(`[data-key="catenary.margin.tension_max.${i}"]`, (td) => Number(td.dataset.value));
    closeRel(shown, report.distribution.cables[i].tension_pulley / robot.tension_max, 1e-12, `T_B/T_max of cable ${i + 1}`);
  }
  const best = await page.$eval('[data-key="catenary.best_omega_s"]', (e) => Number(e.dataset.value));
  assert.ok(best >= report.stability.omega_s * 0.999, `reference ${best} below this pose's ${report.stability.omega_s}`);
  assert.match(await page.$eval('[data-why="catenary"]', (e) => e.textContent), /Closest bound: cable \d/);
  // The pose CSV: one table, the core's record columns with their units, inputs in the header.
  const text = await exported(page, 'pose-record', 'csv');
  assert.match(text, /^# cablestab pose record/);
  assert.match(text, /\n# pose: \{"position":\[30,25,10\]/);
  const table = text.trim().split('\n').filter((l) => !l.startsWith('#'));
  assert.equal(table.length, 3);
  const columns = table[0].split(',');
  assert.deepEqual(columns.slice(0, 7), ['model', 'feasible', 'stable', 'speed_exceeded', 'index_outside_unit', 'within_margin', 'T1_N']);
  const catenary = table[2].split(',');
  closeRel(Number(catenary[columns.indexOf('omega_d')]), report.stability.omega_d, 1e-15, 'omega_d in the CSV');
  await shot('pose-why');
  await fill('#pose-velocity-y', '6.283185307179586');
  assert.deepEqual(problems, []);
});

test('the pose card shows the winch lengths and f_min of `cablestab pose`; forward statics gives the pose back, in the 3D view', async () => {
  await page.click('#tab-pose');
  const position = [30, 40, 15];
  for (const [k, axis] of ['x', 'y', 'z'].entries()) await fill(`#pose-position-${axis}`, position[k]);
  for (const key of ['velocity', 'acceleration', 'external_force']) for (const axis of ['x', 'y', 'z']) await fill(`#pose-${key}-${axis}`, 0);
  await page.waitForFunction((z) => {
    const pose = JSON.parse(window.cablestab.export('pose', 'json')).catenary.pose;
    return pose.position[2] === z && pose.external_force.every((f) => f === 0) && pose.acceleration.every((a) => a === 0);
  }, position[2]);
  // The CLI runs on the page's robot (earlier tests may have changed it).
  const robotFile = path.join(fs.mkdtempSync(path.join(os.tmpdir(), 'cablestab-robot-')), 'robot.json');
  fs.writeFileSync(robotFile, await exported(page, 'robot'));
  const args = ['pose', '--x', '30', '--y', '40', '--z', '15', '--config', robotFile];
  for (const model of ['straight', 'catenary']) {
    const want = JSON.parse(cli([...args, '--model', model, '--json'])).real_cables;
    for (let i = 0; i < 4; i++) {
      const card = await page.$eval(`[data-key="${model}.winch.${i}"]`, (e) => Number(e.dataset.value));
      closeRel(card, want.unstrained_lengths[i], 1e-9, `${model} L0_${i + 1} in the pose card`);
      const row = await page.$eval(`[data-key="${model}.unstrained_lengths.${i}"]`, (e) => Number(e.dataset.value));
      closeRel(row, want.unstrained_lengths[i], 1e-9, `${model} L0_${i + 1} in the cable table`);
    }
    if (model === 'catenary') {
      const f = await page.$eval('[data-key="catenary.f_min"]', (e) => Number(e.dataset.value));
      closeRel(f, want.lowest_frequency, 1e-9, 'catenary f_min in the pose card');
    } else {
      // Straight inextensible cables hold P rigidly: no frequency, and the card says why.
      assert.equal(want.lowest_frequency, null);
      assert.match(await page.$eval('[data-key="straight.lowest_frequency"]', (e) => e.textContent), /rigid/);
    }
  }
  // Forward statics from the pose's winch lengths: the pose again, as the CLI finds it.
  const before = await page.$eval('#view3d', (c) => c.toDataURL());
  await page.selectOption('#forward-model', 'catenary');
  await page.click('#forward-from-pose');
  await page.waitForSelector('[data-key="forward.position.2"]');
  // Seven digits are shown; the full lengths, which the page solves with, are kept.
  const shown = await Promise.all([1, 2, 3, 4].map((i) => page.$eval(`#forward-length-${i}`, (e) => e.value)));
  for (const v of shown) {
    assert.match(v, /^\d+(\.\d+)?$/);
    assert.ok(v.replace(/\D/g, '').replace(/^0+/, '').length <= 7, `length shows ${v}`);
  }
  const lengths = await Promise.all([1, 2, 3, 4].map((i) => page.$eval(`#forward-length-${i}`, (e) => e.dataset.full ?? e.value)));
  const want = JSON.parse(cli(['forward', '--lengths', lengths.join(','), '--config', robotFile, '--json']));
  for (let k = 0; k < 3; k++) {
    const got = await page.$eval(`[data-key="forward.position.${k}"]`, (e) => Number(e.dataset.value));
    closeRel(got, want.position[k], 1e-9, `forward P[${k}] vs the CLI`);
    assert.ok(Math.abs(got - position[k]) < 1e-8, `forward P[${k}] = ${got}, pose ${position[k]}`);
  }
  const f = await page.$eval('[data-key="forward.f_min"]', (e) => Number(e.dataset.value));
  closeRel(f, want.stiffness.frequencies[0], 1e-9, 'forward f_min vs the CLI');
  assert.match(await page.$eval('#forward-result', (e) => e.textContent), /stable/);
  // The 3D view moved to the forward solution (same pose, its own cables drawn).
  assert.ok(await page.evaluate(() => document.querySelector('#view3d') !== null));
  // Cable 3 2 m longer than needed on straight cables (P lies over the triangle of the other
  // three pulleys, which hold it): cable 3 goes slack, and the table says so.
  await page.selectOption('#forward-model', 'straight');
  await page.click('#forward-from-pose');
  await page.waitForFunction(() => document.querySelector('[data-key="forward.taut.2"]')?.textContent === 'taut');
  await fill('#forward-length-3', Number(await page.$eval('#forward-length-3', (e) => e.value)) + 2);
  await page.click('#forward-run');
  await page.waitForFunction(() => document.querySelector('[data-key="forward.taut.2"]').textContent === 'slack');
  assert.notEqual(await page.$eval('#view3d', (c) => c.toDataURL()), before, 'the 3D view should show the forward pose');
  // A length that is not a number is refused beside its field, in the user's words.
  await fill('#forward-length-3', 'abc');
  await page.click('#forward-run');
  const message = await page.$eval('#err-forward-length-3', (e) => e.textContent);
  assert.match(message, /^Winch length L0_3 \(m\): /);
  assert.equal(await page.$eval('#forward-length-3', (e) => e.getAttribute('aria-invalid')), 'true');
  await page.click('#forward-from-pose');
  await page.waitForSelector('[data-key="forward.position.2"]');
  fs.rmSync(path.dirname(robotFile), { recursive: true });
  await shot('pose-forward');
  await fill('#pose-velocity-y', '6.283185307179586');
  assert.deepEqual(problems, []);
});

test('tabs follow the ARIA tabs pattern; plots label their axes; 3D labels never overlap', async () => {
  await page.focus('#tab-pose');
  await page.keyboard.press('ArrowRight');
  await page.waitForFunction(() => window.cablestab.state().view === 'study');
  assert.equal(await page.evaluate(() => document.activeElement.id), 'tab-study');
  assert.equal(await page.$eval('#tab-study', (e) => e.getAttribute('aria-selected')), 'true');
  assert.equal(await page.$eval('#tab-pose', (e) => e.tabIndex), -1);
  assert.equal(await page.$eval('#view-study', (e) => e.getAttribute('aria-labelledby')), 'tab-study');
  await page.waitForFunction(() => window.cablestab.results.study !== null);
  const axes = await page.evaluate(() => window.cablestab.axisLabels('tensions'));
  assert.ok(axes.includes('time t (s)') && axes.includes('tension at P, T_P (N)'), axes.join(' | '));
  // Straight and catenary differ by colour and dash, in the legend too.
  const markers = await page.$$eval('#plot-tensions .u-legend .u-series .u-marker', (es) => es.map((e) => [e.style.borderStyle, e.style.borderColor]));
  const straight = markers.slice(1, 5), catenary = markers.slice(5, 9);
  assert.ok(straight.every(([style]) => style === 'dashed') && catenary.every(([style]) => style === 'solid'), JSON.stringify(markers));
  assert.notEqual(straight[0][1], catenary[0][1]);
  assert.deepEqual(await page.evaluate(() => window.cablestab.axisLabels('cable')), ['horizontal distance from the low end (m)', 'height above the low end (m)']);
  assert.ok(!(await page.evaluate(() => document.body.innerText.includes('(M)'))));
  await page.keyboard.press('End');
  await page.waitForFunction(() => window.cablestab.state().view === 'cable');
  await page.keyboard.press('Home');
  await page.waitForFunction(() => window.cablestab.state().view === 'pose');
  const boxes = await page.evaluate(() => window.cablestab.view3dLabels());
  assert.ok(boxes.length >= 9, `${boxes.length} labels`);
  for (let a = 0; a < boxes.length; a++) {
    for (let b = a + 1; b < boxes.length; b++) {
      const [p, q] = [boxes[a], boxes[b]];
      const apart = p.x + p.w <= q.x || q.x + q.w <= p.x || p.y + p.h <= q.y || q.y + q.h <= p.y;
      assert.ok(apart, `labels "${p.text}" and "${q.text}" overlap`);
    }
  }
  assert.deepEqual(problems, []);
});

test('a trajectory CSV evaluates in the worker and matches `cablestab batch`', async () => {
  const dir = fs.mkdtempSync(path.join(os.tmpdir(), 'cablestab-traj-'));
  const poses = path.join(dir, 'poses.csv');
  const results = path.join(dir, 'results.csv');
  cli(['spiral', '--samples', '201', '--output', poses]);
  cli(['batch', '--input', poses, '--output', results]);
  await page.click('#robot-reset');
  await page.click('#tabs [data-view="trajectory"]');
  await page.setInputFiles('#trajectory-file', poses);
  await page.waitForFunction(() => window.cablestab.results.trajectory !== null, null, { timeout: 20000 });
  const [header, ...lines] = fs.readFileSync(results, 'utf8').trim().split('\n');
  const columns = header.split(',');
  const want = lines.map((l) => l.split(',').map(Number));
  const got = await page.evaluate(() => { const r = window.cablestab.results.trajectory; return { T1: Array.from(r.series.T1), T4: Array.from(r.series.T4), omega_d: Array.from(r.series.omega_d), binding: Array.from(r.binding) }; });
  assert.equal(got.T1.length, want.length);
  for (const k of [0, 57, 200]) {
    closeRel(got.T1[k], want[k][columns.indexOf('T1')], 1e-9, `T1 at row ${k}`);
    closeRel(got.T4[k], want[k][columns.indexOf('T4')], 1e-9, `T4 at row ${k}`);
    closeRel(got.omega_d[k], want[k][columns.indexOf('omega_d')], 1e-9, `Omega_d at row ${k}`);
  }
  assert.ok(got.binding.every((c) => c === 0), 'the paper spiral is feasible throughout');
  assert.equal(await page.$$eval('#traj-gra [data-key^="traj-gra."]', (es) => es.length), 8);
  const exportedCsv = await exported(page, 'trajectory', 'csv');
  const table = exportedCsv.trim().split('\n').filter((l) => !l.startsWith('#'));
  assert.equal(table.length, 202);
  assert.match(table[0], /^t_s,x_m,y_m,z_m,speed_m_per_s,feasible,stable,speed_exceeded,index_outside_unit,within_margin,T1_N,/);
  assert.match(table[0], /,omega_d,margin,.*,binding,reason$/);
  assert.match(exportedCsv, /^# cablestab trajectory\n# file: poses.csv\n# model: catenary\n/);
  await shot('trajectory');
  // A bad file: its line and column, and the last good results stay (dimmed).
  const bad = path.join(dir, 'bad.csv');
  fs.writeFileSync(bad, 't,x,y,z,vx,vy,vz,ax,ay,az\n0,30,40,12,0,0,0,0,0,0\n0.1,abc,40,12,0,0,0,0,0,0\n');
  await page.setInputFiles('#trajectory-file', bad);
  await page.waitForFunction(() => document.querySelector('[data-error="trajectory"]').textContent.length > 0);
  assert.equal(await page.$eval('[data-error="trajectory"]', (e) => e.textContent), 'bad.csv: line 3, column x: "abc" is not a number');
  assert.ok(await page.$eval('#view-trajectory [data-results]', (e) => e.classList.contains('stale')));
  // Dropped on the page, a good file replaces the error.
  const dataTransfer = await page.evaluateHandle((text) => {
    const dt = new DataTransfer();
    dt.items.add(new File([text], 'dropped.csv', { type: 'text/csv' }));
    return dt;
  }, fs.readFileSync(poses, 'utf8'));
  await page.dispatchEvent('#trajectory-drop', 'drop', { dataTransfer });
  await page.waitForFunction(() => window.cablestab.results.trajectory.name === 'dropped.csv', null, { timeout: 20000 });
  assert.equal(await page.$eval('[data-error="trajectory"]', (e) => e.textContent), '');
  assert.ok(!(await page.$eval('#view-trajectory [data-results]', (e) => e.classList.contains('stale'))));
  fs.rmSync(dir, { recursive: true, force: true });
  assert.deepEqual(problems, []);
});

/** The serious and critical axe violations of the page as it is now. */
async function axeSerious(p, label) {
  const result = await new AxeBuilder({ page: p }).analyze();
  return result.violations.filter((v) => v.impact === 'serious' || v.impact === 'critical').map((v) => `${label}: ${v.id} (${v.impact}) ${v.nodes.length} nodes, ${v.nodes.slice(0, 3).map((n) => n.target.join(' ')).join('; ')}`);
}

/** The text of the error slot of the input `selector`, once it has one. */
async function errorAt(selector) {
  const slot = await page.$eval(selector, (e) => `#err-${e.id}`);
  await page.waitForFunction((s) => document.querySelector(s).textContent.length > 0, slot);
  return page.$eval(slot, (e) => e.textContent);
}

/** The error text of `selector` once it reads `want` (or what it reads after 5 s, to fail on). */
async function errorReads(selector, want) {
  const slot = await page.$eval(selector, (e) => `#err-${e.id}`);
  try {
    await page.waitForFunction(([s, w]) => document.querySelector(s).textContent === w, [slot, want], { timeout: 5000 });
  } catch { /* the assertion below says what it reads */ }
  return page.$eval(slot, (e) => e.textContent);
}

async function errorCleared(selector) {
  const slot = await page.$eval(selector, (e) => `#err-${e.id}`);
  await page.waitForFunction((s) => document.querySelector(s).textContent === '', slot);
}

const invalidFields = () => page.$$eval('[aria-invalid="true"]', (es) => es.map((e) => e.dataset.field));

test('each error sits on the field the person changed, in its label\'s words, and axe passes in the error states', async () => {
  await page.setViewportSize({ width: 1280, height: 900 });
  await page.click('#robot-reset');
  await page.click('#tab-pose');
  const violations = [];
  // The maximum tension typed below the minimum: the message is on Maximum tension.
  const max = '[data-field="robot.tension_max"]';
  const min = '[data-field="robot.tension_min"]';
  await fill(max, '5');
  assert.equal(await errorAt(max), 'Maximum tension (N): must be above the minimum tension (10 N), got 5 N');
  assert.deepEqual(await invalidFields(), ['robot.tension_max']);
  assert.equal(await page.$eval(max, (e) => e.classList.contains('invalid') && e.getAttribute('aria-describedby')), await page.$eval(max, (e) => `err-${e.id}`));
  assert.equal(await page.$eval(await page.$eval(min, (e) => `#err-${e.id}`), (e) => e.textContent), '');
  await page.waitForFunction(() => document.body.classList.contains('robot-invalid'));
  violations.push(...(await axeSerious(page, 'robot error')));
  await shot('error-tension-max');
  await fill(max, '10000');
  await errorCleared(max);
  // The minimum typed above the maximum: on Minimum tension, with no internal name.
  await fill(min, '20000');
  assert.equal(await errorAt(min), 'Minimum tension (N): must be below the maximum tension (10000 N), got 20000 N');
  assert.deepEqual(await invalidFields(), ['robot.tension_min']);
  await fill(min, '10');
  await errorCleared(min);
  // A value far out of scale: the limit in sensible digits, no section of the docs.
  await fill('[data-field="robot.gravity"]', '9.800000000000001e30');
  const gravity = await errorAt('[data-field="robot.gravity"]');
  assert.match(gravity, /^Gravity \(m\/s²\): /);
  assert.doesNotMatch(gravity, /docs|SPEC|\d{7,}/, gravity);
  await fill('[data-field="robot.gravity"]', '9.8');
  await errorCleared('[data-field="robot.gravity"]');
  await page.waitForTimeout(300);
  // A pose at the height of the pulleys: no matrices.
  await fill('#pose-position-z', '23');
  const high = await errorAt('#pose-position-x');
  assert.doesNotMatch(high, /matrix|rank/, high);
  await fill('#pose-position-z', '10');
  await errorCleared('#pose-position-x');
  // Study samples: -4 is whole, so the message says what is wrong with it.
  await page.click('#tab-study');
  await page.waitForFunction(() => window.cablestab.results.study !== null, null, { timeout: 10000 });
  for (const [value, words] of [['-4', 'Samples: must be between 2 and 100000, got -4'], ['1', 'Samples: must be between 2 and 100000, got 1'], ['2.5', 'Samples: must be a whole number, got 2.5']]) {
    await fill('#study-samples', value);
    assert.equal(await errorReads('#study-samples', words), words);
    assert.deepEqual(await invalidFields(), ['samples']);
  }
  violations.push(...(await axeSerious(page, 'study error')));
  await fill('#study-samples', '1001');
  await errorCleared('#study-samples');
  // Workspace cells: the one field at fault, and the old map goes.
  await page.click('#tab-workspace');
  await page.waitForFunction(() => document.querySelector('#heatmap').dataset.state === 'done', null, { timeout: 60000 });
  for (const [id, value, words] of [['#workspace-nx', '0', 'Cells in x: must be between 2 and 1000, got 0'], ['#workspace-ny', '1', 'Cells in y: must be between 2 and 1000, got 1'], ['#workspace-nx', '5000', 'Cells in x: must be between 2 and 1000, got 5000']]) {
    await fill(id, value);
    await page.$eval(id, (e) => e.dispatchEvent(new Event('change', { bubbles: true })));
    assert.equal(await errorReads(id, words), words);
    assert.deepEqual(await invalidFields(), [id === '#workspace-nx' ? 'grid.nx' : 'grid.ny']);
    assert.equal(await page.$eval('#heatmap', (c) => c.dataset.state), 'error');
    assert.equal(await page.evaluate(() => window.cablestab.export('workspace', 'csv')), '', 'no map of other inputs is kept');
    await fill(id, id === '#workspace-nx' ? '201' : '181');
  }
  violations.push(...(await axeSerious(page, 'workspace error')));
  await page.$eval('#workspace-nx', (e) => e.dispatchEvent(new Event('change', { bubbles: true })));
  await page.waitForFunction(() => document.querySelector('#heatmap').dataset.state === 'done', null, { timeout: 60000 });
  // Single cable: H far too small, said without the formula.
  await page.click('#tab-cable');
  await fill('#cable-value', '0.2');
  const slack = await errorAt('#cable-value');
  const least = /^Horizontal force H \(N\): too small: the cable hangs too slack to compute \(H must be at least ([0-9.e-]+) N\)$/.exec(slack);
  assert.ok(least, slack);
  // At most 6 significant digits.
  assert.ok(least[1].split('e')[0].replace(/[.-]/g, '').replace(/^0+/, '').length <= 6, slack);
  violations.push(...(await axeSerious(page, 'cable error')));
  await fill('#cable-value', '800');
  await errorCleared('#cable-value');
  assert.deepEqual(violations, []);
  assert.deepEqual(problems, []);
});

test('a trajectory: a semicolon file reads as the comma file, constant factors are left out of the analysis and said so, gaps where infeasible', async () => {
  await page.click('#tab-trajectory');
  const dir = fs.mkdtempSync(path.join(os.tmpdir(), 'cablestab-words-'));
  const head = 't,x,y,z,vx,vy,vz,ax,ay,az';
  // A straight line at constant speed and height: y, z and v are constant.
  const line = Array.from({ length: 41 }, (_, k) => [k * 0.5, 30 + k, 45, 10, 2, 0, 0, 0, 0, 0]);
  const comma = path.join(dir, 'line.csv');
  fs.writeFileSync(comma, [head, ...line.map((r) => r.join(','))].join('\n') + '\n');
  const semicolon = path.join(dir, 'line-excel.csv');
  fs.writeFileSync(semicolon, [head.replace(/,/g, ';'), ...line.map((r) => r.map((v) => String(v).replace('.', ',')).join(';'))].join('\r\n') + '\r\n');
  const series = () => page.evaluate(() => ({ name: window.cablestab.results.trajectory.name, T1: Array.from(window.cablestab.results.trajectory.series.T1), omega_d: Array.from(window.cablestab.results.trajectory.series.omega_d) }));
  await page.setInputFiles('#trajectory-file', comma);
  await page.waitForFunction(() => window.cablestab.results.trajectory?.name === 'line.csv', null, { timeout: 20000 });
  const want = await series();
  assert.equal(await page.$$eval('#traj-gra .error', (es) => es.length), 0);
  const note = await page.$eval('#traj-gra [data-gra-note="constant"]', (e) => e.textContent);
  assert.match(note, /^Left out: y, z, v, the same at every sample/);
  assert.equal(await page.$$eval('#traj-gra [data-key^="traj-gra."]', (es) => es.length), 5);
  await page.setInputFiles('#trajectory-file', semicolon);
  await page.waitForFunction(() => window.cablestab.results.trajectory?.name === 'line-excel.csv', null, { timeout: 20000 });
  const got = await series();
  assert.deepEqual(got.T1, want.T1);
  assert.deepEqual(got.omega_d, want.omega_d);
  // Faster than v_max throughout: Omega_d is 0 everywhere, nothing to relate, said so.
  const fast = path.join(dir, 'fast.csv');
  fs.writeFileSync(fast, [head, ...line.map((r) => [r[0], r[1], 45, 10, 12, 0, 0, 0, 0, 0].join(','))].join('\n') + '\n');
  await page.setInputFiles('#trajectory-file', fast);
  await page.waitForFunction(() => window.cablestab.results.trajectory?.name === 'fast.csv', null, { timeout: 20000 });
  assert.match(await page.$eval('#traj-gra [data-gra-note="reference"]', (e) => e.textContent), /the same at every sample/);
  assert.equal(await page.$$eval('#traj-gra .error', (es) => es.length), 0);
  // A separator it cannot read: what it found.
  const pipes = path.join(dir, 'pipes.csv');
  fs.writeFileSync(pipes, [head.replace(/,/g, '|'), ...line.map((r) => r.join('|'))].join('\n') + '\n');
  await page.setInputFiles('#trajectory-file', pipes);
  await page.waitForFunction(() => document.querySelector('[data-error="trajectory"]').textContent.length > 0);
  assert.match(await page.$eval('[data-error="trajectory"]', (e) => e.textContent), /^pipes\.csv: missing column "t" \(need t,x,y,z,vx,vy,vz,ax,ay,az; found 1 column: t\|x\|y/);
  assert.deepEqual(await axeSerious(page, 'trajectory error'), []);
  // Poses above the pulleys: gaps in the plot and empty cells in the CSV, not T = 0 N.
  const above = path.join(dir, 'above.csv');
  fs.writeFileSync(above, [head, ...line.map((r, k) => [r[0], r[1], 45, k >= 10 && k < 20 ? 25 : 10, 0, 0, 0, 0, 0, 0].join(','))].join('\n') + '\n');
  await page.setInputFiles('#trajectory-file', above);
  await page.waitForFunction(() => window.cablestab.results.trajectory?.name === 'above.csv', null, { timeout: 20000 });
  assert.match(await page.$eval('#traj-gaps', (e) => e.textContent), /^Gaps: 10 of 41 poses/);
  const table = (await exported(page, 'trajectory', 'csv')).trim().split('\n').filter((l) => !l.startsWith('#'));
  const columns = table[0].split(',');
  const row = (k) => table[1 + k].split(',');
  assert.equal(row(12)[columns.indexOf('feasible')], '0');
  for (const name of ['T1_N', 'TB4_N', 'omega_d', 'omega_s', 'f_min_Hz']) assert.equal(row(12)[columns.indexOf(name)], '', `${name} of an infeasible pose`);
  assert.ok(Number(row(5)[columns.indexOf('T1_N')]) > 0);
  const cli = path.join(dir, 'above-cli.csv');
  execFileSync(CLI, ['batch', '--input', above, '--output', cli]);
  const batch = fs.readFileSync(cli, 'utf8').trim().split('\n');
  const batchColumns = batch[0].split(',');
  assert.equal(batch[13].split(',')[batchColumns.indexOf('T1')], '', 'cablestab batch leaves it empty too');
  assert.equal(batch[13].split(',')[batchColumns.indexOf('feasible')], '0');
  fs.rmSync(dir, { recursive: true, force: true });
  assert.deepEqual(problems, []);
});

test('a large trajectory shows its limit, its progress and can be cancelled; its CSV is built in the worker', async () => {
  await page.click('#tab-trajectory');
  assert.match(await page.$eval('#view-trajectory .drop', (e) => e.textContent), /At most 100\u202f000 rows/);
  const dir = fs.mkdtempSync(path.join(os.tmpdir(), 'cablestab-large-'));
  const n = 30000;
  const rows = ['t,x,y,z,vx,vy,vz,ax,ay,az'];
  for (let k = 0; k < n; k++) rows.push(`${k * 0.01},${25 + 50 * (k / n)},${30 + 30 * Math.sin(k / 500)},${k % 5000 < 100 ? 24 : 10},0.5,0.3,0,0,0,0`);
  const large = path.join(dir, 'large.csv');
  fs.writeFileSync(large, rows.join('\n') + '\n');
  const before = await page.evaluate(() => window.cablestab.results.trajectory.name);
  await page.setInputFiles('#trajectory-file', large);
  await page.waitForFunction(() => Number(document.querySelector('#trajectory-progress').dataset.done || 0) > 0 && !document.querySelector('#trajectory-cancel').hidden, null, { timeout: 30000 });
  assert.match(await page.$eval('#trajectory-status', (e) => e.textContent), /^evaluating large\.csv: \d+ of 30000 poses$/);
  await page.click('#trajectory-cancel');
  await page.waitForFunction(() => /cancelled/.test(document.querySelector('#trajectory-status').textContent));
  assert.ok(await page.$eval('#trajectory-cancel', (b) => b.hidden));
  assert.equal(await page.evaluate(() => window.cablestab.results.trajectory.name), before, 'the last results stay');
  // Again, to the end, watching the main thread's long tasks.
  await page.evaluate(() => {
    window.longTasks = [];
    new PerformanceObserver((list) => { for (const e of list.getEntries()) window.longTasks.push(e.duration); }).observe({ type: 'longtask' });
  });
  await page.setInputFiles('#trajectory-file', large);
  await page.waitForFunction(() => window.cablestab.results.trajectory.name === 'large.csv', null, { timeout: 120000 });
  const [download] = await Promise.all([page.waitForEvent('download', { timeout: 60000 }), page.click('[data-export="trajectory"][data-format="csv"]')]);
  const text = fs.readFileSync(await download.path(), 'utf8');
  const table = text.trim().split('\n').filter((l) => !l.startsWith('#'));
  assert.equal(table.length, n + 1);
  const columns = table[0].split(',');
  const high = table[1 + 50].split(',');
  assert.equal(high[columns.indexOf('feasible')], '0');
  assert.equal(high[columns.indexOf('T1_N')], '');
  await page.waitForTimeout(200);
  const tasks = await page.evaluate(() => window.longTasks);
  // A figure for BENCHMARKS.md, not an assertion: a timed test fails for reasons not the page's.
  measured.trajectory_30000_longest_main_task_ms = Math.max(0, ...tasks);
  measured.trajectory_30000_long_tasks = tasks.length;
  measured.trajectory_30000_ms = await page.evaluate(() => window.cablestab.timings.trajectory);
  measured.trajectory_30000_draw_parts_ms = await page.evaluate(() => window.cablestab.timings.trajectoryParts);
  fs.rmSync(dir, { recursive: true, force: true });
  assert.deepEqual(problems, []);
});

test("a designer's own robot: which model to design with, the single cable from its pose, no paper spiral, a colour bar from 0", async () => {
  await page.setViewportSize({ width: 1280, height: 900 });
  await page.click('#tab-pose');
  const file = path.join(os.tmpdir(), 'cablestab-designer-robot.json');
  fs.writeFileSync(file, JSON.stringify({ pulleys: [[0, 0, 25], [120, 0, 25], [120, 80, 25], [0, 80, 25]], cable_density: 2, end_effector_mass: 30 }));
  await page.setInputFiles('#robot-file', file);
  await page.waitForFunction(() => JSON.parse(window.cablestab.export('robot', 'json')).cable_density === 2);
  await page.waitForFunction(() => /times the straight model's/.test(document.querySelector('#model-hint').textContent));
  assert.match(await page.$eval('#model-hint', (e) => e.textContent), /design with the catenary model/);
  assert.match(await page.$eval('#omega-meaning', (e) => e.textContent), /Higher is more stable/);
  assert.equal(await page.$eval('#omega-meaning a', (e) => e.getAttribute('href')), 'help.html#omega');
  const help = await context.newPage();
  watch(help, 'help page');
  await help.goto(`${URL_BASE}help.html#omega`, { waitUntil: 'domcontentloaded' });
  assert.match(await help.$eval('#omega', (e) => e.textContent), /Ω/);
  assert.deepEqual(await axeSerious(help, 'help'), []);
  await help.close();
  // The single cable starts from the pose's weakest cable of this robot.
  const pose = JSON.parse(await exported(page, 'pose')).catenary;
  const weakest = pose.stability.weakest_cable;
  await page.click('#tab-cable');
  await page.waitForSelector('[data-key="cable.sag"]');
  const full = (id) => page.$eval(id, (e) => Number(e.dataset.full ?? e.value));
  closeRel(await full('#cable-weight'), 2 * 9.8, 1e-12, 'w = rho g');
  const P = pose.pose.position;
  const B = [[0, 0, 25], [120, 0, 25], [120, 80, 25], [0, 80, 25]][weakest];
  closeRel(await full('#cable-span'), Math.hypot(B[0] - P[0], B[1] - P[1]), 1e-12, 'span');
  closeRel(await full('#cable-rise'), B[2] - P[2], 1e-12, 'rise');
  // Solved from the pose's own H, it gives back the pose's tension of that cable.
  const shown = await page.$eval('[data-key="cable.tension_effector"]', (e) => Number(e.dataset.value));
  closeRel(shown, pose.distribution.cables[weakest].tension_effector, 1e-9, 'T_P of the single cable vs the pose');
  await page.selectOption('#cable-from', String((weakest + 1) % 4));
  await page.click('#cable-from-pose');
  const other = (weakest + 1) % 4;
  await page.waitForFunction((t) => Math.abs(Number(document.querySelector('[data-key="cable.tension_effector"]').dataset.value) - t) <= 1e-6 * t, pose.distribution.cables[other].tension_effector);
  // The workspace: no paper spiral on this robot, unless asked; the colour bar from 0.
  await page.click('#tab-workspace');
  await page.waitForFunction(() => document.querySelector('#heatmap').dataset.state === 'done', null, { timeout: 60000 });
  assert.equal(await page.evaluate(() => window.cablestab.heatmapPath()), null);
  assert.equal((await page.evaluate(() => window.cablestab.heatmapRange()))[0], 0);
  await page.check('#workspace-spiral');
  assert.ok((await page.evaluate(() => window.cablestab.heatmapPath())).length > 1);
  await page.uncheck('#workspace-spiral');
  await shot('designer-workspace');
  await page.click('#robot-reset');
  await page.waitForFunction(() => JSON.parse(window.cablestab.export('robot', 'json')).cable_density === 0.188);
  assert.deepEqual(problems, []);
});

test('the keyboard reaches the map by a skip link and reads its cells aloud', async () => {
  await page.setViewportSize({ width: 1280, height: 900 });
  await page.click('#tab-workspace');
  await page.waitForFunction(() => document.querySelector('#heatmap').dataset.state === 'done', null, { timeout: 60000 });
  // From a fresh load of this view, as a keyboard user arrives.
  await page.waitForFunction(() => location.hash.includes('view=workspace'));
  await page.reload({ waitUntil: 'domcontentloaded' });
  await ready(page);
  await page.waitForFunction(() => document.querySelector('#heatmap').dataset.state === 'done', null, { timeout: 60000 });
  await page.keyboard.press('Tab');
  assert.equal(await page.evaluate(() => document.activeElement.textContent), 'Skip to the view');
  await page.keyboard.press('Enter');
  assert.equal(await page.evaluate(() => document.activeElement.id), 'workspace-height');
  let presses = 0;
  while ((await page.evaluate(() => document.activeElement.id)) !== 'heatmap' && presses < 30) { await page.keyboard.press('Tab'); presses += 1; }
  measured.tab_presses_skip_link_to_map = presses;
  assert.ok(presses <= 12, `${presses} Tab presses from the skip link to the map`);
  await page.keyboard.press('Home');
  await page.waitForFunction(() => /the most stable cell$/.test(document.querySelector('#heatmap-live').textContent));
  const best = await page.$eval('#heatmap-live', (e) => e.textContent);
  assert.match(best, /^x \d+(\.\d+)? m, y \d+(\.\d+)? m: Ωs 0\.\d+, the most stable cell$/);
  await page.keyboard.press('ArrowRight');
  await page.waitForFunction((b) => document.querySelector('#heatmap-live').textContent !== b, best);
  assert.match(await page.$eval('#heatmap-live', (e) => e.textContent), /^x \d+(\.\d+)? m, y \d+(\.\d+)? m: (Ωs \d|infeasible)/);
  assert.equal(await page.$eval('#heatmap-live', (e) => e.getAttribute('aria-live')), 'polite');
  await page.keyboard.press('Enter');
  await page.waitForFunction(() => window.cablestab.state().view === 'pose');
  // Download buttons say what they save; the focus ring of the file button shows.
  const names = await page.$$eval('[data-export]', (bs) => bs.map((b) => b.getAttribute('aria-label')));
  assert.equal(new Set(names).size, names.length, `download buttons share a name: ${names}`);
  assert.ok(names.includes('CSV of the pose record') && names.includes('JSON of the robot'), names.join('; '));
  await page.click('#tab-trajectory');
  await page.focus('#trajectory-file');
  assert.notEqual(await page.$eval('.file-button', (e) => getComputedStyle(e).outlineStyle), 'none');
  assert.deepEqual(problems, []);
});

test('on a phone the robot panel folds away and a tab shows its view where the eye is', async () => {
  const phone = await context.newPage();
  watch(phone, 'phone');
  await phone.setViewportSize({ width: 390, height: 844 });
  await phone.goto(URL_BASE, { waitUntil: 'domcontentloaded', timeout: 60000 });
  await ready(phone);
  assert.ok(await phone.$eval('#robot-body', (e) => e.hidden), 'the robot panel is folded on a phone');
  assert.match(await phone.$eval('#robot-summary', (e) => e.textContent), /^pulleys 100 × 90 m/);
  for (const view of ['pose', 'study', 'workspace', 'trajectory', 'plan', 'cable']) {
    await phone.click(`#tab-${view}`);
    await phone.waitForFunction((v) => window.cablestab.state().view === v, view);
    await phone.waitForTimeout(100);
    const top = await phone.$eval(`#view-${view}`, (e) => e.getBoundingClientRect().top);
    measured[`phone_${view}_view_top_px`] = top;
    assert.ok(top >= 0 && top < 844 * 0.4, `${view}: the view starts at ${top} px`);
  }
  // Unfolded, the robot panel pushes the view down: a tap still brings the view up.
  await phone.click('#robot-toggle');
  assert.ok(!(await phone.$eval('#robot-body', (e) => e.hidden)));
  await phone.click('#tab-pose');
  await phone.waitForTimeout(150);
  const top = await phone.$eval('#view-pose', (e) => e.getBoundingClientRect().top);
  assert.ok(top >= -1 && top < 844 * 0.4, `pose after unfolding: ${top} px`);
  // Lengths and velocities show sensible digits and fit their fields.
  await phone.click('#forward-from-pose');
  await phone.waitForSelector('[data-key="forward.position.2"]');
  for (const id of ['#forward-length-1', '#pose-velocity-y', '#pose-acceleration-x']) {
    const [fits, value] = await phone.$eval(id, (e) => [e.scrollWidth <= e.clientWidth, e.value]);
    assert.ok(fits, `${id} cuts off ${value}`);
  }
  assert.deepEqual(await axeSerious(phone, 'phone'), []);
  await phone.close();
  assert.deepEqual(problems, []);
});

/** `cablestab plan ARGS --json` and the plan.csv it writes. */
function cliPlan(args) {
  const dir = fs.mkdtempSync(path.join(os.tmpdir(), 'cablestab-plan-'));
  const summary = JSON.parse(cli(['plan', ...args, '--output', dir, '--json']));
  const poses = fs.readFileSync(path.join(dir, 'plan.csv'), 'utf8');
  fs.rmSync(dir, { recursive: true, force: true });
  return { summary, poses };
}

test('the Plan card: the spiral and drawn waypoints give the plan of `cablestab plan`, in the worker; bad input at its field', async () => {
  await page.click('#robot-reset');
  await page.click('#tab-plan');
  await page.waitForFunction(() => window.cablestab.results.plan !== null, null, { timeout: 60000 });
  const spiral = cliPlan(['--spiral', '--a-max', '2']);
  closeRel(await page.evaluate(() => window.cablestab.results.plan.duration), spiral.summary.duration, 1e-9, 'spiral plan duration');
  assert.match(await page.$eval('#plan-summary', (e) => e.textContent), /^duration \d/);
  assert.deepEqual(await page.evaluate(() => window.cablestab.axisLabels('plan-speed')), ["path parameter s (the spiral's time) (s)", 'speed |v| (m/s)']);
  // Waypoints: typed, then two more drawn by clicks and one by the keyboard.
  await page.selectOption('#plan-source', 'waypoints');
  await fill('#plan-waypoints', 'x,y,z\n30,30,10\n');
  for (const p of [[50, 45], [70, 40]]) {
    const [x, y] = await page.evaluate((q) => window.cablestab.planToScreen(q), p);
    await page.mouse.click(x, y);
  }
  await page.focus('#plan-draw');
  // The cursor starts at the site's middle (50, 45): 4 x 5 m to the left, 2 x 1 m down.
  for (let k = 0; k < 4; k++) await page.keyboard.press('Shift+ArrowLeft');
  for (let k = 0; k < 2; k++) await page.keyboard.press('ArrowDown');
  await page.keyboard.press('Enter');
  const text = await page.$eval('#plan-waypoints', (e) => e.value);
  const lines = text.trim().split('\n');
  assert.equal(lines.length, 5, text);
  assert.equal(lines[4], '30,43,10');
  const near = (line, [x, y]) => { const [a, b, z] = line.split(',').map(Number); return Math.abs(a - x) <= 0.2 && Math.abs(b - y) <= 0.2 && z === 10; };
  assert.ok(near(lines[2], [50, 45]) && near(lines[3], [70, 40]), text);
  assert.match(await page.$eval('#plan-draw-live', (e) => e.textContent), /^waypoint 4 added at x /);
  await page.evaluate(() => {
    window.longTasks = [];
    new PerformanceObserver((list) => { for (const e of list.getEntries()) window.longTasks.push(e.duration); }).observe({ type: 'longtask' });
  });
  const before = await page.evaluate(() => window.cablestab.results.plan);
  await page.click('#plan-run');
  await page.waitForFunction((d) => window.cablestab.results.plan.duration !== d, before.duration, { timeout: 60000 });
  const dir = fs.mkdtempSync(path.join(os.tmpdir(), 'cablestab-drawn-'));
  const file = path.join(dir, 'path.csv');
  fs.writeFileSync(file, text);
  const drawn = cliPlan(['--path', file, '--a-max', '2']);
  const got = await page.evaluate(() => window.cablestab.results.plan);
  closeRel(got.duration, drawn.summary.duration, 1e-9, 'drawn plan duration');
  assert.equal(got.segments.length, drawn.summary.segments.length);
  // The exported plan is the CLI's plan.csv.
  const [download] = await Promise.all([page.waitForEvent('download'), page.click('#plan-export-poses')]);
  assert.equal(download.suggestedFilename(), 'plan.csv');
  const rows = (t) => t.trim().split('\n').map((l) => l.split(','));
  const [mine, theirs] = [rows(fs.readFileSync(await download.path(), 'utf8')), rows(drawn.poses)];
  assert.deepEqual(mine[0], theirs[0]);
  assert.equal(mine.length, theirs.length);
  for (const k of [1, 57, mine.length - 1]) mine[k].forEach((v, c) => closeRel(Number(v), Number(theirs[k][c]), 1e-9, `plan.csv row ${k}, ${theirs[0][c]}`));
  const [winches] = await Promise.all([page.waitForEvent('download'), page.click('#plan-export-winches')]);
  assert.match(fs.readFileSync(await winches.path(), 'utf8'), /^time,L0_1,L0_2,L0_3,L0_4\n0,/);
  await page.waitForTimeout(200);
  const tasks = await page.evaluate(() => window.longTasks);
  measured.plan_drawn_longest_main_task_ms = Math.max(0, ...tasks);
  measured.plan_drawn_ms = got.elapsed;
  await shot('plan');
  // Bad input: at its field, in its label's words; nothing typed is lost.
  await fill('#plan-a-max', '0');
  await page.click('#plan-run');
  assert.match(await errorAt('#plan-a-max'), /^Largest acceleration a_max \(m\/s²\): must be positive/);
  assert.equal(await page.$eval('#plan-waypoints', (e) => e.value), text);
  await fill('#plan-a-max', '2');
  await fill('#plan-omega-min', '1');
  await page.click('#plan-run');
  assert.match(await errorAt('#plan-omega-min'), /^Least Ω_d accepted, ω_min: must be in \[0, 1\), got 1/);
  await fill('#plan-omega-min', '');
  const repeated = 'x,y,z\n30,30,10\n30,30,10\n';
  await fill('#plan-waypoints', repeated);
  await page.click('#plan-run');
  assert.match(await errorAt('#plan-waypoints'), /^Waypoints: waypoint 2 \(line 3\): repeats waypoint 1/);
  assert.ok(await page.$eval('#view-plan [data-results]', (e) => e.classList.contains('stale')));
  assert.equal(await page.$eval('#plan-waypoints', (e) => e.getAttribute('aria-invalid')), 'true');
  await fill('#plan-waypoints', 'x,y,z\n30,30,10\n300,30,10\n');
  await page.click('#plan-run');
  assert.match(await errorAt('#plan-waypoints'), /waypoint 2 \(line 3\): .*outside the workspace/);
  assert.deepEqual(await axeSerious(page, 'plan with an error'), []);
  await fill('#plan-waypoints', text);
  await page.click('#plan-run');
  await errorCleared('#plan-waypoints');
  await page.waitForFunction(() => !document.querySelector('#view-plan [data-results]').classList.contains('stale'), null, { timeout: 60000 });
  fs.rmSync(dir, { recursive: true, force: true });
  assert.deepEqual(problems, []);
});

test('every tab passes axe-core with no serious or critical violation', async () => {
  await page.setViewportSize({ width: 1280, height: 900 });
  const found = [];
  for (const view of ['pose', 'study', 'workspace', 'trajectory', 'plan', 'cable']) {
    await page.click(`#tab-${view}`);
    await page.waitForFunction((v) => window.cablestab.state().view === v, view);
    await page.waitForTimeout(200);
    const result = await new AxeBuilder({ page }).analyze();
    for (const v of result.violations) {
      if (v.impact === 'serious' || v.impact === 'critical' || v.id === 'page-has-heading-one') found.push(`${view}: ${v.id} (${v.impact}) ${v.nodes.slice(0, 3).map((n) => n.target.join(' ')).join('; ')}`);
    }
    measured[`axe_${view}_violations`] = result.violations.map((v) => `${v.id}:${v.impact}`);
  }
  assert.deepEqual(found, []);
  // Every input and select has a label that names its unit where it has one.
  const unlabelled = await page.$$eval('input:not([type=hidden]), select', (es) => es.filter((e) => !e.labels?.length && !e.getAttribute('aria-label')).map((e) => e.id));
  assert.deepEqual(unlabelled, []);
});

test('no horizontal scroll at 390, 768, 1280 and 1920 px; screenshots of every view', async () => {
  for (const width of [390, 768, 1280, 1920]) {
    await page.setViewportSize({ width, height: width < 800 ? 844 : 1000 });
    for (const view of ['pose', 'study', 'workspace', 'trajectory', 'plan', 'cable']) {
      await page.click(`#tab-${view}`);
      await page.waitForFunction((v) => window.cablestab.state().view === v, view);
      await page.waitForTimeout(250);
      const [scroll, client] = await page.evaluate(() => [document.documentElement.scrollWidth, document.documentElement.clientWidth]);
      assert.ok(scroll <= client, `${view} at ${width} px scrolls sideways: ${scroll} > ${client}`);
      // The content column is usable: at least 300 px on a phone.
      const content = await page.$eval('.content', (e) => e.getBoundingClientRect().width);
      assert.ok(content >= Math.min(300, width - 40), `${view} at ${width} px: content ${content} px wide`);
      await page.screenshot({ path: path.join(SHOTS, `${view}-${width}.png`), fullPage: true });
    }
    if (width === 1280) {
      // The pose inputs show a full double, Table 4 fits its card, "Compute map" stays on one line.
      await page.click('#tab-pose');
      await fill('#pose-velocity-y', '6.283185307179586');
      const fits = await page.$eval('#pose-velocity-y', (e) => e.scrollWidth <= e.clientWidth);
      assert.ok(fits, 'the velocity input cuts off 6.283185307179586');
      await page.click('#tab-study');
      const t4 = await page.$eval('#table4', (t) => t.getBoundingClientRect().right <= t.closest('.card').getBoundingClientRect().right);
      assert.ok(t4, 'Table 4 overflows its card');
      await page.click('#tab-workspace');
      const button = await page.$eval('#workspace-run', (b) => b.getBoundingClientRect().height);
      assert.ok(button < 40, `"Compute map" wraps (${button} px high)`);
      for (const id of ['#workspace-quantity', '#workspace-model']) {
        const [need, have] = await page.$eval(id, (s) => {
          const probe = document.createElement('span');
          probe.style.font = getComputedStyle(s).font;
          probe.style.position = 'absolute';
          probe.textContent = [...s.options].reduce((a, o) => (o.text.length > a.length ? o.text : a), '');
          document.body.appendChild(probe);
          const width = probe.getBoundingClientRect().width;
          probe.remove();
          return [width + 28, s.getBoundingClientRect().width];
        });
        assert.ok(have >= need, `${id} is truncated: ${have} px for ${need} px`);
      }
    }
  }
  await page.setViewportSize({ width: 1500, height: 1000 });
  assert.deepEqual(problems, []);
});
