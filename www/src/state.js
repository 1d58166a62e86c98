// The page's state: defaults, the URL hash (only what differs from the defaults),
// the current calculator and the last results of every view.

import { clone, debounce, diff, merge } from './util.js';

export const MODELS = ['straight', 'catenary'];
export const VIEWS = ['pose', 'study', 'workspace', 'trajectory', 'plan', 'cable'];
const KEYS = ['robot', 'pose', 'study', 'workspace', 'cable'];

/** The page's defaults; the paper's pose, spiral and cable weight are the core's (setPaperDefaults). */
export const DEFAULTS = {
  view: 'pose',
  pose: null,
  study: { spiral: null, duration: 10, samples: 1001 },
  zeta: 0.5,
  workspace: { height: 10, nx: 201, ny: 181, model: 'catenary', quantity: 'omega_s', vx: 0, vy: 0, vz: 0, keepScale: false },
  cable: { span: 100, rise: 13, weight: null, given: 'horizontal_force', value: 800 },
  trajectory: { model: 'catenary' },
  model3d: 'catenary',
};

/** Fills in the paper's defaults from the core (`paperDefaults()` of the module), once it is loaded. */
export function setPaperDefaults({ pose, spiral, cable_weight }) {
  // The pose in the order of its form (the URL and the exports write it so).
  const { position, velocity, acceleration, external_force } = pose;
  DEFAULTS.pose = { position, velocity, acceleration, external_force };
  DEFAULTS.study.spiral = spiral;
  DEFAULTS.cable.weight = cable_weight;
}

/** Mutable page state shared by the views. */
export const app = {
  paperRobot: null,
  state: null,
  calculator: null,
  results: { pose: null, study: null, gra: null, workspace: null, cable: null, trajectory: null, plan: null },
  timings: { load: null, firstNumbers: null, study: [], studyRender: [], workspace: null, trajectory: null },
};

/** Records when the first numbers of any view reached the screen. */
export function numbersShown() {
  if (app.timings.firstNumbers === null) app.timings.firstNumbers = performance.now();
}

export function readHash() {
  const params = new URLSearchParams(location.hash.slice(1));
  const s = clone(DEFAULTS);
  s.robot = clone(app.paperRobot);
  const json = (key) => {
    try { return params.has(key) ? JSON.parse(params.get(key)) : undefined; } catch { return undefined; }
  };
  if (VIEWS.includes(params.get('view'))) s.view = params.get('view');
  for (const key of KEYS) {
    const patch = json(key);
    if (patch && typeof patch === 'object') s[key] = merge(s[key], patch);
  }
  const zeta = Number(params.get('zeta'));
  if (params.has('zeta') && zeta > 0 && zeta <= 1) s.zeta = zeta;
  if (MODELS.includes(params.get('model3d'))) s.model3d = params.get('model3d');
  return s;
}

export const writeHash = debounce(() => {
  const { state } = app;
  const params = new URLSearchParams();
  params.set('view', state.view);
  const base = { ...DEFAULTS, robot: app.paperRobot };
  for (const key of KEYS) {
    const d = diff(state[key], base[key]);
    if (d !== undefined) params.set(key, JSON.stringify(d));
  }
  if (state.zeta !== DEFAULTS.zeta) params.set('zeta', String(state.zeta));
  if (state.model3d !== DEFAULTS.model3d) params.set('model3d', state.model3d);
  history.replaceState(null, '', `#${params.toString()}`);
}, 150);

export const errorField = (e) => (e && e.field) || null;
export const errorMessage = (e) => {
  // A trap would mean a bug in the core (the bindings never panic by design).
  if (e instanceof WebAssembly.RuntimeError) return `internal error in the core, please report it: ${e.message}`;
  return (e && e.message) || String(e);
};
