// The pose view: position, velocity, acceleration and external force in; both cable
// models side by side out (tensions, winch lengths, factors, Omega_d, f_min), with the
// 3D view (which shows the forward-statics pose after a forward solve, until the pose
// changes).

import { recordColumns, spiralPose } from './pkg/cablestab_wasm.js';
import { $, clearErrors, fieldError, numberInput, setValue, showError, valueOf } from './fields.js';
import { MODELS, app, errorField, errorMessage, numbersShown, writeHash } from './state.js';
import { CABLE_COLOURS, clone, fmt, inputText, readNumber } from './util.js';
import { sceneCables } from './view3d.js';

export const VECTORS = [
  ['position', 'Position', 'P', 'm'],
  ['velocity', 'Velocity', 'v', 'm/s'],
  ['acceleration', 'Acceleration', 'a', 'm/s²'],
  ['external_force', 'External force', 'f<sub>e</sub>', 'N'],
];

export const CABLE_ROWS = [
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

/** Rows of the cable table read from the report's real-cable outputs (docs/SPEC.md 12.2). */
export const WINCH_ROWS = [
  ['unstrained_lengths', 'L<sub>0</sub> winch length (unstrained)', 'm'],
  ['stretches', 'L − L<sub>0</sub> stretch', 'm'],
];

export function buildPoseForm() {
  const { state } = app;
  const form = $('#pose-form');
  form.innerHTML = '<div class="vhead" aria-hidden="true"><span></span><span>x</span><span>y</span><span>z</span></div>';
  for (const [key, label, symbol, unit] of VECTORS) {
    const row = document.createElement('div');
    row.className = 'vrow';
    row.dataset.groupLabel = `${label} (${unit})`;
    row.innerHTML = `<span class="vlabel">${label} ${symbol} <span class="unit">(${unit})</span></span>`;
    let first = null;
    ['x', 'y', 'z'].forEach((axis, k) => {
      const input = numberInput({ scope: 'pose', field: `pose.${key}.${axis}`, label: `${label} ${axis}`, unit, value: state.pose[key][k], id: `pose-${key}-${axis}`, digits: 7 });
      input.setAttribute('aria-label', input.dataset.label);
      first = first || input;
      row.appendChild(input);
    });
    form.appendChild(row);
    form.insertAdjacentHTML('beforeend', `<div class="error" id="err-${first.id}"></div>`);
  }
  const t = document.createElement('div');
  t.className = 'vrow spiral-pick';
  const ti = numberInput({ scope: 'spiral-pick', field: 'spiral.t', label: 'Time on the study spiral', unit: 's', value: '', id: 'spiral-t' });
  t.innerHTML = `<label for="${ti.id}">on the study spiral at t <span class="unit">(s)</span></label>`;
  t.appendChild(ti);
  t.insertAdjacentHTML('beforeend', '<button type="button" class="ghost" id="pose-from-spiral">Set pose</button>');
  form.appendChild(t);
  form.insertAdjacentHTML('beforeend', `<div class="error" id="err-${ti.id}"></div>`);
}

function readPoseForm() {
  const pose = clone(app.state.pose);
  for (const [key] of VECTORS) ['x', 'y', 'z'].forEach((axis, k) => { pose[key][k] = valueOf($(`#pose-${key}-${axis}`)); });
  return pose;
}

export function setPoseInputs(pose) {
  for (const [key] of VECTORS) {
    const scale = Math.max(...pose[key].map(Math.abs));
    ['x', 'y', 'z'].forEach((axis, k) => setValue($(`#pose-${key}-${axis}`), Number(inputText(pose[key][k], scale))));
  }
}

/** "Set pose": the study spiral's pose at t, refused outside the study's duration. */
export function poseFromSpiral() {
  clearErrors('spiral-pick');
  const input = $('#spiral-t');
  try {
    const t = valueOf(input);
    const { duration } = app.state.study;
    if (t < 0 || t > duration) throw fieldError('spiral.t', `${input.dataset.label}: must be between 0 and ${duration} s (the study's duration), got ${readNumber(input.value).value}`);
    setPoseInputs(spiralPose(app.state.study, t));
    computePose();
  } catch (e) {
    showError('spiral-pick', errorField(e) || 'spiral.t', errorMessage(e));
  }
}

export function computePose() {
  const { calculator } = app;
  if (!calculator) return;
  try {
    const pose = readPoseForm();
    const solving = performance.now();
    const both = calculator.poseBoth(pose);
    app.timings.poseSolve = performance.now() - solving;
    clearErrors('pose');
    app.show3d = 'pose';
    app.state.pose = pose;
    app.results.pose = both;
    renderPose(both);
    writeHash();
    numbersShown();
  } catch (e) {
    showError('pose', errorField(e), errorMessage(e));
  }
}

export function cell(value, key, digits = 6) {
  const v = value === null || value === undefined ? '' : ` data-value="${value}"`;
  return `<td data-key="${key}"${v}>${fmt(value, digits)}</td>`;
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

function renderCables(both) {
  let html = '<thead><tr><th rowspan="2" scope="col">quantity</th>';
  for (const m of MODELS) html += `<th colspan="4" scope="colgroup" class="group ${m}">${m === 'straight' ? 'straight (s = 1)' : 'catenary (s = 2)'}</th>`;
  html += '</tr><tr>';
  for (const m of MODELS) for (let i = 0; i < 4; i++) html += `<th scope="col" class="${m}"><span class="dot" style="background:${CABLE_COLOURS[i]}"></span>cable ${i + 1}</th>`;
  html += '</tr></thead><tbody>';
  for (const [key, label, unit] of CABLE_ROWS) {
    html += `<tr><th scope="row">${label}${unit ? ` <span class="unit">(${unit})</span>` : ''}</th>`;
    for (const m of MODELS) {
      const d = both[m].distribution;
      for (let i = 0; i < 4; i++) html += d ? cell(d.cables[i][key], `${m}.${key}.${i}`) : '<td class="na">—</td>';
    }
    html += '</tr>';
  }
  for (const [key, label, unit] of WINCH_ROWS) {
    html += `<tr><th scope="row">${label} <span class="unit">(${unit})</span></th>`;
    for (const m of MODELS) {
      const r = both[m].real_cables;
      for (let i = 0; i < 4; i++) html += r ? cell(r[key][i], `${m}.${key}.${i}`) : '<td class="na">—</td>';
    }
    html += '</tr>';
  }
  html += '<tr class="meta"><th scope="row">solver</th>';
  for (const m of MODELS) {
    const d = both[m].distribution;
    const inf = both[m].infeasibility;
    html += d
      ? `<td colspan="4">residual ${fmt(d.residual, 2)} · λ = ${fmt(d.lambda, 6)} N${d.lambda_interval ? ` in [${fmt(d.lambda_interval[0], 5)}, ${fmt(d.lambda_interval[1], 5)}]` : ''} · ${d.iterations} Newton steps</td>`
      : `<td colspan="4" class="warn">infeasible: ${inf ? inf.binding.map(bindingText).join(', ') : 'no distribution'}</td>`;
  }
  $('#cable-table').innerHTML = `${html}</tr></tbody>`;
}

const STABILITY_ROWS = [
  ['R<sub>Th</sub> horizontal tension factor', (s) => s.factors.tension_horizontal, 'tension_horizontal', 'R<sub>Th</sub>'],
  ['R<sub>sh</sub> horizontal position factor', (s) => s.factors.position_horizontal, 'position_horizontal', 'R<sub>sh</sub>'],
  ['R<sub>Tv</sub> vertical tension factor', (s) => s.factors.tension_vertical, 'tension_vertical', 'R<sub>Tv</sub>'],
  ['R<sub>sv</sub> vertical position factor', (s) => s.factors.position_vertical, 'position_vertical', 'R<sub>sv</sub>'],
  ['Ω<sub>s</sub> static index', (s) => s.omega_s, 'omega_s', 'Ω<sub>s</sub>'],
  ['f(v) velocity factor', (s) => s.velocity_factor, 'velocity_factor', 'f(v)'],
  ['Ω<sub>d</sub> dynamic index', (s) => s.omega_d, 'omega_d', 'Ω<sub>d</sub>'],
];

/** f_min, or why there is none: straight inextensible cables hold P rigidly (SPEC 12.4). */
function frequencyText(report) {
  const r = report.real_cables;
  if (!r) return 'none (infeasible at P)';
  if (r.lowest_frequency === null) return report.model === 'straight' && app.calculator.robot().cable_stiffness == null ? 'none (rigid: straight inextensible cables)' : 'none (unstable)';
  return null;
}

function frequencyCell(report, m) {
  const none = frequencyText(report);
  return none ? `<td class="na" data-key="${m}.lowest_frequency">${none}</td>` : cell(report.real_cables.lowest_frequency, `${m}.lowest_frequency`, 4);
}

function renderStability(both) {
  const S = (m) => both[m].stability;
  let st = '<thead><tr><th scope="col">index</th><th scope="col" class="straight">straight</th><th scope="col" class="catenary">catenary</th></tr></thead><tbody>';
  for (const [label, get, key] of STABILITY_ROWS) st += `<tr><th scope="row">${label}</th>${MODELS.map((m) => cell(get(S(m)), `${m}.${key}`)).join('')}</tr>`;
  st += `<tr><th scope="row">f<sub>min</sub> lowest natural frequency <span class="unit">(Hz)</span></th>${MODELS.map((m) => frequencyCell(both[m], m)).join('')}</tr>`;
  st += `<tr><th scope="row">weakest cable</th>${MODELS.map((m) => `<td>${S(m).weakest_cable === null ? '—' : S(m).weakest_cable + 1}</td>`).join('')}</tr>`;
  st += `<tr><th scope="row">flags</th>${MODELS.map((m) => `<td>${flagText(S(m).flags)}</td>`).join('')}</tr></tbody>`;
  $('#stability-table').innerHTML = st;
  const scale = Math.max(1, ...STABILITY_ROWS.flatMap(([, get]) => MODELS.map((m) => get(S(m)) || 0)));
  $('#factor-bars').innerHTML = `<div class="key"><span><b style="background:var(--straight)"></b>straight</span><span><b style="background:var(--catenary)"></b>catenary</span><span>scale 0 – ${fmt(scale, 3)}</span></div>` +
    STABILITY_ROWS.map(([, get, , short]) => `<div class="frow"><span>${short}</span><div class="pair">${MODELS.map((m) => `<i class="${m}" style="width:${(Math.max(0, get(S(m)) || 0) / scale) * 100}%"></i>`).join('')}</div></div>`).join('');
}

let referenceWorker = null;
let referenceJob = 0;

/**
 * The most stable cell of a coarse map at this height, per model (cached): what
 * Omega_s could be here. Its 1517 cells are solved in a worker, after the first
 * numbers are on screen, and shown when they arrive.
 */
function bestAt(model, height) {
  const key = `${model}|${height}`;
  if (!app.bestCache.has(key)) {
    app.bestCache.set(key, undefined);
    const cache = app.bestCache;
    const id = ++referenceJob;
    referenceWorker = referenceWorker || new Worker(new URL('./worker.js', import.meta.url), { type: 'module' });
    referenceWorker.addEventListener('message', function answer(event) {
      if (event.data.id !== id) return;
      referenceWorker.removeEventListener('message', answer);
      cache.set(key, event.data.kind === 'best' ? event.data.best : null);
      if (cache === app.bestCache && app.results.pose) renderBig(app.results.pose);
    });
    referenceWorker.postMessage({ kind: 'best', id, robot: app.mapperRobot, model, height, nx: 41, ny: 37 });
  }
  return app.bestCache.get(key);
}

const LIMIT_TEXT = { tension_max: 'T_B / T_max', tension_min: 'T_min / T_P', sag_ratio: '(d/l) / r_max' };

/** Why Omega_d is what it is, in the card: the core's reason, else the closest bound and a reference. */
function explain(report, m) {
  const s = report.stability;
  const lines = [];
  if (report.reason) lines.push(`<b>Why:</b> ${escapeHtml(report.reason)}`);
  const P = report.pose.position;
  if (!report.distribution && !report.below_lowest_pulley) lines.push(`P is at or above the lowest pulley (z = ${fmt(P[2], 4)} m ≥ ${fmt(report.lowest_pulley, 4)} m): the cables cannot hold it up.`);
  if (report.bounds) {
    const worst = report.bounds.closest;
    lines.push(`Closest bound: cable ${worst.cable + 1}, ${LIMIT_TEXT[worst.bound]} = ${fmt(worst.ratio, 3)}${s.weakest_cable === null ? '' : `; weakest cable ${s.weakest_cable + 1}`}.`);
  }
  if (s.flags.speed_exceeded) lines.push(`|v| is above v<sub>max</sub> = ${app.calculator.robot().speed_max} m/s, so f(v) = 0 and Ω<sub>d</sub> = 0.`);
  const best = bestAt(m, P[2]);
  if (best === undefined) lines.push('Reference: finding the best Ω<sub>s</sub> at this height…');
  else if (best) lines.push(`Reference: the best Ω<sub>s</sub> at this height is <span data-key="${m}.best_omega_s" data-value="${best.omega_s}">${fmt(best.omega_s, 4)}</span> at (${fmt(best.x, 4)}, ${fmt(best.y, 4)}) m${s.flags.stable ? `; here Ω<sub>s</sub> is ${fmt((100 * s.omega_s) / best.omega_s, 3)} % of it` : ''}.`);
  else lines.push('Reference: no feasible cell at this height.');
  return lines.map((l) => `<div>${l}</div>`).join('');
}

/** The pose card's line on the winches: L0_1..L0_4 and f_min (docs/SPEC.md 12.5). */
function winchText(report, m) {
  const r = report.real_cables;
  if (!r) return 'winch lengths: none (infeasible at P)';
  const lengths = r.unstrained_lengths.map((l, i) => `<span data-key="${m}.winch.${i}" data-value="${l}">${fmt(l, 6)}</span>`).join(', ');
  const none = frequencyText(report);
  const f = none ? `f<sub>min</sub> ${none}` : `f<sub>min</sub> <span data-key="${m}.f_min" data-value="${r.lowest_frequency}">${fmt(r.lowest_frequency, 4)}</span> Hz`;
  return `L<sub>0</sub> ${lengths} m · ${f}`;
}

const escapeHtml = (t) => t.replace(/[&<>]/g, (c) => ({ '&': '&amp;', '<': '&lt;', '>': '&gt;' }[c]));

function renderBig(both) {
  // The core's ratios of each cable to its bounds and its closest bound (null where infeasible).
  const margins = {};
  for (const m of MODELS) {
    const b = both[m].bounds;
    margins[m] = b ? b.cables.map((c) => ({ tension_max: c.tension_max, tension_min: c.tension_min, sag_ratio: c.sag_ratio, limit: c.closest })) : null;
  }
  app.results.margins = margins;
  $('#big-numbers').innerHTML = MODELS.map((m) => {
    const s = both[m].stability;
    const ok = s.flags.stable;
    const pct = Math.max(0, Math.min(1, s.omega_d)) * 100;
    return `<div class="big ${ok ? '' : 'bad'}"><div class="label">Ω<sub>d</sub> ${m}</div>
      <div class="value" data-key="${m}.omega_d.big" data-value="${s.omega_d}">${ok ? fmt(s.omega_d, 4) : 'no index'}</div>
      <div class="gauge" aria-hidden="true"><i style="width:${pct}%"></i></div>
      <div class="label small">Ω<sub>s</sub> ${fmt(s.omega_s, 4)} · f(v) ${fmt(s.velocity_factor, 4)} · higher is more stable, 1 as at the top of the midline</div>${marginText(both[m], m)}
      <div class="label small winch">${winchText(both[m], m)}</div>
      <div class="why" data-why="${m}">${explain(both[m], m)}</div></div>`;
  }).join('');
  renderMargins(both, margins);
}

function renderMargins(both, margins) {
  let html = '<thead><tr><th scope="col">bound (1 = at the bound)</th>';
  for (const m of MODELS) for (let i = 0; i < 4; i++) html += `<th scope="col" class="${m}">${m === 'straight' ? 's' : 'c'} cable ${i + 1}</th>`;
  html += '</tr></thead><tbody>';
  for (const key of ['tension_max', 'tension_min', 'sag_ratio']) {
    html += `<tr><th scope="row">${LIMIT_TEXT[key]}</th>`;
    for (const m of MODELS) {
      for (let i = 0; i < 4; i++) {
        const v = margins[m] ? margins[m][i][key] : null;
        html += v === null ? '<td class="na">—</td>' : `<td data-key="${m}.margin.${key}.${i}" data-value="${v}" class="${v > 0.9 ? 'warn' : ''}">${fmt(v, 3)}</td>`;
      }
    }
    html += '</tr>';
  }
  $('#margins-table').innerHTML = `${html}</tbody>`;
}

/**
 * Which cable model to design with, from the two models' tensions at this pose: the
 * largest ratio of the catenary's T_P to the straight one's.
 */
function modelHint(both) {
  const s = both.straight.distribution, c = both.catenary.distribution;
  const rho = app.calculator.robot().cable_density;
  if (!c) return s ? `Only the straight model finds tensions here: with the cables' own weight (ρ = ${fmt(rho, 4)} kg/m) this pose is out of reach. Design with the catenary model.` : '';
  if (!s) return 'Only the catenary model finds tensions here. Design with the catenary model.';
  let worst = { ratio: 1, cable: 1 };
  c.cables.forEach((cc, i) => {
    const ratio = cc.tension_effector / s.cables[i].tension_effector;
    if (Math.abs(Math.log(ratio)) > Math.abs(Math.log(worst.ratio))) worst = { ratio, cable: i + 1 };
  });
  const off = Math.abs(worst.ratio - 1);
  if (off < 0.05) return `The two models agree within ${fmt(100 * off, 2)} % here: the cables' own weight (ρ = ${fmt(rho, 4)} kg/m) is small against their tension, so the straight model is close; the catenary model stays the reference.`;
  return `The models differ here: cable ${worst.cable}'s tension at P is ${fmt(worst.ratio, 3)} times the straight model's. The straight model ignores the cables' own weight (ρ = ${fmt(rho, 4)} kg/m), which a heavy or long cable carries; design with the catenary model. <a href="help.html#models">Which model fits which cable</a>.`;
}

let COLUMN_INDEX = null;
/** A value of a report's pose record by column name, or undefined when the record has no such column. */
function recordValue(report, name) {
  COLUMN_INDEX = COLUMN_INDEX || new Map(recordColumns().map((c, i) => [c.name, i]));
  return COLUMN_INDEX.has(name) ? report.record[COLUMN_INDEX.get(name)] : undefined;
}

/**
 * The user's own minimum of the index and the margin to it, when the record carries
 * them (columns `omega_min` and `margin`); nothing otherwise.
 */
function marginText(report, m) {
  const minimum = recordValue(report, 'omega_min');
  const margin = recordValue(report, 'margin');
  if (minimum === undefined || minimum === null || margin === undefined || margin === null) return '';
  return `<div class="label small margin">margin to your Ω<sub>min</sub> = ${fmt(minimum, 4)}: <span data-key="${m}.margin" data-value="${margin}" class="${margin < 0 ? 'warn' : 'okay'}">${fmt(margin, 4)}</span></div>`;
}

export function renderPose(both) {
  // How long each part takes (app.timings.poseParts, ms): figures, not checks.
  const parts = {};
  let t = performance.now();
  const took = (name) => { const now = performance.now(); parts[name] = now - t; t = now; };
  $('#model-hint').innerHTML = modelHint(both);
  renderCables(both);
  took('tables');
  renderStability(both);
  took('stability');
  renderBig(both);
  took('cards');
  render3d();
  took('view3d');
  app.timings.poseParts = parts;
}

export function render3d() {
  const { results, state, calculator, view3d } = app;
  if (app.show3d === 'forward' && results.forward && view3d && calculator) {
    renderForward3d();
    return;
  }
  if (!results.pose || !view3d || !calculator) return;
  const report = results.pose[state.model3d];
  const robot = calculator.robot();
  const { cables, range } = sceneCables(report);
  view3d.setScene({ pulleys: robot.pulleys, midline: app.midline.centre, position: report.pose.position, cables, tensionRange: range });
}

/** The forward-statics pose in the 3D view: the cables of the last forward solve. */
function renderForward3d() {
  const { results, calculator, view3d } = app;
  const f = results.forward;
  const cables = f.profiles.map((points, i) => ({ points, tensions: f.tensions[i] }));
  const all = f.cables.flatMap((c) => [c.tension_effector, c.tension_pulley]);
  view3d.setScene({ pulleys: calculator.robot().pulleys, midline: app.midline.centre, position: f.position, cables, tensionRange: [Math.min(...all), Math.max(...all)] });
}
