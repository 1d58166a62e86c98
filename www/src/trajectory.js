// The trajectory view: a designer's own path, a CSV in the CLI's `batch` input format
// (by file or drag and drop), evaluated in a worker: tensions, Omega_d and the binding
// constraint along it, and the grey relational degrees of its factors.

import { $, clearErrors, showError } from './fields.js';
import { app, errorField, errorMessage, numbersShown } from './state.js';
import { CABLE_COLOURS, fmt, rgb } from './util.js';
import { makePlot, plotData } from './plots.js';
import { graOfVarying } from './gra.js';
import { graView } from './study.js';
import { quantities } from './workspace.js';

const FACTORS = ['x', 'y', 'z', 'T1', 'T2', 'T3', 'T4', 'v'];
let worker = null;
let jobId = 0;
let lastFile = null;

export function setupTrajectory() {
  const drop = $('#trajectory-drop');
  $('#trajectory-file').addEventListener('change', async (e) => {
    const file = e.target.files[0];
    if (file) await load(file.name, await file.text());
    e.target.value = '';
  });
  drop.addEventListener('dragover', (e) => { e.preventDefault(); drop.classList.add('over'); });
  drop.addEventListener('dragleave', () => drop.classList.remove('over'));
  drop.addEventListener('drop', async (e) => {
    e.preventDefault();
    drop.classList.remove('over');
    const file = e.dataTransfer.files[0];
    if (file) await load(file.name, await file.text());
  });
  $('#trajectory-cancel').addEventListener('click', cancel);
  $('#trajectory-model').value = app.state.trajectory.model;
  $('#trajectory-model').addEventListener('change', (e) => {
    app.state.trajectory.model = e.target.value;
    if (lastFile) load(lastFile.name, lastFile.text);
  });
}

/** The worker of trajectories, made again after a cancel (terminating it is the cancel). */
function theWorker() {
  worker = worker || new Worker(new URL('./worker.js', import.meta.url), { type: 'module' });
  return worker;
}

let pending = null;

/** Stops the evaluation under way: the worker is ended, the last results stay. */
export function cancel() {
  if (!pending) return;
  worker.terminate();
  worker = null;
  ++jobId;
  const { name, resolve } = pending;
  pending = null;
  busy(false);
  $('#trajectory-status').textContent = `${name}: cancelled; the results shown are those of the last file evaluated.`;
  resolve();
}

function busy(on) {
  $('#trajectory-progress').hidden = !on;
  $('#trajectory-cancel').hidden = !on;
  if (on) {
    $('#trajectory-progress').value = 0;
    delete $('#trajectory-progress').dataset.done;
  }
}

/** Evaluates the CSV `text` (file `name`) in the worker, with its progress and a cancel. */
export function load(name, text) {
  const { calculator } = app;
  if (!calculator) return Promise.resolve();
  if (pending) cancel();
  lastFile = { name, text };
  const id = ++jobId;
  const w = theWorker();
  $('#trajectory-status').textContent = `reading ${name}…`;
  busy(true);
  const model = app.state.trajectory.model;
  const started = performance.now();
  return new Promise((resolve) => {
    pending = { name, resolve };
    w.onmessage = (event) => {
      const msg = event.data;
      if (msg.id !== id) return;
      if (msg.kind === 'progress') {
        $('#trajectory-progress').value = msg.total ? msg.done / msg.total : 0;
        $('#trajectory-progress').dataset.done = String(msg.done);
        $('#trajectory-status').textContent = `evaluating ${name}: ${msg.done} of ${msg.total} poses`;
        return;
      }
      pending = null;
      busy(false);
      if (msg.kind === 'error') {
        showError('trajectory', errorField(msg) || 'trajectory', errorMessage(msg));
        $('#trajectory-status').textContent = '';
      } else {
        clearErrors('trajectory');
        const received = performance.now() - event.timeStamp;
        const r = { name, model, robot: calculator.robot(), id, ...msg };
        $('#trajectory-status').textContent = `${name}: ${msg.count} poses (${model} cables) in ${fmt(msg.elapsed, 3)} ms in the worker; drawing…`;
        render(r, received).then(() => {
          // The results are the page's once every part is drawn.
          app.results.trajectory = r;
          app.timings.trajectory = performance.now() - started;
          $('#trajectory-status').textContent = `${name}: ${msg.count} poses (${model} cables) in ${fmt(msg.elapsed, 3)} ms in the worker`;
          numbersShown();
          resolve();
        });
        return;
      }
      resolve();
    };
    w.postMessage({ kind: 'trajectory', id, robot: calculator.robot(), name, text, model, zeta: app.state.zeta, factors: FACTORS });
  });
}

/** The trajectory CSV built in the worker (an 80 MB file would stall the page): a Blob. */
export function exportInWorker(head) {
  const r = app.results.trajectory;
  if (!r || !worker || pending) return Promise.resolve(null);
  const id = ++jobId;
  $('#trajectory-status').textContent = `writing the CSV of ${r.name}…`;
  return new Promise((resolve) => {
    worker.onmessage = (event) => {
      const msg = event.data;
      if (msg.id !== id) return;
      $('#trajectory-status').textContent = msg.kind === 'export' ? `${r.name}: CSV written` : errorMessage(msg);
      resolve(msg.kind === 'export' ? msg.blob : null);
    };
    worker.postMessage({ kind: 'export-trajectory', id, head, forId: r.id });
  });
}

/** Series `name` and where its quantity exists (a gap in the plot elsewhere). */
const column = (s, name) => ({ values: s[name], defined: s.defined[name] });

/** The next task of the event loop: the page can answer between two parts of a drawing. */
const nextTask = () => new Promise((resolve) => setTimeout(resolve, 0));

/** Draws `r` part by part, each its own task (a 100 000-pose trajectory is no long stall). */
async function render(r, received = 0) {
  const parts = { message: received };
  app.timings.trajectoryParts = parts;
  let t0 = performance.now();
  const took = (name) => { const now = performance.now(); parts[name] = now - t0; t0 = now; };
  const s = r.series;
  const time = ['time t', 's'];
  const value = (u, v) => (v === null || v === undefined ? 'none' : fmt(v, 5));
  makePlot('traj-tensions', $('#plot-traj-tensions'), { x: time, y: ['tension at P, T_P', 'N'], series: [1, 2, 3, 4].map((i) => ({ label: `T${i}`, stroke: CABLE_COLOURS[i - 1], width: 2, value })) }, plotData(r.t, [1, 2, 3, 4].map((i) => column(s, `T${i}`))));
  took('tensions');
  await nextTask();
  t0 = performance.now();
  makePlot('traj-omega', $('#plot-traj-omega'), { x: time, y: ['stability index', ''], series: [{ label: 'Ωd', stroke: '#c2410c', width: 2.2, value }, { label: 'Ωs', stroke: '#1d4ed8', width: 1.6, dash: [6, 4], value }] }, plotData(r.t, [column(s, 'omega_d'), column(s, 'omega_s')]));
  const gaps = s.defined.T1.reduce((n, d) => n + (d ? 0 : 1), 0);
  $('#traj-gaps').textContent = gaps ? `Gaps: ${gaps} of ${r.count} poses have no tension distribution (infeasible); the reason of each is in the CSV.` : '';
  took('omega');
  await nextTask();
  t0 = performance.now();
  renderBinding(r);
  took('binding');
  await nextTask();
  t0 = performance.now();
  renderGra(r);
  took('gra');
}

function renderBinding(r) {
  const { categories } = quantities().binding;
  const canvas = $('#traj-binding');
  const ratio = window.devicePixelRatio || 1;
  canvas.width = Math.max(200, canvas.clientWidth) * ratio;
  canvas.height = 28 * ratio;
  const ctx = canvas.getContext('2d');
  const n = r.binding.length;
  // One colour per pixel column: the first binding constraint among its poses, else
  // feasible, so that a short infeasible stretch stays visible in a long trajectory.
  const width = canvas.width;
  const image = ctx.createImageData(width, 1);
  for (let px = 0; px < width; px++) {
    const from = Math.floor((px * n) / width);
    const to = Math.max(from + 1, Math.floor(((px + 1) * n) / width));
    let code = r.binding[Math.min(n - 1, from)];
    for (let k = from; k < to && k < n && code === 0; k++) code = r.binding[k];
    image.data.set([...categories[code].rgb, 255], 4 * px);
  }
  createImageBitmap(image).then((bitmap) => {
    ctx.imageSmoothingEnabled = false;
    ctx.drawImage(bitmap, 0, 0, width, canvas.height);
  });
  const counts = new Map();
  for (const code of r.binding) counts.set(code, (counts.get(code) || 0) + 1);
  $('#traj-binding-legend').innerHTML = [...counts.entries()].sort((a, b) => a[0] - b[0]).map(([code, count]) =>
    `<span data-binding="${categories[code].key}" data-count="${count}"><b style="background:${rgb(categories[code].rgb)}"></b>${categories[code].label}: ${count} poses</span>`).join('');
}

function renderGra(r) {
  const s = r.series;
  try {
    // The worker's analysis when it was made at this zeta, else one made here.
    const g = r.analysis && r.analysis.zeta === app.state.zeta ? r.analysis : graOfVarying(s.omega_d, [r.x, r.y, r.z, s.T1, s.T2, s.T3, s.T4, r.speed], FACTORS, app.state.zeta);
    r.gra = g.factors ? { zeta: app.state.zeta, factors: g.factors, degrees: Array.from(g.degrees), ranks: Array.from(g.ranks), constant: g.constant } : null;
    $('#traj-gra').innerHTML = graView(g, 'Ω<sub>d</sub>', null, 'traj-gra') + `<div class="bar-note">reference Ωd(t), ζ = ${app.state.zeta.toFixed(2)}, min-max normalisation</div>`;
  } catch (e) {
    r.gra = null;
    $('#traj-gra').innerHTML = `<div class="error shown">Grey relational analysis: ${errorMessage(e)}</div>`;
  }
}
