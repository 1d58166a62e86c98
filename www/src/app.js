// The browser calculator: the cablestab core (WebAssembly) behind a robot form, a pose
// calculator, the paper's study, a workspace map and a single-cable calculator. The
// whole state lives in the URL hash, so a link reproduces the view.

import init, { Calculator, defaultRobot, graSequences, solveCable, validateRobot } from './pkg/cablestab_wasm.js';
import uPlot from './vendor/uPlot.esm.js';
import { Heatmap } from './heatmap.js';
import { View3D } from './view3d.js';
import { CABLE_COLOURS, clone, csv, debounce, diff, download, fmt, merge, parseNumber, toJson } from './util.js';

const $ = (sel, root = document) => root.querySelector(sel);
const $$ = (sel, root = document) => [...root.querySelectorAll(sel)];

// Paper values (SPEC 8.7, 8.8) shown beside ours.
const PAPER_TABLE3 = { catenary: [565, 5100], straight: [125, 1000] };
const PAPER_TABLE4 = { x: [0.652, 7], y: [0.5491, 8], z: [0.7774, 6], T1: [0.8992, 4], T2: [0.9361, 1], T3: [0.9205, 3], T4: [0.9339, 2], v: [0.8051, 5] };
const FACTORS = ['x', 'y', 'z', 'T1', 'T2', 'T3', 'T4', 'v'];
const MODELS = ['straight', 'catenary'];

const timings = { load: null, firstNumbers: null, study: [], studyRender: [], workspace: null };
window.cablestab = { timings, export: (kind, format) => exportText(kind, format), ready: false };

let PAPER_ROBOT = null;
const DEFAULTS = {
  view: 'pose',
  pose: { position: [28.5, 20, 10], velocity: [0, 2 * Math.PI, 0], acceleration: [-0.4 * Math.PI ** 2, 0, -0.2], external_force: [0, 0, 0] },
  study: { spiral: { radius: 10, angular_speed: 0.2 * Math.PI, centre: [18.5, 20], start_height: 10, start_speed: 0, acceleration: -0.2 }, duration: 10, samples: 1001 },
  zeta: 0.5,
  workspace: { height: 10, nx: 201, ny: 181, model: 'catenary' },
  cable: { span: 100, rise: 13, weight: 0.188 * 9.8, given: 'horizontal_force', value: 800 },
  model3d: 'catenary',
};

let state = null;
let calculator = null;
const results = { pose: null, study: null, gra: null, workspace: null, cable: null };

// ---------------------------------------------------------------- URL state

function readHash() {
  const params = new URLSearchParams(location.hash.slice(1));
  const s = clone(DEFAULTS);
  s.robot = clone(PAPER_ROBOT);
  const json = (key) => {
    try { return params.has(key) ? JSON.parse(params.get(key)) : undefined; } catch { return undefined; }
  };
  if (['pose', 'study', 'workspace', 'cable'].includes(params.get('view'))) s.view = params.get('view');
  for (const key of ['robot', 'pose', 'study', 'workspace', 'cable']) {
    const patch = json(key);
    if (patch && typeof patch === 'object') s[key] = merge(s[key], patch);
  }
  const zeta = Number(params.get('zeta'));
  if (params.has('zeta') && zeta > 0 && zeta <= 1) s.zeta = zeta;
  if (MODELS.includes(params.get('model3d'))) s.model3d = params.get('model3d');
  return s;
}

const writeHash = debounce(() => {
  const params = new URLSearchParams();
  params.set('view', state.view);
  const base = { ...DEFAULTS, robot: PAPER_ROBOT };
  for (const key of ['robot', 'pose', 'study', 'workspace', 'cable']) {
    const d = diff(state[key], base[key]);
    if (d !== undefined) params.set(key, JSON.stringify(d));
  }
  if (state.zeta !== DEFAULTS.zeta) params.set('zeta', String(state.zeta));
  if (state.model3d !== DEFAULTS.model3d) params.set('model3d', state.model3d);
  history.replaceState(null, '', `#${params.toString()}`);
}, 150);

// ---------------------------------------------------------------- errors beside fields

/** Shows `message` at the error slot that best matches the dotted `field`. */
function showError(scope, field, message) {
  clearErrors(scope);
  let key = field || scope;
  let slot = null;
  while (key) {
    slot = $(`[data-error="${CSS.escape(key)}"]`);
    if (slot) break;
    const cut = Math.max(key.lastIndexOf('.'), key.lastIndexOf('['));
    key = cut > 0 ? key.slice(0, cut) : '';
  }
  slot = slot || $(`[data-error="${scope}"]`);
  if (scope === 'robot') document.body.classList.add('robot-invalid');
  if (slot) {
    slot.textContent = message;
    slot.classList.add('shown');
  }
  for (const input of $$(`[data-field]`)) {
    const f = input.dataset.field;
    if (field && (f === field || f.startsWith(`${field}.`) || f.startsWith(`${field}[`))) input.classList.add('invalid');
  }
}

function clearErrors(scope) {
  if (scope === 'robot') document.body.classList.remove('robot-invalid');
  for (const slot of $$(`[data-error]`)) {
    const key = slot.dataset.error;
    if (key === scope || key.startsWith(`${scope}.`) || key.startsWith(`${scope}[`)) {
      slot.textContent = '';
      slot.classList.remove('shown');
    }
  }
  for (const input of $$(`[data-field]`)) {
    if (input.dataset.field.startsWith(scope)) input.classList.remove('invalid');
  }
}

const errorField = (e) => (e && e.field) || null;
const errorMessage = (e) => {
  // A trap would mean a bug in the core (the bindings never panic by design).
  if (e instanceof WebAssembly.RuntimeError) return `internal error in the core, please report it: ${e.message}`;
  return (e && e.message) || String(e);
};

// ---------------------------------------------------------------- forms

function numberInput(field, value, attrs = {}) {
  const input = document.createElement('input');
  input.type = 'text';
  input.inputMode = 'decimal';
  input.dataset.field = field;
  input.value = value === null || value === undefined ? '' : String(value);
  input.spellcheck = false;
  for (const [k, v] of Object.entries(attrs)) input.setAttribute(k, v);
  return input;
}

const ROBOT_SCALARS = [
  ['cable_density', 'cable density ρ', 'kg/m'],
  ['end_effector_mass', 'effector mass m_p', 'kg'],
  ['tension_min', 'min tension T_min', 'N'],
  ['tension_max', 'max tension T_max', 'N'],
  ['sag_ratio_max', 'sag/span limit r_max', ''],
  ['gravity', 'gravity g', 'm/s²'],
  ['speed_max', 'max speed v_max', 'm/s'],
  ['midline_top', 'midline top z_M', 'm'],
];

function buildRobotForm() {
  const rows = $('#pulley-rows');
  rows.innerHTML = '';
  state.robot.pulleys.forEach((b, i) => {
    const tr = document.createElement('tr');
    tr.innerHTML = `<th><span class="dot" style="background:${CABLE_COLOURS[i]}"></span>B${i + 1}</th>`;
    ['x', 'y', 'z'].forEach((axis, k) => {
      const td = document.createElement('td');
      td.appendChild(numberInput(`robot.pulleys[${i + 1}].${axis}`, b[k], { 'aria-label': `pulley ${i + 1} ${axis}` }));
      tr.appendChild(td);
    });
    rows.appendChild(tr);
    const err = document.createElement('tr');
    err.innerHTML = `<td colspan="4"><div class="error" data-error="robot.pulleys[${i + 1}]"></div></td>`;
    rows.appendChild(err);
  });
  const scalars = $('#robot-scalars');
  scalars.querySelectorAll('.field').forEach((n) => n.remove());
  for (const [key, label, unit] of ROBOT_SCALARS) {
    const div = document.createElement('div');
    div.className = 'field';
    const placeholder = key === 'midline_top' ? { placeholder: 'computed' } : {};
    div.innerHTML = `<label>${label.replace(/_(\w+)/, '<sub>$1</sub>')}</label>`;
    const input = numberInput(`robot.${key}`, state.robot[key], { 'aria-label': label, ...placeholder });
    div.appendChild(input);
    div.insertAdjacentHTML('beforeend', `<span class="unit">${unit}</span><div class="error" data-error="robot.${key}"></div>`);
    scalars.appendChild(div);
  }
  const weights = $('#weights-row');
  weights.innerHTML = '';
  for (const key of ['p1', 'p2', 'q1', 'q2']) {
    const label = document.createElement('label');
    label.innerHTML = `${key[0]}<sub>${key[1]}</sub>`;
    label.appendChild(numberInput(`robot.weights.${key}`, state.robot.weights[key], { 'aria-label': `weight ${key}` }));
    weights.appendChild(label);
  }
}

function readRobotForm() {
  const spec = clone(state.robot);
  for (const input of $$('#robot-form [data-field]')) {
    const f = input.dataset.field;
    let m;
    if ((m = f.match(/^robot\.pulleys\[(\d)\]\.([xyz])$/))) {
      spec.pulleys[Number(m[1]) - 1]['xyz'.indexOf(m[2])] = parseNumber(input.value);
    } else if ((m = f.match(/^robot\.weights\.(\w+)$/))) {
      spec.weights[m[1]] = parseNumber(input.value);
    } else {
      const key = f.slice('robot.'.length);
      spec[key] = key === 'midline_top' && input.value.trim() === '' ? null : parseNumber(input.value);
    }
  }
  return spec;
}

const VECTOR_ROWS = [
  ['position', 'position P', 'm'],
  ['velocity', 'velocity v', 'm/s'],
  ['acceleration', 'acceleration a', 'm/s²'],
  ['external_force', 'external force f_e', 'N'],
];

function buildPoseForm() {
  const form = $('#pose-form');
  form.innerHTML = '<div class="vhead"><span></span><span>x</span><span>y</span><span>z</span><span></span></div>';
  for (const [key, label, unit] of VECTOR_ROWS) {
    const row = document.createElement('div');
    row.className = 'vrow';
    row.innerHTML = `<label>${label.replace(/_(\w+)/, '<sub>$1</sub>')}</label>`;
    ['x', 'y', 'z'].forEach((axis, k) => row.appendChild(numberInput(`pose.${key}.${axis}`, state.pose[key][k], { 'aria-label': `${key} ${axis}`, id: `pose-${key}-${axis}` })));
    row.insertAdjacentHTML('beforeend', `<span class="unit">${unit}</span>`);
    form.appendChild(row);
    form.insertAdjacentHTML('beforeend', `<div class="error" data-error="pose.${key}"></div>`);
  }
  const t = document.createElement('div');
  t.className = 'vrow spiral-pick';
  t.innerHTML = '<label>on the paper spiral at t</label>';
  const ti = numberInput('spiral.t', '', { placeholder: 's', 'aria-label': 'spiral time' });
  t.appendChild(ti);
  t.insertAdjacentHTML('beforeend', '<button type="button" class="ghost" id="pose-from-spiral">Set pose</button>');
  form.appendChild(t);
}

function readPoseForm() {
  const pose = clone(state.pose);
  for (const [key] of VECTOR_ROWS) {
    ['x', 'y', 'z'].forEach((axis, k) => { pose[key][k] = parseNumber($(`#pose-${key}-${axis}`).value); });
  }
  return pose;
}

const STUDY_FIELDS = [
  ['spiral.acceleration', 'vertical acceleration a', 'm/s²'],
  ['duration', 'duration', 's'],
  ['samples', 'samples', ''],
  ['spiral.radius', 'radius R', 'm'],
  ['spiral.angular_speed', 'angular speed ω', 'rad/s'],
  ['spiral.centre.0', 'centre x₀', 'm'],
  ['spiral.centre.1', 'centre y₀', 'm'],
  ['spiral.start_height', 'start height z₀', 'm'],
  ['spiral.start_speed', 'start speed v₀', 'm/s'],
];

const WORKSPACE_FIELDS = [
  ['height', 'height z', 'm'],
  ['nx', 'cells in x', ''],
  ['ny', 'cells in y', ''],
];

const CABLE_FIELDS = [
  ['span', 'horizontal span l', 'm'],
  ['rise', 'rise c (high end above low end)', 'm'],
  ['weight', 'weight per metre w = ρg', 'N/m'],
  ['value', 'horizontal force H', 'N'],
];

const getPath = (obj, path) => path.split('.').reduce((o, k) => (o == null ? o : o[k]), obj);
function setPath(obj, path, value) {
  const keys = path.split('.');
  const last = keys.pop();
  const target = keys.reduce((o, k) => o[k], obj);
  target[last] = value;
}

function buildParamForm(form, scope, fields, values) {
  form.innerHTML = '';
  for (const [path, label, unit] of fields) {
    const div = document.createElement('div');
    div.className = 'field';
    div.innerHTML = `<label>${label}</label>`;
    div.appendChild(numberInput(`${scope}.${path}`, getPath(values, path), { 'aria-label': label, id: `${scope}-${path.replace(/\./g, '-')}` }));
    div.insertAdjacentHTML('beforeend', `<span class="unit">${unit}</span>`);
    form.appendChild(div);
  }
}

function readParamForm(scope, fields, values) {
  const out = clone(values);
  for (const [path] of fields) setPath(out, path, parseNumber($(`#${scope}-${path.replace(/\./g, '-')}`).value));
  return out;
}

// ---------------------------------------------------------------- robot

function applyRobot(spec) {
  try {
    const robot = validateRobot(spec);
    const next = new Calculator(robot);
    if (calculator) calculator.free();
    calculator = next;
    clearErrors('robot');
    state.robot = spec;
    const top = calculator.midlineTop();
    const r = calculator.robot();
    $('#midline-info').innerHTML = `midline (${fmt((r.pulleys[0][0] + r.pulleys[1][0] + r.pulleys[2][0] + r.pulleys[3][0]) / 4, 4)}, ${fmt((r.pulleys[0][1] + r.pulleys[1][1] + r.pulleys[2][1] + r.pulleys[3][1]) / 4, 4)}) m; z<sub>M</sub> = ${fmt(top.straight, 6)} m (straight), ${fmt(top.catenary, 6)} m (catenary)`;
    results.study = null;
    results.workspace = null;
    writeHash();
    return true;
  } catch (e) {
    showError('robot', errorField(e), errorMessage(e));
    return false;
  }
}

// ---------------------------------------------------------------- pose

/** Records when the first numbers of any view reached the screen. */
function numbersShown() {
  if (timings.firstNumbers === null) timings.firstNumbers = performance.now();
}

function computePose() {
  if (!calculator) return;
  const pose = readPoseForm();
  try {
    const both = calculator.poseBoth(pose);
    clearErrors('pose');
    state.pose = pose;
    results.pose = both;
    renderPose(both);
    writeHash();
    numbersShown();
  } catch (e) {
    showError('pose', errorField(e), errorMessage(e));
  }
}

const CABLE_ROWS = [
  ['tension_effector', 'T<sub>P</sub> tension at P', 'N'],
  ['tension_pulley', 'T<sub>B</sub> tension at pulley', 'N'],
  ['horizontal_force', 'H horizontal force', 'N'],
  ['vertical_force_effector', 'V<sub>P</sub> vertical force on P', 'N'],
  ['slope_effector', 'tan γ<sub>P</sub> slope at P', ''],
  ['slope_pulley', 'tan γ<sub>B</sub> slope at pulley', ''],
  ['length', 'L cable length', 'm'],
  ['sag', 'd sag', 'm'],
  ['sag_ratio', 'd / l sag ratio', ''],
];

function cell(value, key, digits = 6) {
  const v = value === null || value === undefined ? '' : ` data-value="${value}"`;
  return `<td data-key="${key}"${v}>${fmt(value, digits)}</td>`;
}

function renderPose(both) {
  let html = '<thead><tr><th rowspan="2">quantity</th>';
  for (const m of MODELS) html += `<th colspan="4" class="group ${m}">${m === 'straight' ? 'straight (s = 1)' : 'catenary (s = 2)'}</th>`;
  html += '</tr><tr>';
  for (const m of MODELS) for (let i = 0; i < 4; i++) html += `<th class="${m}"><span class="dot" style="background:${CABLE_COLOURS[i]}"></span>cable ${i + 1}</th>`;
  html += '</tr></thead><tbody>';
  for (const [key, label, unit] of CABLE_ROWS) {
    html += `<tr><th>${label}${unit ? ` <span class="unit">(${unit})</span>` : ''}</th>`;
    for (const m of MODELS) {
      const d = both[m].distribution;
      for (let i = 0; i < 4; i++) html += d ? cell(d.cables[i][key], `${m}.${key}.${i}`) : `<td class="na">—</td>`;
    }
    html += '</tr>';
  }
  html += '<tr class="meta"><th>solver</th>';
  for (const m of MODELS) {
    const d = both[m].distribution;
    const inf = both[m].infeasibility;
    html += d
      ? `<td colspan="4">residual ${fmt(d.residual, 2)} · λ = ${fmt(d.lambda, 6)} N in [${fmt(d.lambda_interval[0], 5)}, ${fmt(d.lambda_interval[1], 5)}] · ${d.iterations} Newton steps</td>`
      : `<td colspan="4" class="warn">infeasible: ${inf ? inf.binding.map(bindingText).join(', ') : 'no distribution'}</td>`;
  }
  html += '</tr></tbody>';
  $('#cable-table').innerHTML = html;

  const S = (m) => both[m].stability;
  const rows = [
    ['R<sub>Th</sub> horizontal tension factor', (m) => S(m).factors.tension_horizontal, 'tension_horizontal'],
    ['R<sub>sh</sub> horizontal position factor', (m) => S(m).factors.position_horizontal, 'position_horizontal'],
    ['R<sub>Tv</sub> vertical tension factor', (m) => S(m).factors.tension_vertical, 'tension_vertical'],
    ['R<sub>sv</sub> vertical position factor', (m) => S(m).factors.position_vertical, 'position_vertical'],
    ['Ω<sub>s</sub> static index', (m) => S(m).omega_s, 'omega_s'],
    ['f(v) velocity factor', (m) => S(m).velocity_factor, 'velocity_factor'],
    ['Ω<sub>d</sub> dynamic index', (m) => S(m).omega_d, 'omega_d'],
  ];
  let st = '<thead><tr><th></th><th class="straight">straight</th><th class="catenary">catenary</th></tr></thead><tbody>';
  for (const [label, get, key] of rows) st += `<tr><th>${label}</th>${MODELS.map((m) => cell(get(m), `${m}.${key}`)).join('')}</tr>`;
  st += `<tr><th>weakest cable</th>${MODELS.map((m) => `<td>${S(m).weakest_cable === null ? '—' : S(m).weakest_cable + 1}</td>`).join('')}</tr>`;
  st += `<tr><th>flags</th>${MODELS.map((m) => `<td>${flagText(S(m).flags)}</td>`).join('')}</tr></tbody>`;
  $('#stability-table').innerHTML = st;
  const scale = Math.max(1, ...rows.flatMap(([, get]) => MODELS.map((m) => get(m) || 0)));
  const short = ['R<sub>Th</sub>', 'R<sub>sh</sub>', 'R<sub>Tv</sub>', 'R<sub>sv</sub>', 'Ω<sub>s</sub>', 'f(v)', 'Ω<sub>d</sub>'];
  $('#factor-bars').innerHTML = '<div class="key"><span><b style="background:var(--straight)"></b>straight</span><span><b style="background:var(--catenary)"></b>catenary</span><span>scale 0 – ' + fmt(scale, 3) + '</span></div>' +
    rows.map(([, get], k) => `<div class="frow"><span>${short[k]}</span><div class="pair">${MODELS.map((m) => `<i class="${m}" style="width:${(Math.max(0, get(m) || 0) / scale) * 100}%"></i>`).join('')}</div></div>`).join('');

  $('#big-numbers').innerHTML = MODELS.map((m) => {
    const s = S(m);
    const ok = s.flags.stable;
    const pct = Math.max(0, Math.min(1, s.omega_d)) * 100;
    return `<div class="big ${ok ? '' : 'bad'}"><div class="label">Ω<sub>d</sub> ${m}</div>
      <div class="value" data-key="${m}.omega_d.big" data-value="${s.omega_d}">${ok ? fmt(s.omega_d, 4) : 'infeasible'}</div>
      <div class="gauge"><i style="width:${pct}%"></i></div>
      <div class="label small">Ω<sub>s</sub> ${fmt(s.omega_s, 4)} · f(v) ${fmt(s.velocity_factor, 4)}</div></div>`;
  }).join('');
  render3d();
}

function bindingText(c) {
  const n = c.cable === undefined ? '' : ` on cable ${c.cable + 1}`;
  return { tension_min: `T_min${n}`, tension_max: `T_max${n}`, sag_ratio: `sag ratio r_max${n}`, equilibrium: 'equilibrium' }[c.kind] || c.kind;
}

function flagText(f) {
  const out = [];
  if (!f.stable) out.push('<span class="warn">no index (infeasible at P or Q)</span>');
  if (f.speed_exceeded) out.push('<span class="warn">|v| > v_max</span>');
  if (f.index_outside_unit) out.push('<span class="warn">outside [0, 1]</span>');
  return out.length ? out.join(' ') : '<span class="okay">none</span>';
}

function render3d() {
  if (!results.pose || !view3d) return;
  const report = results.pose[state.model3d];
  const robot = calculator.robot();
  let cables = null;
  let range = [0, 1];
  if (report.distribution && report.profiles) {
    cables = report.profiles.map((points, i) => ({ points, H: report.distribution.cables[i].horizontal_force }));
    const all = report.distribution.cables.flatMap((c) => [c.tension_effector, c.tension_pulley]);
    range = [Math.min(...all), Math.max(...all)];
  }
  view3d.setScene({ pulleys: robot.pulleys, position: report.pose.position, cables, tensionRange: range });
}

// ---------------------------------------------------------------- study

const plots = {};

function plotWidth(el) {
  return Math.max(280, el.clientWidth - 4);
}

function makePlot(key, el, opts, data) {
  if (plots[key] && plots[key].series.length === opts.series.length) {
    plots[key].setData(data);
    return;
  }
  if (plots[key]) plots[key].destroy();
  plots[key] = new uPlot({ width: plotWidth(el), height: 260, scales: { x: { time: false } }, ...opts }, data, el);
}

function computeStudy() {
  if (!calculator) return;
  const params = readParamForm('study', STUDY_FIELDS, state.study);
  params.samples = Math.round(params.samples);
  const t0 = performance.now();
  try {
    const study = calculator.paperStudy(params);
    const t1 = performance.now();
    timings.study.push(t1 - t0);
    clearErrors('study');
    state.study = params;
    results.study = study;
    renderStudy();
    timings.studyRender.push(performance.now() - t0);
    numbersShown();
    $('#study-info').textContent = `${params.samples} samples × 2 models solved in ${fmt(t1 - t0, 3)} ms (rendered in ${fmt(performance.now() - t0, 3)} ms); z_M = ${fmt(study.summary.midline_top[0], 6)} m straight, ${fmt(study.summary.midline_top[1], 6)} m catenary`;
    writeHash();
  } catch (e) {
    let field = errorField(e);
    if (field && !field.startsWith('study')) field = `study.${field}`.replace(/\.centre\.x$/, '.centre.0').replace(/\.centre\.y$/, '.centre.1');
    showError('study', field, errorMessage(e));
  }
}

function renderStudy() {
  const s = results.study;
  const t = s.times;
  const axes = (label) => [{ label: 'time t (s)' }, { label, size: 60 }];
  const tSeries = [{ label: 't (s)' }];
  const tData = [t];
  for (const m of MODELS) {
    for (let i = 0; i < 4; i++) {
      tSeries.push({ label: `T${i + 1} ${m}`, stroke: CABLE_COLOURS[i], width: m === 'catenary' ? 2 : 1.5, dash: m === 'straight' ? [6, 4] : undefined, value: (u, v) => fmt(v, 5) });
      tData.push(s[`${m}_T${i + 1}`]);
    }
  }
  makePlot('tensions', $('#plot-tensions'), { series: tSeries, axes: axes('N'), legend: { live: true } }, tData);
  const names = [['omega_d11', 'Ω11 straight, no f(v)', '#60a5fa', [6, 4]], ['omega_d12', 'Ω12 straight, f(v)', '#1d4ed8', []], ['omega_d21', 'Ω21 catenary, no f(v)', '#fb923c', [6, 4]], ['omega_d22', 'Ω22 catenary, f(v)', '#c2410c', []]];
  makePlot('omega', $('#plot-omega'), { series: [{ label: 't (s)' }, ...names.map(([, label, stroke, dash]) => ({ label, stroke, width: 2, dash, value: (u, v) => fmt(v, 5) }))], axes: axes('Ω') }, [t, ...names.map(([k]) => s[k])]);
  makePlot('eps', $('#plot-eps'), { series: [{ label: 't (s)' }, { label: 'ε = (Ω11 − Ω22)/Ω22', stroke: '#0f766e', width: 2, fill: 'rgba(15,118,110,0.08)', value: (u, v) => fmt(v, 5) }], axes: axes('ε') }, [t, s.epsilon]);
  $('#eps-min').textContent = `min ε = ${fmt(s.summary.epsilon_min, 5)} (paper: 0.87)`;
  renderTables();
  computeGra();
}

function computeGra() {
  const s = results.study;
  if (!s) return;
  const zeta = state.zeta;
  $('#zeta-out').textContent = zeta.toFixed(2);
  try {
    const comparisons = [s.x, s.y, s.z, s.catenary_T1, s.catenary_T2, s.catenary_T3, s.catenary_T4, s.speed];
    const r = graSequences(s.omega_d22, comparisons, { zeta });
    results.gra = { zeta, factors: FACTORS, degrees: Array.from(r.degrees), ranks: Array.from(r.ranks) };
    const max = Math.max(...r.degrees);
    $('#gra-bars').innerHTML = FACTORS.map((f, i) => {
      const paper = zeta === 0.5 ? `<i class="paper" style="left:${PAPER_TABLE4[f][0] * 100}%" title="paper ${PAPER_TABLE4[f][0]}"></i>` : '';
      return `<div class="bar-row ${r.ranks[i] === 1 ? 'top' : ''}"><span class="name">${f}</span>
        <div class="bar"><b style="width:${r.degrees[i] * 100}%; opacity:${0.45 + 0.55 * (r.degrees[i] / max)}"></b>${paper}</div>
        <span class="num" data-key="gra.${f}" data-value="${r.degrees[i]}">${r.degrees[i].toFixed(4)}</span><span class="rank">#${r.ranks[i]}</span></div>`;
    }).join('') + `<div class="bar-note">bars: our degrees at ζ = ${zeta.toFixed(2)}${zeta === 0.5 ? '; ticks: the paper\'s Table 4' : ''}</div>`;
  } catch (e) {
    $('#gra-bars').innerHTML = `<div class="error shown">${errorMessage(e)}</div>`;
  }
}

function renderTables() {
  const s = results.study.summary;
  let t3 = '<thead><tr><th>model</th><th>ours min</th><th>ours max</th><th>paper min</th><th>paper max</th></tr></thead><tbody>';
  for (const mt of s.tensions) {
    t3 += `<tr><th>${mt.model}</th>${cell(mt.min, `table3.${mt.model}.min`, 5)}${cell(mt.max, `table3.${mt.model}.max`, 5)}<td class="paper">${PAPER_TABLE3[mt.model][0]}</td><td class="paper">${PAPER_TABLE3[mt.model][1]}</td></tr>`;
  }
  $('#table3').innerHTML = `${t3}</tbody>`;
  const [a, b] = s.sensitivity;
  let t4 = `<thead><tr><th>factor</th><th>ours ζ = ${a.zeta}</th><th>rank</th><th>ours ζ = ${b.zeta}</th><th>rank</th><th>paper ζ = 0.5</th><th>rank</th></tr></thead><tbody>`;
  a.factors.forEach((f, i) => {
    t4 += `<tr><th>${f}</th>${cell(a.degrees[i], `table4.${a.zeta}.${f}`, 4)}<td>${a.ranks[i]}</td>${cell(b.degrees[i], `table4.${b.zeta}.${f}`, 4)}<td>${b.ranks[i]}</td><td class="paper">${PAPER_TABLE4[f][0].toFixed(4)}</td><td class="paper">${PAPER_TABLE4[f][1]}</td></tr>`;
  });
  $('#table4').innerHTML = `${t4}</tbody>`;
  const p = s.parameters;
  $('#table4-note').textContent = `Reference Ω_d,22(t); catenary tensions at P; min-max normalisation, global extremes. Parameters: a = ${p.spiral.acceleration} m/s², ${p.duration} s, ${p.samples} samples, v_max = ${state.robot.speed_max} m/s, r_max = ${state.robot.sag_ratio_max}, z_M computed unless set. Not tuned to match the paper.`;
}

// ---------------------------------------------------------------- workspace

let worker = null;
let jobId = 0;

function computeWorkspace() {
  if (!calculator) return;
  const params = readParamForm('workspace', WORKSPACE_FIELDS, state.workspace);
  params.model = $('#workspace-model').value;
  let grid;
  try {
    if (!Number.isInteger(params.nx) || !Number.isInteger(params.ny)) throw Object.assign(new Error(`grid: nx and ny must be whole numbers, got ${params.nx} x ${params.ny}`), { field: 'grid' });
    grid = calculator.workspaceGrid(params.height, params.nx, params.ny);
    clearErrors('grid');
  } catch (e) {
    showError('grid', 'grid', errorMessage(e));
    return;
  }
  state.workspace = params;
  writeHash();
  if (worker) worker.terminate();
  worker = new Worker(new URL('./worker.js', import.meta.url), { type: 'module' });
  const id = ++jobId;
  const robot = calculator.robot();
  const sp = state.study.spiral;
  const path = Array.from({ length: 121 }, (_, k) => {
    const t = (state.study.duration * k) / 120;
    return [sp.radius * Math.cos(sp.angular_speed * t) + sp.centre[0], sp.radius * Math.sin(sp.angular_speed * t) + sp.centre[1]];
  });
  heatmap.start(grid, robot.pulleys, state.pose.position, path);
  const canvas = $('#heatmap');
  canvas.dataset.state = 'running';
  const progress = $('#workspace-progress');
  progress.value = 0;
  const started = performance.now();
  let feasible = 0;
  let cells = 0;
  let lastPaint = 0;
  const values = [];
  worker.onmessage = (event) => {
    const msg = event.data;
    if (msg.id !== id) return;
    if (msg.kind === 'row') {
      heatmap.setRow(msg.row, msg.omega_s, msg.feasible);
      cells += msg.x.length;
      for (let i = 0; i < msg.x.length; i++) {
        feasible += msg.feasible[i];
        values.push([msg.x[i], msg.y, msg.feasible[i] === 1, msg.feasible[i] ? msg.omega_s[i] : null]);
      }
      progress.value = msg.done / msg.total;
      $('#workspace-status').textContent = `row ${msg.done} / ${msg.total}`;
      const now = performance.now();
      if (now - lastPaint > 60) { heatmap.paint(); lastPaint = now; numbersShown(); }
    } else if (msg.kind === 'done') {
      heatmap.paint();
      const wall = performance.now() - started;
      timings.workspace = { worker: msg.elapsed, wall, cells };
      results.workspace = { grid, model: params.model, cells: values };
      canvas.dataset.state = 'done';
      canvas.dataset.cells = String(cells);
      canvas.dataset.feasible = String(feasible);
      $('#workspace-status').textContent = `${params.nx} × ${params.ny} = ${cells} cells (${feasible} feasible, ${cells - feasible} infeasible) in ${fmt(msg.elapsed / 1000, 3)} s in the worker`;
      worker.terminate();
      worker = null;
    } else if (msg.kind === 'error') {
      canvas.dataset.state = 'error';
      showError('grid', 'grid', msg.message);
    }
  };
  worker.postMessage({ id, robot, grid, model: params.model });
}

// ---------------------------------------------------------------- single cable

function cableLabel() {
  const length = $('#cable-given').value === 'length';
  const field = $('#cable-value').closest('.field');
  field.querySelector('label').textContent = length ? 'cable length L' : 'horizontal force H';
  field.querySelector('.unit').textContent = length ? 'm' : 'N';
}

function computeCable() {
  const values = readParamForm('cable', CABLE_FIELDS, state.cable);
  values.given = $('#cable-given').value;
  if (values.given !== state.cable.given && results.cable) {
    // Switching between H and L: carry the current cable over, so it stays the same.
    values.value = values.given === 'length' ? results.cable.length : results.cable.horizontal_force;
    $('#cable-value').value = String(values.value);
  }
  cableLabel();
  try {
    const r = solveCable(values.span, values.rise, values.weight, { [values.given]: values.value }, 101);
    clearErrors('cable');
    state.cable = values;
    results.cable = r;
    const rows = [
      ['horizontal_force', 'H horizontal force', 'N'], ['tension_effector', 'T at the low end', 'N'], ['tension_pulley', 'T at the high end', 'N'],
      ['slope_effector', 'tan γ at the low end', ''], ['slope_pulley', 'tan γ at the high end', ''], ['length', 'L length', 'm'], ['sag', 'd sag', 'm'], ['sag_ratio', 'd / l', ''],
    ];
    $('#cable-result').innerHTML = `<tbody>${rows.map(([k, label, unit]) => `<tr><th>${label}</th>${cell(r[k], `cable.${k}`, 7)}<td class="unit">${unit}</td></tr>`).join('')}</tbody>`;
    const robot = state.robot;
    const checks = [
      [r.sag_ratio <= robot.sag_ratio_max, `sag ratio ${fmt(r.sag_ratio, 4)} ${r.sag_ratio <= robot.sag_ratio_max ? '≤' : '>'} r_max = ${robot.sag_ratio_max}`],
      [Math.max(r.tension_effector, r.tension_pulley) <= robot.tension_max, `largest tension ${fmt(Math.max(r.tension_effector, r.tension_pulley), 5)} N ${Math.max(r.tension_effector, r.tension_pulley) <= robot.tension_max ? '≤' : '>'} T_max = ${robot.tension_max} N`],
      [Math.min(r.tension_effector, r.tension_pulley) >= robot.tension_min, `smallest tension ${fmt(Math.min(r.tension_effector, r.tension_pulley), 5)} N ${Math.min(r.tension_effector, r.tension_pulley) >= robot.tension_min ? '≥' : '<'} T_min = ${robot.tension_min} N`],
    ];
    $('#cable-checks').innerHTML = `<div class="sub">against the robot's limits</div>${checks.map(([ok, text]) => `<div class="${ok ? 'okay' : 'warn'}">${ok ? '✓' : '✗'} ${text}</div>`).join('')}`;
    const xs = r.profile.map((p) => p[0]);
    const zs = r.profile.map((p) => p[1]);
    const chord = xs.map((x) => (values.rise * x) / values.span);
    numbersShown();
    makePlot('cable', $('#plot-cable'), { series: [{ label: 's (m)' }, { label: 'cable', stroke: '#c2410c', width: 2.5 }, { label: 'chord', stroke: '#64748b', dash: [5, 4] }], axes: [{ label: 'horizontal distance (m)' }, { label: 'height (m)', size: 60 }] }, [xs, zs, chord]);
    writeHash();
  } catch (e) {
    showError('cable', errorField(e) ? `cable.${errorField(e)}` : 'cable', errorMessage(e));
  }
}

// ---------------------------------------------------------------- exports

function exportText(kind, format) {
  const json = (v) => toJson(v);
  switch (kind) {
    case 'robot':
      return json(calculator ? calculator.robot() : state.robot);
    case 'pose': {
      const p = results.pose;
      if (!p) return '';
      if (format === 'json') return json({ straight: stripProfiles(p.straight), catenary: stripProfiles(p.catenary) });
      const header = ['model', 'cable', ...CABLE_ROWS.map(([k]) => k)];
      const rows = [];
      for (const m of MODELS) {
        const d = p[m].distribution;
        for (let i = 0; i < 4; i++) rows.push([m, i + 1, ...CABLE_ROWS.map(([k]) => (d ? d.cables[i][k] : null))]);
      }
      const st = MODELS.map((m) => { const s = p[m].stability; return [m, s.factors.tension_horizontal, s.factors.position_horizontal, s.factors.tension_vertical, s.factors.position_vertical, s.omega_s, s.velocity_factor, s.omega_d]; });
      return csv(header, rows) + '\n' + csv(['model', 'R_Th', 'R_sh', 'R_Tv', 'R_sv', 'omega_s', 'f_v', 'omega_d'], st);
    }
    case 'study': {
      const s = results.study;
      if (!s) return '';
      const keys = ['times', 'x', 'y', 'z', 'speed', 'omega_d11', 'omega_d12', 'omega_d21', 'omega_d22', 'epsilon', ...MODELS.flatMap((m) => [1, 2, 3, 4].map((i) => `${m}_T${i}`))];
      if (format === 'json') return json({ ...Object.fromEntries(keys.map((k) => [k, s[k]])), summary: s.summary });
      return csv(keys, Array.from(s.times, (_, k) => keys.map((key) => s[key][k])));
    }
    case 'gra':
      if (!results.gra) return '';
      if (format === 'json') return json(results.gra);
      return csv(['factor', 'degree', 'rank'], results.gra.factors.map((f, i) => [f, results.gra.degrees[i], results.gra.ranks[i]]));
    case 'table3':
      if (!results.study) return '';
      if (format === 'json') return json(results.study.summary.tensions);
      return csv(['model', 'min_N', 'max_N', 'paper_min_N', 'paper_max_N'], results.study.summary.tensions.map((t) => [t.model, t.min, t.max, ...PAPER_TABLE3[t.model]]));
    case 'table4': {
      if (!results.study) return '';
      const sens = results.study.summary.sensitivity;
      if (format === 'json') return json(sens);
      return csv(['factor', ...sens.flatMap((t) => [`degree_zeta_${t.zeta}`, `rank_zeta_${t.zeta}`]), 'paper_degree_zeta_0.5', 'paper_rank'], FACTORS.map((f, i) => [f, ...sens.flatMap((t) => [t.degrees[i], t.ranks[i]]), ...PAPER_TABLE4[f]]));
    }
    case 'workspace': {
      const w = results.workspace;
      if (!w) return '';
      if (format === 'json') return json({ grid: w.grid, model: w.model, cells: w.cells.map(([x, y, feasible, omega_s]) => ({ x, y, feasible, omega_s })) });
      return csv(['x', 'y', 'feasible', 'omega_s'], w.cells);
    }
    case 'cable': {
      const c = results.cable;
      if (!c) return '';
      if (format === 'json') return json({ input: state.cable, result: c });
      const scalar = Object.entries(c).filter(([, v]) => typeof v === 'number');
      return csv(['quantity', 'value'], scalar) + '\n' + csv(['s_m', 'height_m'], c.profile);
    }
    default:
      return '';
  }
}

function stripProfiles(report) {
  const { profiles, ...rest } = report;
  return rest;
}

// ---------------------------------------------------------------- views

let view3d = null;
let heatmap = null;

function showView(view) {
  state.view = view;
  for (const b of $$('#tabs button')) b.setAttribute('aria-selected', String(b.dataset.view === view));
  for (const v of $$('.view')) v.hidden = v.id !== `view-${view}`;
  if (view === 'pose') { computePose(); view3d.resize(); }
  if (view === 'study' && !results.study) computeStudy();
  if (view === 'study') for (const [k, p] of Object.entries(plots)) if (k !== 'cable') p.setSize({ width: plotWidth(p.root.parentElement), height: 260 });
  if (view === 'workspace') { heatmap.resize(); if (!results.workspace) computeWorkspace(); }
  if (view === 'cable') computeCable();
  writeHash();
}

function recomputeActive() {
  if (state.view === 'pose') computePose();
  if (state.view === 'study') computeStudy();
  if (state.view === 'workspace') computeWorkspace();
}

async function main() {
  const t0 = performance.now();
  await init();
  timings.load = performance.now() - t0;
  PAPER_ROBOT = defaultRobot();
  state = readHash();

  buildRobotForm();
  buildPoseForm();
  buildParamForm($('#study-form'), 'study', STUDY_FIELDS, state.study);
  buildParamForm($('#workspace-form'), 'workspace', WORKSPACE_FIELDS, state.workspace);
  $('#workspace-form').insertAdjacentHTML('beforeend', `<div class="field"><label>cable model</label><select id="workspace-model"><option value="catenary">catenary</option><option value="straight">straight</option></select><span class="unit"></span></div>`);
  $('#workspace-model').value = state.workspace.model;
  buildParamForm($('#cable-form'), 'cable', CABLE_FIELDS, state.cable);
  $('#cable-form').insertAdjacentHTML('afterbegin', `<div class="field wide"><label>known besides span and weight</label><select id="cable-given"><option value="horizontal_force">horizontal force H</option><option value="length">cable length L</option></select></div>`);
  $('#cable-given').value = state.cable.given;
  cableLabel();
  $('#zeta').value = String(state.zeta);
  $('#view3d-model').value = state.model3d;

  view3d = new View3D($('#view3d'), $('#view3d-legend'));
  heatmap = new Heatmap($('#heatmap'), $('#heatmap-tip'));
  heatmap.onpick = ({ x, y }) => {
    // Open the clicked cell as a pose at rest at the map's height.
    const z = state.workspace.height;
    [x, y, z].forEach((v, k) => { $(`#pose-position-${'xyz'[k]}`).value = String(v); });
    for (const key of ['velocity', 'acceleration', 'external_force']) ['x', 'y', 'z'].forEach((a) => { $(`#pose-${key}-${a}`).value = '0'; });
    showView('pose');
  };

  const robotChanged = debounce(() => { if (applyRobot(readRobotForm())) recomputeActive(); }, 120);
  $('#robot-form').addEventListener('input', () => {
    // Validate at once (cheap), rebuild the calculator after a pause.
    try { validateRobot(readRobotForm()); clearErrors('robot'); robotChanged(); } catch (e) { showError('robot', errorField(e), errorMessage(e)); }
  });
  $('#robot-reset').addEventListener('click', () => { state.robot = clone(PAPER_ROBOT); buildRobotForm(); applyRobot(state.robot); recomputeActive(); });
  $('#robot-open').addEventListener('click', () => $('#robot-file').click());
  $('#robot-file').addEventListener('change', async (e) => {
    const file = e.target.files[0];
    if (!file) return;
    try {
      const spec = validateRobot(JSON.parse(await file.text()));
      state.robot = spec;
      buildRobotForm();
      if (applyRobot(spec)) recomputeActive();
    } catch (err) {
      showError('robot', errorField(err), `${file.name}: ${errorMessage(err)}`);
    }
    e.target.value = '';
  });
  $('#pose-form').addEventListener('input', (e) => { if (e.target.dataset.field !== 'spiral.t') computePose(); });
  $('#pose-form').addEventListener('submit', (e) => e.preventDefault());
  $('#pose-from-spiral').addEventListener('click', () => {
    const t = parseNumber($('#pose-form [data-field="spiral.t"]').value);
    const sp = state.study.spiral;
    if (!Number.isFinite(t)) return showError('pose', 'pose', 'spiral time: must be a finite number');
    const w = sp.angular_speed, R = sp.radius;
    const pose = {
      position: [R * Math.cos(w * t) + sp.centre[0], R * Math.sin(w * t) + sp.centre[1], sp.start_height + sp.start_speed * t + 0.5 * sp.acceleration * t * t],
      velocity: [-R * w * Math.sin(w * t), R * w * Math.cos(w * t), sp.start_speed + sp.acceleration * t],
      acceleration: [-R * w * w * Math.cos(w * t), -R * w * w * Math.sin(w * t), sp.acceleration],
      external_force: [0, 0, 0],
    };
    for (const [key] of VECTOR_ROWS) ['x', 'y', 'z'].forEach((axis, k) => { $(`#pose-${key}-${axis}`).value = String(pose[key][k]); });
    computePose();
  });
  $('#study-form').addEventListener('input', debounce(computeStudy, 150));
  $('#zeta').addEventListener('input', (e) => { state.zeta = Number(e.target.value); computeGra(); writeHash(); });
  $('#workspace-run').addEventListener('click', computeWorkspace);
  $('#workspace-form').addEventListener('change', computeWorkspace);
  $('#cable-form').addEventListener('input', computeCable);
  $('#view3d-model').addEventListener('change', (e) => { state.model3d = e.target.value; render3d(); writeHash(); });
  $('#view3d-reset').addEventListener('click', () => view3d.reset());
  for (const b of $$('#tabs button')) b.addEventListener('click', () => showView(b.dataset.view));
  for (const b of $$('[data-export]')) {
    b.addEventListener('click', () => {
      const { export: kind, format } = b.dataset;
      const text = exportText(kind, format);
      if (text) download(`cablestab-${kind}.${format}`, text, format === 'json' ? 'application/json' : 'text/csv');
    });
  }
  $('#copy-link').addEventListener('click', async () => {
    writeHash();
    await new Promise((r) => setTimeout(r, 200));
    try { await navigator.clipboard.writeText(location.href); $('#status').textContent = 'link copied'; } catch { $('#status').textContent = 'link is in the address bar'; }
  });
  window.addEventListener('resize', debounce(() => { for (const [k, p] of Object.entries(plots)) p.setSize({ width: plotWidth(p.root.parentElement), height: 260 }); }, 100));

  applyRobot(state.robot) || $('#status').classList.add('bad');
  showView(state.view);
  $('#status').textContent = `core ready in ${fmt(timings.load, 3)} ms`;
  window.cablestab.ready = true;
  window.cablestab.state = () => clone(state);
  window.cablestab.results = results;
}

main().catch((e) => {
  $('#status').textContent = `failed to start: ${errorMessage(e)}`;
  $('#status').classList.add('bad');
  console.error(e);
});
