// The workspace view: maps over x-y at one height of Omega_s, and at a velocity of
// Omega_d, the margin and the speed limit, the largest tension and the binding
// constraint (the core's map rows, as `cablestab map`), computed by a pool of workers
// (as many as the machine's cores), with a colour scale that can be kept.

import { inputLimits, spiralPath } from './pkg/cablestab_wasm.js';
import { $, clearErrors, fieldRow, showError, valueOf } from './fields.js';
import { app, errorField, errorMessage, numbersShown, writeHash } from './state.js';
import { fmt } from './util.js';

export const WORKSPACE_FIELDS = [
  ['height', 'grid.height', 'Height z', 'm'],
  ['nx', 'grid.nx', 'Cells in x', '', true],
  ['ny', 'grid.ny', 'Cells in y', '', true],
  ['vx', 'motion', 'Velocity x', 'm/s'],
  ['vy', 'motion', 'Velocity y', 'm/s'],
  ['vz', 'motion', 'Velocity z', 'm/s'],
];

/** The binding-constraint categories, by the code the module gives each cell. */
const CATEGORIES = [
  ['feasible', 'feasible', 'feasible (the index is defined)', [26, 152, 80]],
  ['tension_min', 'T_min binds', 'T_min binds (a cable would go slack)', [69, 117, 180]],
  ['tension_max', 'T_max binds', 'T_max binds (a cable would be overloaded)', [215, 48, 39]],
  ['sag_ratio', 'sag ratio binds', 'sag ratio r_max binds (a cable sags too much)', [253, 174, 97]],
  ['equilibrium', 'no equilibrium', 'no positive cable forces hold the load', [84, 39, 143]],
  ['midline', 'Q infeasible', 'the midline point Q at this height is infeasible', [191, 129, 45]],
  ['unusable', 'unusable', 'not a usable pose (under a pulley)', [203, 213, 225]],
];

export function quantities() {
  const categories = CATEGORIES.map(([key, short, label, rgb]) => ({ key, short, label, rgb }));
  return {
    omega_s: { key: 'omega_s', label: 'Ωs, static index', short: 'Ωs', unit: '', best: true, zero: true },
    omega_d: { key: 'omega_d', label: 'Ωd at the velocity', short: 'Ωd', unit: '', best: true, zero: true },
    margin: { key: 'margin', label: 'margin Ωd − ωmin', short: 'margin', unit: '', best: true },
    speed_limit: { key: 'speed_limit', label: 'speed limit v*', short: 'v*', unit: 'm/s', best: true, zero: true, needsSpeedLimit: true },
    tension_max: { key: 'tension_max', label: 'largest cable tension', short: 'T max', unit: 'N', zero: true },
    binding: { key: 'binding', label: 'binding constraint', short: 'binding', unit: '', categories },
  };
}

/** The study's spiral in plan view: on the paper's robot (where the study is), or when asked. */
export function studyPath() {
  const paperRobot = JSON.stringify(app.mapperRobot) === JSON.stringify(app.paperValid);
  if (!paperRobot && !$('#workspace-spiral').checked) return null;
  try { return spiralPath(app.state.study, 121); } catch { return null; }
}

/** Draws (or hides) the spiral on the current map, without recomputing it. */
export function showSpiral() {
  app.heatmap.path = studyPath();
  app.heatmap.draw();
}

export function buildWorkspaceForm() {
  const form = $('#workspace-form');
  form.innerHTML = '';
  for (const [key, field, label, unit, integer] of WORKSPACE_FIELDS) {
    const range = integer ? inputLimits().grid : null;
    form.appendChild(fieldRow({ scope: 'grid', field, label, unit, value: app.state.workspace[key], id: `workspace-${key}`, integer, range }));
  }
  const q = quantities();
  form.insertAdjacentHTML('beforeend', `<div class="field"><label for="workspace-model">Cable model</label><select id="workspace-model"><option value="catenary">catenary</option><option value="straight">straight</option></select></div>
    <div class="field"><label for="workspace-quantity">Map of</label><select id="workspace-quantity">${Object.values(q).map((v) => `<option value="${v.key}">${v.label}</option>`).join('')}</select></div>
    <div class="field check"><input type="checkbox" id="workspace-keep"><label for="workspace-keep">Keep this colour scale (compare heights)</label></div>`);
  $('#workspace-model').value = app.state.workspace.model;
  $('#workspace-quantity').value = app.state.workspace.quantity;
}

// ---------------------------------------------------------------- worker pool

const pool = [];
let jobId = 0;

function workers(n) {
  while (pool.length < n) pool.push(new Worker(new URL('./worker.js', import.meta.url), { type: 'module' }));
  return pool.slice(0, n);
}

/** How many workers a map gets: the machine's cores (at least 1, at most 8). */
export const workerCount = () => Math.max(1, Math.min(8, navigator.hardwareConcurrency || 2));

export function readWorkspaceForm() {
  const params = { ...app.state.workspace };
  for (const [key] of WORKSPACE_FIELDS) params[key] = valueOf($(`#workspace-${key}`));
  params.model = $('#workspace-model').value;
  params.quantity = $('#workspace-quantity').value;
  return params;
}

export function computeWorkspace() {
  const { calculator, heatmap, state } = app;
  if (!calculator) return;
  let params;
  let grid;
  try {
    params = readWorkspaceForm();
    grid = calculator.workspaceGrid(params.height, params.nx, params.ny);
    if (params.quantity === 'speed_limit' && params.vx === 0 && params.vy === 0 && params.vz === 0) {
      throw Object.assign(new Error('motion: the speed limit needs a direction of motion: give a velocity'), { field: 'motion' });
    }
    clearErrors('grid');
  } catch (e) {
    // The map of other inputs would read as this one's: it goes, the inputs stay.
    ++jobId;
    heatmap.clear();
    app.results.workspace = null;
    $('#heatmap').dataset.state = 'error';
    $('#workspace-status').textContent = '';
    showError('grid', errorField(e) || 'grid', errorMessage(e));
    return;
  }
  state.workspace = params;
  writeHash();
  const id = ++jobId;
  const robot = calculator.robot();
  const q = quantities();
  const path = studyPath();
  if (!$('#workspace-keep').checked || heatmap.fixedKey !== params.quantity) heatmap.fixed = null;
  heatmap.start(grid, robot.pulleys, state.pose.position, path, q[params.quantity]);
  const canvas = $('#heatmap');
  canvas.dataset.state = 'running';
  const progress = $('#workspace-progress');
  progress.value = 0;
  const started = performance.now();
  const team = workers(Math.min(workerCount(), grid.ny));
  let rows = 0;
  let finished = 0;
  let lastPaint = 0;
  let workerMs = 0;
  team.forEach((worker, k) => {
    worker.onmessage = (event) => {
      const msg = event.data;
      if (msg.id !== id) return;
      if (msg.kind === 'row') {
        heatmap.setRow(msg.row, msg);
        rows += 1;
        progress.value = rows / grid.ny;
        $('#workspace-status').textContent = `row ${rows} / ${grid.ny}`;
        const now = performance.now();
        if (now - lastPaint > 80) { heatmap.paint(); lastPaint = now; numbersShown(); }
      } else if (msg.kind === 'done') {
        workerMs = Math.max(workerMs, msg.elapsed);
        finished += 1;
        if (finished === team.length) done(params, grid, started, workerMs, team.length);
      } else if (msg.kind === 'error') {
        canvas.dataset.state = 'error';
        showError('grid', msg.field || 'grid', msg.message);
      }
    };
    worker.postMessage({ kind: 'map', id, robot, grid, model: params.model, velocity: [params.vx, params.vy, params.vz], speedLimit: params.quantity === 'speed_limit', first: k, step: team.length });
  });
}

function done(params, grid, started, workerMs, count) {
  const { heatmap } = app;
  const wall = performance.now() - started;
  const cells = grid.nx * grid.ny;
  // The counts of `cablestab map`: P feasible, the index defined, within the margin.
  let feasible = 0, stable = 0, within = 0;
  for (let k = 0; k < cells; k++) { feasible += heatmap.flags.feasible[k]; stable += heatmap.feasible[k]; within += heatmap.flags.within_margin[k]; }
  if ($('#workspace-keep').checked && !heatmap.fixed) { heatmap.fixed = heatmap.dataRange(); heatmap.fixedKey = params.quantity; }
  heatmap.paint();
  app.timings.workspace = { worker: workerMs, wall, cells, workers: count };
  app.results.workspace = { grid, params: { ...params }, robot: app.calculator.robot(), values: heatmap.values, feasible: heatmap.feasible, flags: heatmap.flags, speedLimit: params.quantity === 'speed_limit', counts: { feasible, stable, within }, xs: heatmap.xs, ys: heatmap.ys };
  const canvas = $('#heatmap');
  canvas.dataset.state = 'done';
  canvas.dataset.cells = String(cells);
  canvas.dataset.feasible = String(feasible);
  canvas.dataset.stable = String(stable);
  canvas.dataset.within = String(within);
  const percent = (n) => fmt((100 * n) / cells, 3);
  $('#workspace-status').textContent = `${params.nx} × ${params.ny} = ${cells} cells: ${feasible} feasible (${percent(feasible)} %), ${stable} stable, ${within} within the margin (${percent(within)} %), in ${fmt(wall / 1000, 3)} s on ${count} worker${count > 1 ? 's' : ''}`;
}

/** Another quantity of the same map: no recompute. */
export function showQuantity() {
  const { heatmap, state } = app;
  state.workspace.quantity = $('#workspace-quantity').value;
  writeHash();
  if (!heatmap.grid) return;
  // The speed limit is computed only when it is shown: a map without it is made again.
  if (quantities()[state.workspace.quantity].needsSpeedLimit && !(app.results.workspace && app.results.workspace.speedLimit)) {
    computeWorkspace();
    return;
  }
  heatmap.fixed = $('#workspace-keep').checked && heatmap.fixedKey === state.workspace.quantity ? heatmap.fixed : null;
  heatmap.setQuantity(quantities()[state.workspace.quantity], heatmap.fixed);
  if ($('#workspace-keep').checked) keepScale();
}

export function keepScale() {
  const { heatmap } = app;
  if ($('#workspace-keep').checked && heatmap.grid) {
    heatmap.fixed = heatmap.fixed || heatmap.dataRange();
    heatmap.fixedKey = heatmap.quantity.key;
  } else {
    heatmap.fixed = null;
  }
  heatmap.paint();
}
