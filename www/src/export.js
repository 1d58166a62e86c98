// Exports: JSON carries the core's reports unchanged; every CSV file holds one table
// whose column names carry their units, after a `#` header with the inputs (robot,
// pose, grid, model) that produced it.

import { recordColumns } from './pkg/cablestab_wasm.js';
import { MODELS, app } from './state.js';
import { csv, toJson, trajectoryRows } from './util.js';
import { paper } from './study.js';

const withUnit = (name, unit) => (unit && unit !== '1' ? `${name}_${unit.replace('/', '_per_').replace('²', '2')}` : name);

let COLUMNS = null;
/** The core's pose record columns: names, units and descriptions (never typed here). */
const columns = () => COLUMNS || (COLUMNS = recordColumns());

/** `# key: value` lines; objects as one-line JSON. */
function header(title, inputs) {
  const lines = [`# cablestab ${title}`];
  for (const [key, value] of Object.entries(inputs)) lines.push(`# ${key}: ${typeof value === 'string' ? value : JSON.stringify(value)}`);
  return `${lines.join('\n')}\n`;
}

function robot() {
  return app.calculator ? app.calculator.robot() : app.state.robot;
}

function stripProfiles(report) {
  const { profiles, ...rest } = report;
  return rest;
}

/** The map's velocity [vx, vy, vz], m/s. */
const velocityOf = (params) => [params.vx, params.vy, params.vz];

const EXPORTS = {
  robot: { json: () => robot() },
  pose: {
    json: (r) => ({ straight: stripProfiles(r.pose.straight), catenary: stripProfiles(r.pose.catenary) }),
  },
  'pose-record': {
    csv: (r) => header('pose record of both models (the columns of cablestab batch)', { units: 'SI, in the column names', pose: app.state.pose, robot: robot() }) +
      csv(['model', ...columns().map((c) => withUnit(c.name, c.unit)), 'reason'], MODELS.map((m) => [m, ...r.pose[m].record, r.pose[m].reason || ''])),
  },
  study: {
    keys: () => ['times', 'x', 'y', 'z', 'speed', 'omega_d11', 'omega_d12', 'omega_d21', 'omega_d22', 'epsilon', ...MODELS.flatMap((m) => [1, 2, 3, 4].map((i) => `${m}_T${i}`))],
    json: (r) => ({ ...Object.fromEntries(EXPORTS.study.keys().map((k) => [k, r.study[k]])), summary: r.study.summary }),
    csv: (r) => {
      const keys = EXPORTS.study.keys();
      const units = { times: 's', x: 'm', y: 'm', z: 'm', speed: 'm/s' };
      const names = keys.map((k) => withUnit(k, units[k] || (k.includes('_T') ? 'N' : '')));
      return header('paper study: series along the spiral', { study: app.state.study, robot: robot() }) + csv(names, Array.from(r.study.times, (_, k) => keys.map((key) => r.study[key][k])));
    },
  },
  gra: {
    json: (r) => r.gra,
    csv: (r) => header('paper study: grey relational degrees of Omega_d,22', { zeta: r.gra.zeta, study: app.state.study, robot: robot() }) + csv(['factor', 'degree', 'rank'], r.gra.factors.map((f, i) => [f, r.gra.degrees[i], r.gra.ranks[i]])),
  },
  table3: {
    json: (r) => r.study.summary.tensions,
    csv: (r) => {
      const ref = Object.fromEntries(paper().table3.map((t) => [t.model, t]));
      return header('paper study: Table 3, tension range along the spiral', { study: app.state.study, robot: robot() }) +
        csv(['model', 'min_N', 'max_N', 'paper_min_N', 'paper_max_N'], r.study.summary.tensions.map((t) => [t.model, t.min, t.max, ref[t.model].min, ref[t.model].max]));
    },
  },
  table4: {
    json: (r) => r.study.summary.sensitivity,
    csv: (r) => {
      const sens = r.study.summary.sensitivity;
      const ref = Object.fromEntries(paper().table4.map((t) => [t.factor, t]));
      return header('paper study: Table 4, grey relational sensitivity', { study: app.state.study, robot: robot() }) +
        csv(['factor', ...sens.flatMap((t) => [`degree_zeta_${t.zeta}`, `rank_zeta_${t.zeta}`]), `paper_degree_zeta_${paper().zeta}`, 'paper_rank'], sens[0].factors.map((f, i) => [f, ...sens.flatMap((t) => [t.degrees[i], t.ranks[i]]), ref[f].degree, ref[f].rank]));
    },
  },
  workspace: {
    rows: (w) => {
      const { grid } = w;
      const out = [];
      for (let j = 0; j < grid.ny; j++) {
        for (let i = 0; i < grid.nx; i++) {
          const k = j * grid.nx + i;
          const [x, y] = [w.xs[i], w.ys[j]];
          const f = w.feasible[k] === 1;
          const limit = f && w.speedLimit ? w.values.speed_limit[k] : null;
          out.push([x, y, f ? 1 : 0, f ? w.values.omega_s[k] : null, f ? w.values.omega_d[k] : null, f ? w.values.tension_max[k] : null, w.values.binding[k], f ? w.values.margin[k] : null, w.flags.within_margin[k], limit]);
        }
      }
      return out;
    },
    json: (r) => ({ grid: r.workspace.grid, model: r.workspace.params.model, velocity: velocityOf(r.workspace.params), counts: r.workspace.counts, robot: r.workspace.robot, cells: EXPORTS.workspace.rows(r.workspace).map(([x, y, feasible, omega_s, omega_d, tension_max, binding, margin, within, speed_limit]) => ({ x, y, feasible: feasible === 1, omega_s, omega_d, tension_max, binding, margin, within_margin: within === 1, speed_limit })) }),
    csv: (r) => {
      const w = r.workspace;
      return header('workspace map', { height_m: String(w.grid.height), model: w.params.model, velocity_m_per_s: velocityOf(w.params), grid: w.grid, binding_codes: 'feasible=0, T_min=1, T_max=2, sag ratio=3, equilibrium=4, Q infeasible=5, unusable=6', robot: w.robot }) +
        csv(['x_m', 'y_m', 'feasible', 'omega_s', 'omega_d', 'tension_max_N', 'binding', 'margin', 'within_margin', 'speed_limit_m_per_s'], EXPORTS.workspace.rows(w));
    },
  },
  cable: {
    json: (r) => ({ input: app.state.cable, result: r.cable }),
    csv: (r) => {
      const units = { horizontal_force: 'N', tension_effector: 'N', tension_pulley: 'N', vertical_force_effector: 'N', length: 'm', sag: 'm' };
      const scalar = Object.entries(r.cable).filter(([, v]) => typeof v === 'number');
      return header('single cable: state', { input: app.state.cable }) + csv(['quantity', 'value', 'unit'], scalar.map(([k, v]) => [k, v, units[k] || '']));
    },
  },
  'cable-profile': {
    csv: (r) => header('single cable: profile (height above the low end)', { input: app.state.cable }) + csv(['horizontal_distance_m', 'height_m'], r.cable.profile),
  },
  trajectory: {
    json: (r) => { const t = r.trajectory; return { file: t.name, model: t.model, t: t.t, series: t.series, binding: t.binding, gra: t.gra }; },
    csv: (r) => EXPORTS.trajectory.head(r) + trajectoryRows(r.trajectory, columns()),
    /** The header lines and column names of the trajectory CSV (its rows: `trajectoryRows`). */
    head: (r) => {
      const t = r.trajectory;
      return header('trajectory', { file: t.name, model: t.model, empty_cells: 'a quantity that does not exist at that pose (P infeasible, or the index undefined); see reason', binding_codes: 'feasible=0, T_min=1, T_max=2, sag ratio=3, equilibrium=4, Q infeasible=5, unusable=6', robot: t.robot }) +
        csv(['t_s', 'x_m', 'y_m', 'z_m', 'speed_m_per_s', ...columns().map((c) => withUnit(c.name, c.unit)), 'binding', 'reason'], []);
    },
  },
};

const NEEDS = { pose: 'pose', 'pose-record': 'pose', study: 'study', gra: 'gra', table3: 'study', table4: 'study', workspace: 'workspace', cable: 'cable', 'cable-profile': 'cable', trajectory: 'trajectory' };

/** The header lines and column names of the trajectory CSV, or '' without a trajectory. */
export const trajectoryHead = () => (app.results.trajectory ? EXPORTS.trajectory.head(app.results) : '');

/** The text of export `kind` in `format` ("json" or "csv"), or '' when there is nothing yet. */
export function exportText(kind, format = 'json') {
  const entry = EXPORTS[kind];
  if (!entry || !entry[format]) return '';
  const need = NEEDS[kind];
  if (need && !app.results[need]) return '';
  const out = entry[format](app.results);
  return format === 'json' ? toJson(out) : out;
}
