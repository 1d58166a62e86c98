// Web Worker of the page: rows of the workspace map (each worker of the pool takes
// every n-th row) and the evaluation of a loaded trajectory, so the page stays responsive.

import init, { Calculator, MapCalculator, parseTrajectoryCsv } from './pkg/cablestab_wasm.js';

const ready = init();

function fail(id, error) {
  self.postMessage({ id, kind: 'error', message: String(error && error.message ? error.message : error), field: error && error.field });
}

function map({ id, robot, grid, model, speed, first, step }) {
  const started = performance.now();
  const calculator = new MapCalculator(robot, model);
  try {
    for (let row = first; row < grid.ny; row += step) {
      const r = calculator.row(grid, row, speed);
      self.postMessage({ id, kind: 'row', row, ...r }, [r.x.buffer, r.omega_s.buffer, r.omega_d.buffer, r.tension_max.buffer, r.binding.buffer, r.feasible.buffer]);
    }
  } finally {
    calculator.free();
  }
  self.postMessage({ id, kind: 'done', elapsed: performance.now() - started });
}

function trajectory({ id, robot, name, text, model }) {
  const started = performance.now();
  const { t, poses, speed } = parseTrajectoryCsv(name, text);
  const calculator = new Calculator(robot);
  const mapper = new MapCalculator(robot, model);
  try {
    const series = calculator.trajectory(poses, model);
    const binding = mapper.binding(poses);
    const position = (k) => Float64Array.from(poses, (p) => p.position[k]);
    self.postMessage({ id, kind: 'trajectory', t, x: position(0), y: position(1), z: position(2), speed, binding, series, count: poses.length, elapsed: performance.now() - started });
  } finally {
    calculator.free();
    mapper.free();
  }
}

self.onmessage = async (event) => {
  const job = event.data;
  try {
    await ready;
    if (job.kind === 'map') map(job);
    else if (job.kind === 'trajectory') trajectory(job);
  } catch (error) {
    fail(job.id, error);
  }
};
