// Web Worker of the workspace map: builds a Calculator for the robot and computes the
// map row by row, posting each row (with progress) so the page stays responsive.

import init, { Calculator } from './pkg/cablestab_wasm.js';

const ready = init();

self.onmessage = async (event) => {
  const { id, robot, grid, model } = event.data;
  try {
    await ready;
    const started = performance.now();
    const calculator = new Calculator(robot);
    for (let row = 0; row < grid.ny; row++) {
      const r = calculator.workspaceRow(grid, model, row);
      self.postMessage(
        { id, kind: 'row', row, y: r.y, x: r.x, omega_s: r.omega_s, feasible: r.feasible, done: row + 1, total: grid.ny },
        [r.x.buffer, r.omega_s.buffer, r.feasible.buffer],
      );
    }
    calculator.free();
    self.postMessage({ id, kind: 'done', elapsed: performance.now() - started });
  } catch (error) {
    self.postMessage({ id, kind: 'error', message: String(error && error.message ? error.message : error), field: error && error.field });
  }
};
