// Web Worker of the page: rows of the workspace map (each worker of the pool takes
// every n-th row), the evaluation of a loaded trajectory in chunks with its progress,
// the CSV of those results, and the Plan card's plan, so the page stays responsive.

import init, { Calculator, MapCalculator, parseTrajectoryCsv, planPath, recordColumns } from './pkg/cablestab_wasm.js';
import { trajectoryRows } from './util.js';
import { graOfVarying } from './gra.js';

const ready = init();
/** Poses of one chunk, each chunk warm-started within itself: the chunks of `cablestab batch`. */
const CHUNK = 1024;
/** The last trajectory evaluated, kept for its export. */
let last = null;

function fail(id, error) {
  self.postMessage({ id, kind: 'error', message: String(error && error.message ? error.message : error), field: error && error.field });
}

/** The series of a map row (the core's cells), transferred to the page. */
const ROW_SERIES = ['x', 'omega_s', 'omega_d', 'margin', 'speed_limit', 'tension_max', 'binding', 'feasible', 'stable', 'within_margin'];

function map({ id, robot, grid, model, velocity, speedLimit, first, step }) {
  const started = performance.now();
  const calculator = new MapCalculator(robot, model);
  try {
    for (let row = first; row < grid.ny; row += step) {
      const r = calculator.row(grid, row, velocity, speedLimit);
      self.postMessage({ id, kind: 'row', row, ...r }, ROW_SERIES.map((k) => r[k].buffer));
    }
  } finally {
    calculator.free();
  }
  self.postMessage({ id, kind: 'done', elapsed: performance.now() - started });
}

/** Copies the chunk's series (and their masks) into the whole trajectory's. */
function gather(into, part, offset, n) {
  for (const name of Object.keys(part)) {
    if (name === 'reason') into.reason.push(...part.reason);
    else if (name === 'binding') into.binding.set(part.binding, offset);
    else if (name === 'defined') for (const [k, mask] of Object.entries(part.defined)) into.defined[k].set(mask, offset);
    else into[name].set(part[name], offset);
  }
  return n;
}

function trajectory({ id, robot, name, text, model, zeta, factors }) {
  const started = performance.now();
  const { t, poses, speed } = parseTrajectoryCsv(name, text);
  const total = poses.length;
  self.postMessage({ id, kind: 'progress', done: 0, total });
  const calculator = new Calculator(robot);
  const names = recordColumns().map((c) => c.name);
  const binding = new Uint8Array(total);
  const series = { reason: [], defined: {}, binding };
  for (const c of names) { series[c] = new Float64Array(total); series.defined[c] = new Uint8Array(total); }
  try {
    // One solve per pose: its record and its binding-constraint code together.
    for (let a = 0; a < total; a += CHUNK) {
      const chunk = poses.slice(a, Math.min(total, a + CHUNK));
      gather(series, calculator.trajectory(chunk, model), a, chunk.length);
      self.postMessage({ id, kind: 'progress', done: a + chunk.length, total });
    }
  } finally {
    calculator.free();
  }
  delete series.binding;
  const position = (k) => Float64Array.from(poses, (p) => p.position[k]);
  const result = { t, x: position(0), y: position(1), z: position(2), speed, binding, series };
  // The grey relational analysis of its factors against Omega_d, here rather than on the page.
  let analysis = null;
  try {
    analysis = { zeta, ...graOfVarying(series.omega_d, [result.x, result.y, result.z, series.T1, series.T2, series.T3, series.T4, speed], factors, zeta) };
  } catch {
    analysis = null; // the page makes it again and shows its error
  }
  last = { id, result };
  const buffers = [t, result.x, result.y, result.z, speed, binding, ...names.flatMap((c) => [series[c], series.defined[c]])].map((a) => a.buffer);
  // The arrays go to the page (transferred, not copied); the worker keeps a copy for the export.
  last.result = structuredClone(result);
  self.postMessage({ id, kind: 'trajectory', ...result, analysis, count: total, elapsed: performance.now() - started }, buffers);
}

/** The map calculators of the reference cells, per model, for the robot they were made for. */
let references = { robot: null, models: new Map() };

/** The most stable cell of an nx x ny map at `height` (the pose card's reference). */
function best({ id, robot, model, height, nx, ny }) {
  const key = JSON.stringify(robot);
  if (references.robot !== key) {
    for (const old of references.models.values()) old.free();
    references = { robot: key, models: new Map() };
  }
  if (!references.models.has(model)) references.models.set(model, new MapCalculator(robot, model));
  self.postMessage({ id, kind: 'best', best: references.models.get(model).bestOmegaS(height, nx, ny) });
}

/** The CSV of the last trajectory: `head` (the page's header lines and column names) and its rows. */
function exportTrajectory({ id, head, forId }) {
  if (!last || last.id !== forId) throw new Error('the trajectory to export is no longer in the worker: load it again');
  const text = head + trajectoryRows(last.result, recordColumns());
  self.postMessage({ id, kind: 'export', blob: new Blob([text], { type: 'text/csv' }) });
}

/** The fastest safe plan along a path (the Plan card), off the page's thread. */
function plan({ id, robot, input }) {
  const started = performance.now();
  const result = planPath(robot, input);
  self.postMessage({ id, kind: 'plan', result, elapsed: performance.now() - started });
}

self.onmessage = async (event) => {
  const job = event.data;
  try {
    await ready;
    if (job.kind === 'map') map(job);
    else if (job.kind === 'trajectory') trajectory(job);
    else if (job.kind === 'export-trajectory') exportTrajectory(job);
    else if (job.kind === 'best') best(job);
    else if (job.kind === 'plan') plan(job);
  } catch (error) {
    fail(job.id, error);
  }
};
