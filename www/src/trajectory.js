// The trajectory view: a designer's own path, a CSV in the CLI's `batch` input format
// (by file or drag and drop), evaluated in a worker: tensions, Omega_d and the binding
// constraint along it, and the grey relational degrees of its factors.

import { graSequences } from './pkg/cablestab_wasm.js';
import { $, clearErrors, showError } from './fields.js';
import { app, errorField, errorMessage, numbersShown } from './state.js';
import { CABLE_COLOURS, fmt, rgb } from './util.js';
import { makePlot } from './plots.js';
import { graBars } from './study.js';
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
  $('#trajectory-model').value = app.state.trajectory.model;
  $('#trajectory-model').addEventListener('change', (e) => {
    app.state.trajectory.model = e.target.value;
    if (lastFile) load(lastFile.name, lastFile.text);
  });
}

/** Evaluates the CSV `text` (file `name`) in the worker. */
export function load(name, text) {
  const { calculator } = app;
  if (!calculator) return Promise.resolve();
  lastFile = { name, text };
  const id = ++jobId;
  worker = worker || new Worker(new URL('./worker.js', import.meta.url), { type: 'module' });
  $('#trajectory-status').textContent = `evaluating ${name}…`;
  const model = app.state.trajectory.model;
  const started = performance.now();
  return new Promise((resolve) => {
    worker.onmessage = (event) => {
      const msg = event.data;
      if (msg.id !== id) return;
      if (msg.kind === 'error') {
        showError('trajectory', errorField(msg) || 'trajectory', errorMessage(msg));
        $('#trajectory-status').textContent = '';
      } else {
        clearErrors('trajectory');
        app.timings.trajectory = performance.now() - started;
        app.results.trajectory = { name, model, robot: calculator.robot(), ...msg };
        render();
        $('#trajectory-status').textContent = `${name}: ${msg.count} poses (${model} cables) in ${fmt(msg.elapsed, 3)} ms in the worker`;
        numbersShown();
      }
      resolve();
    };
    worker.postMessage({ kind: 'trajectory', id, robot: calculator.robot(), name, text, model });
  });
}

function render() {
  const r = app.results.trajectory;
  const s = r.series;
  const time = ['time t', 's'];
  makePlot('traj-tensions', $('#plot-traj-tensions'), { x: time, y: ['tension at P, T_P', 'N'], series: [1, 2, 3, 4].map((i) => ({ label: `T${i}`, stroke: CABLE_COLOURS[i - 1], width: 2, value: (u, v) => fmt(v, 5) })) }, [r.t, s.T1, s.T2, s.T3, s.T4]);
  makePlot('traj-omega', $('#plot-traj-omega'), { x: time, y: ['stability index', ''], series: [{ label: 'Ωd', stroke: '#c2410c', width: 2.2, value: (u, v) => fmt(v, 5) }, { label: 'Ωs', stroke: '#1d4ed8', width: 1.6, dash: [6, 4], value: (u, v) => fmt(v, 5) }] }, [r.t, s.omega_d, s.omega_s]);
  renderBinding(r);
  renderGra(r);
}

function renderBinding(r) {
  const { categories } = quantities().binding;
  const canvas = $('#traj-binding');
  const ratio = window.devicePixelRatio || 1;
  canvas.width = Math.max(200, canvas.clientWidth) * ratio;
  canvas.height = 28 * ratio;
  const ctx = canvas.getContext('2d');
  const n = r.binding.length;
  for (let k = 0; k < n; k++) {
    ctx.fillStyle = rgb(categories[r.binding[k]].rgb);
    ctx.fillRect(Math.floor((k / n) * canvas.width), 0, Math.ceil(canvas.width / n) + 1, canvas.height);
  }
  const counts = new Map();
  for (const code of r.binding) counts.set(code, (counts.get(code) || 0) + 1);
  $('#traj-binding-legend').innerHTML = [...counts.entries()].sort((a, b) => a[0] - b[0]).map(([code, count]) =>
    `<span data-binding="${categories[code].key}" data-count="${count}"><b style="background:${rgb(categories[code].rgb)}"></b>${categories[code].label}: ${count} poses</span>`).join('');
}

function renderGra(r) {
  const s = r.series;
  try {
    const g = graSequences(s.omega_d, [r.x, r.y, r.z, s.T1, s.T2, s.T3, s.T4, r.speed], { zeta: app.state.zeta });
    r.gra = { zeta: app.state.zeta, factors: FACTORS, degrees: Array.from(g.degrees), ranks: Array.from(g.ranks) };
    $('#traj-gra').innerHTML = graBars(FACTORS, g, null, 'traj-gra') + `<div class="bar-note">reference Ωd(t), ζ = ${app.state.zeta.toFixed(2)}, min-max normalisation</div>`;
  } catch (e) {
    r.gra = null;
    $('#traj-gra').innerHTML = `<div class="error shown">Grey relational analysis: ${errorMessage(e)}</div>`;
  }
}
