// The Plan card: the fastest safe motion along a path, planned by the core in a Web
// Worker (`planPath`, the same plan as `cablestab plan`). The path is the paper's
// spiral or waypoints: drawn on a plan view of the site, typed, or read from a CSV
// file. It shows the speed beside its limit curve, what binds on each segment, the
// path in 3D coloured by what binds, and exports the plan's files.

import { $, clearErrors, fieldRow, showError, staleScope, valueOf } from './fields.js';
import { app, errorMessage } from './state.js';
import { View3D, sceneCables } from './view3d.js';
import { download, fmt } from './util.js';
import { makePlot } from './plots.js';

/** Colours of what binds (the core's limit kinds). */
const LIMITS = {
  speed_max: ['#0891b2', 'v_max'],
  acceleration_max: ['#16a34a', 'a_max'],
  margin: ['#f59e0b', 'Ω_d ≥ ω_min (the margin)'],
  tension_min: ['#1d4ed8', 'T_min of a cable'],
  tension_max: ['#dc2626', 'T_max of a cable'],
  sag_ratio: ['#9333ea', 'sag ratio r_max of a cable'],
  equilibrium: ['#6b7280', 'equilibrium'],
  unstable: ['#be185d', 'stability (Q infeasible)'],
  solver: ['#78716c', 'solver did not converge'],
  corner: ['#111827', 'a corner (stop)'],
  end_speed: ['#a16207', 'the end speed'],
};
const EXAMPLE = 'x,y,z\n30,30,10\n50,45,12\n70,40,10\n';

let worker = null;
let jobId = 0;
let pending = false;
let view3d = null;
let fileName = null;
let cursor = null;
const inputs = {};

/** The card's number fields and its wiring; called once the robot is known. */
export function buildPlanCard() {
  const form = $('#plan-form');
  const rows = [
    ['omega_min', { label: 'Least Ω_d accepted, ω_min', optional: true }, 'least Ω<sub>d</sub> accepted, ω<sub>min</sub>'],
    ['v_max', { label: 'Largest speed v_max', unit: 'm/s', optional: true }, 'largest speed v<sub>max</sub>'],
    ['a_max', { label: 'Largest acceleration a_max', unit: 'm/s²', value: 2 }, 'largest acceleration a<sub>max</sub>'],
    ['points', { label: 'Grid points', integer: true, value: 200 }],
    ['height', { label: 'Drawing height z', unit: 'm', value: 10 }],
  ];
  for (const [name, options, html] of rows) {
    const row = fieldRow({ scope: 'plan', field: `plan.${name}`, id: `plan-${name.replace('_', '-')}`, ...options }, html);
    form.append(row);
    inputs[name] = row.querySelector('input');
  }
  $('#plan-waypoints').value = EXAMPLE;
  $('#plan-source').addEventListener('change', sourceChanged);
  $('#plan-run').addEventListener('click', runPlan);
  form.addEventListener('submit', (e) => { e.preventDefault(); runPlan(); });
  $('#plan-waypoints').addEventListener('input', () => { fileName = null; waypointsEdited(); });
  $('#plan-undo').addEventListener('click', () => { removeLast(); });
  $('#plan-clear').addEventListener('click', () => { $('#plan-waypoints').value = 'x,y,z\n'; waypointsEdited(); });
  $('#plan-file').addEventListener('change', async (e) => {
    const file = e.target.files[0];
    if (file) {
      $('#plan-waypoints').value = await file.text();
      fileName = file.name;
      $('#plan-source').value = 'waypoints';
      sourceChanged();
      runPlan();
    }
    e.target.value = '';
  });
  $('#plan-at').addEventListener('input', render3d);
  const draw = $('#plan-draw');
  draw.addEventListener('click', (e) => {
    const p = drawing().toSite(e);
    if (p) addPoint(p);
  });
  draw.addEventListener('keydown', drawKeys);
  draw.addEventListener('focus', () => drawPlanView());
  draw.addEventListener('blur', () => drawPlanView());
  new ResizeObserver(() => drawPlanView()).observe(draw);
  view3d = new View3D($('#plan-view3d'), $('#plan-view3d-legend'));
  view3d.overlay = drawPathIn3d;
  if (window.cablestab) window.cablestab.planToScreen = (p) => drawing().toScreen(p);
  sourceChanged();
}

/** The view opened: the robot's values as placeholders, the drawing, the last plan. */
export function showPlan() {
  const robot = app.calculator && app.calculator.robot();
  if (robot) {
    inputs.omega_min.placeholder = `the robot's: ${robot.omega_min}`;
    inputs.v_max.placeholder = `the robot's: ${robot.speed_max}`;
  }
  drawPlanView();
  view3d.resize();
  if (!app.results.plan) runPlan();
}

function sourceChanged() {
  const spiral = $('#plan-source').value === 'spiral';
  $('#plan-waypoints-box').hidden = spiral;
  $('#plan-curve').disabled = spiral;
  drawPlanView();
}

function waypointsEdited() {
  staleScope('plan', true);
  drawPlanView();
}

/** The waypoints as typed, for drawing only (the core reads the text itself). */
function typedPoints() {
  const lines = $('#plan-waypoints').value.split('\n').map((l) => l.trim()).filter(Boolean);
  if (!lines.length) return [];
  const sep = !lines[0].includes(',') && lines[0].includes(';') ? ';' : ',';
  const head = lines[0].split(sep).map((h) => h.trim());
  const at = ['x', 'y', 'z'].map((a) => head.indexOf(a));
  if (at.some((k) => k < 0)) return [];
  return lines.slice(1).map((l) => {
    const cells = l.split(sep).map((c) => Number(sep === ';' ? c.replace(',', '.') : c));
    return at.map((k) => cells[k]);
  }).filter((p) => p.every(Number.isFinite));
}

function addPoint([x, y]) {
  let z;
  try { z = valueOf(inputs.height); } catch (e) { showError('plan', e.field, e.message); return; }
  const area = $('#plan-waypoints');
  let text = area.value.trimEnd();
  const head = (text.split('\n')[0] || '').split(/[,;\t]/).map((c) => c.trim());
  if (!head.includes('x')) text = `x,y,z${text ? `\n${text}` : ''}`;
  const round = (v) => String(Math.round(v * 10) / 10);
  area.value = `${text}\n${round(x)},${round(y)},${round(z)}\n`;
  fileName = null;
  if ($('#plan-source').value !== 'waypoints') { $('#plan-source').value = 'waypoints'; sourceChanged(); }
  waypointsEdited();
  $('#plan-draw-live').textContent = `waypoint ${typedPoints().length} added at x ${round(x)} m, y ${round(y)} m, z ${round(z)} m`;
}

function removeLast() {
  const area = $('#plan-waypoints');
  const lines = area.value.trimEnd().split('\n');
  if (lines.length > 1) lines.pop();
  area.value = `${lines.join('\n')}\n`;
  waypointsEdited();
  $('#plan-draw-live').textContent = `${typedPoints().length} waypoints`;
}

/** Arrow keys move the cursor (Shift: 5 m), Enter adds a waypoint, Backspace removes one. */
function drawKeys(e) {
  const d = drawing();
  if (!d.box) return;
  if (!cursor) drawPlanView();
  const step = e.shiftKey ? 5 : 1;
  const move = { ArrowLeft: [-step, 0], ArrowRight: [step, 0], ArrowUp: [0, step], ArrowDown: [0, -step] }[e.key];
  if (move) {
    e.preventDefault();
    cursor = [Math.min(d.box[1], Math.max(d.box[0], cursor[0] + move[0])), Math.min(d.box[3], Math.max(d.box[2], cursor[1] + move[1]))];
    $('#plan-draw-live').textContent = `x ${fmt(cursor[0], 4)} m, y ${fmt(cursor[1], 4)} m`;
    drawPlanView();
  } else if (e.key === 'Enter') {
    e.preventDefault();
    addPoint(cursor);
  } else if (e.key === 'Backspace' || e.key === 'Delete') {
    e.preventDefault();
    removeLast();
  }
}

/** The plan view's mapping between the site (m) and the canvas (pixels). */
function drawing() {
  const canvas = $('#plan-draw');
  const robot = app.calculator && app.calculator.robot();
  if (!robot) return { canvas, box: null, toSite: () => null };
  const xs = robot.pulleys.map((b) => b[0]), ys = robot.pulleys.map((b) => b[1]);
  const box = [Math.min(...xs), Math.max(...xs), Math.min(...ys), Math.max(...ys)];
  const ratio = window.devicePixelRatio || 1;
  const W = canvas.width, H = canvas.height, pad = 28 * ratio;
  const scale = Math.min((W - 2 * pad) / Math.max(box[1] - box[0], 1e-9), (H - 2 * pad) / Math.max(box[3] - box[2], 1e-9));
  // The site centred in the canvas.
  const left = (W - (box[1] - box[0]) * scale) / 2, bottom = H - (H - (box[3] - box[2]) * scale) / 2;
  const toCanvas = ([x, y]) => [left + (x - box[0]) * scale, bottom - (y - box[2]) * scale];
  const toSite = (e) => {
    const r = canvas.getBoundingClientRect();
    const px = ((e.clientX - r.left) * W) / r.width, py = ((e.clientY - r.top) * H) / r.height;
    const x = box[0] + (px - left) / scale, y = box[2] + (bottom - py) / scale;
    return x >= box[0] && x <= box[1] && y >= box[2] && y <= box[3] ? [x, y] : null;
  };
  /** Where the site's point [x, y] is on the screen (CSS pixels), for tests and tools. */
  const toScreen = (p) => {
    const r = canvas.getBoundingClientRect();
    const [px, py] = toCanvas(p);
    return [r.left + (px * r.width) / W, r.top + (py * r.height) / H];
  };
  return { canvas, robot, box, ratio, toCanvas, toSite, toScreen };
}

/** The site in plan view: the pulleys' footprint, the waypoints, the last plan's path. */
function drawPlanView() {
  const d = drawing();
  // The keyboard's cursor starts at the middle of the site.
  if (!cursor && d.box) cursor = [(d.box[0] + d.box[1]) / 2, (d.box[2] + d.box[3]) / 2];
  const { canvas } = d;
  const ratio = window.devicePixelRatio || 1;
  const w = Math.round(Math.max(200, canvas.clientWidth) * ratio);
  if (canvas.clientWidth && canvas.width !== w) { canvas.width = w; canvas.height = Math.round(w * 0.62); }
  const ctx = canvas.getContext('2d');
  ctx.setTransform(1, 0, 0, 1, 0, 0);
  ctx.fillStyle = '#f8fafc';
  ctx.fillRect(0, 0, canvas.width, canvas.height);
  if (!d.box) return;
  const f = drawing();
  ctx.strokeStyle = '#94a3b8';
  ctx.fillStyle = 'rgba(148, 163, 184, 0.18)';
  ctx.lineWidth = ratio;
  ctx.beginPath();
  f.robot.pulleys.map((b) => f.toCanvas(b)).forEach(([x, y], i) => (i ? ctx.lineTo(x, y) : ctx.moveTo(x, y)));
  ctx.closePath();
  ctx.fill();
  ctx.stroke();
  ctx.font = `${11 * ratio}px system-ui, sans-serif`;
  f.robot.pulleys.forEach((b, i) => {
    const [x, y] = f.toCanvas(b);
    ctx.fillStyle = '#0f172a';
    ctx.fillRect(x - 3 * ratio, y - 3 * ratio, 6 * ratio, 6 * ratio);
    ctx.fillText(`B${i + 1}`, x + 5 * ratio, y - 5 * ratio);
  });
  const result = app.results.plan;
  if (result) pathSegments(result, (a, b, colour, thick) => {
    const p = f.toCanvas(a), q = f.toCanvas(b);
    ctx.strokeStyle = colour;
    ctx.lineWidth = (thick ? 4 : 2) * ratio;
    ctx.beginPath(); ctx.moveTo(...p); ctx.lineTo(...q); ctx.stroke();
  });
  if ($('#plan-source').value === 'waypoints') {
    const points = typedPoints();
    ctx.strokeStyle = '#334155';
    ctx.setLineDash([4 * ratio, 4 * ratio]);
    ctx.lineWidth = ratio;
    ctx.beginPath();
    points.forEach((p, i) => { const [x, y] = f.toCanvas(p); if (i) ctx.lineTo(x, y); else ctx.moveTo(x, y); });
    ctx.stroke();
    ctx.setLineDash([]);
    points.forEach((p, i) => {
      const [x, y] = f.toCanvas(p);
      ctx.fillStyle = '#f59e0b';
      ctx.beginPath(); ctx.arc(x, y, 4.5 * ratio, 0, 2 * Math.PI); ctx.fill();
      ctx.fillStyle = '#1e293b';
      ctx.fillText(String(i + 1), x + 6 * ratio, y + 12 * ratio);
    });
  }
  if (cursor && document.activeElement === canvas) {
    const [x, y] = f.toCanvas(cursor);
    ctx.strokeStyle = '#0f172a';
    ctx.lineWidth = 1.5 * ratio;
    ctx.beginPath(); ctx.moveTo(x - 8 * ratio, y); ctx.lineTo(x + 8 * ratio, y); ctx.moveTo(x, y - 8 * ratio); ctx.lineTo(x, y + 8 * ratio); ctx.stroke();
  }
}

/** Calls `line(a, b, colour, thick)` for each grid interval of `result`: thick on the limit curve. */
function pathSegments(result, line) {
  const { x, y, z, segment } = result.grid;
  for (let k = 0; k + 1 < x.length; k++) {
    const s = result.segments[segment[k]];
    line([x[k], y[k], z[k]], [x[k + 1], y[k + 1], z[k + 1]], (LIMITS[s.kind] || ['#000'])[0], s.phase === 'limit curve');
  }
}

/** Reads the form; a bad value is shown at its field and nothing is sent. */
function readForm() {
  const value = (name) => valueOf(inputs[name]);
  const optional = (name) => (inputs[name].value.trim() === '' ? null : value(name));
  const spiral = $('#plan-source').value === 'spiral';
  return {
    path_csv: spiral ? null : $('#plan-waypoints').value,
    name: fileName || 'waypoints',
    curve: $('#plan-curve').value,
    model: $('#plan-model').value,
    omega_min: optional('omega_min'),
    v_max: optional('v_max'),
    a_max: value('a_max'),
    points: value('points'),
    per_interval: 1,
  };
}

/** The core's field as the card's: `path[3]` is the waypoints' text, line 4. */
function shownError(field, message) {
  const spiral = $('#plan-source').value === 'spiral';
  const point = /^path\[(\d+)\](?:\.([xyz]))?: (.*)$/s.exec(message);
  if (point) {
    const [, k, axis, rest] = point;
    return ['path', `path: waypoint ${k} (line ${Number(k) + 1})${axis ? `, ${axis}` : ''}: ${rest}`];
  }
  if (field === 'path' || (field && field.startsWith('path'))) return [spiral ? null : 'path', message];
  return [field, message];
}

/** Plans in the worker; the form and the last plan stay as they are while it runs. */
export function runPlan() {
  if (!app.calculator) return;
  clearErrors('plan');
  let input;
  try { input = readForm(); } catch (e) { showError('plan', e.field, e.message, '', false); return; }
  if (worker && pending) { worker.terminate(); worker = null; } // a plan under way gives way to the new one
  worker = worker || new Worker(new URL('./worker.js', import.meta.url), { type: 'module' });
  const id = ++jobId;
  pending = true;
  const robot = app.calculator.robot();
  $('#plan-status').textContent = 'planning…';
  $('#plan-run').setAttribute('aria-busy', 'true');
  worker.onmessage = (event) => {
    const m = event.data;
    if (m.id !== id) return;
    $('#plan-run').removeAttribute('aria-busy');
    pending = false;
    if (m.kind === 'error') {
      const [field, message] = shownError(m.field, m.message);
      $('#plan-status').textContent = 'no plan: see the message below';
      showError('plan', field, message, '', false);
      return;
    }
    app.results.plan = { ...m.result, model: input.model, spiral: input.path_csv === null, elapsed: m.elapsed };
    $('#plan-status').textContent = `planned in ${fmt(m.elapsed, 3)} ms (${m.result.evaluations} poses evaluated)`;
    renderPlan();
  };
  worker.postMessage({ kind: 'plan', id, robot, input });
}

function renderPlan() {
  const r = app.results.plan;
  const top = Math.max(...r.grid.speed);
  $('#plan-summary').textContent = `duration ${fmt(r.duration, 5)} s · top speed ${fmt(top, 4)} m/s · ${r.points} grid points`;
  const vmax = r.grid.s.map(() => r.limits.v_max);
  makePlot('plan-speed', $('#plot-plan-speed'), {
    x: [r.spiral ? "path parameter s (the spiral's time)" : 'path parameter s (length along the waypoints)', r.spiral ? 's' : 'm'],
    y: ['speed |v|', 'm/s'],
    series: [
      { label: 'plan', stroke: '#0f766e', width: 2.2 },
      { label: 'limit curve', stroke: '#dc2626', width: 1.6, dash: [6, 4] },
      { label: 'v_max', stroke: '#64748b', width: 1.2, dash: [2, 4] },
    ],
  }, [r.grid.s, r.grid.speed, r.grid.speed_limit, vmax]);
  const rows = r.segments.map((s) => `<tr><td>${fmt(s.t[0], 4)}</td><td>${fmt(s.t[1], 4)}</td><td>${fmt(s.s[0], 4)}</td><td>${fmt(s.s[1], 4)}</td><td><i class="swatch" style="background:${(LIMITS[s.kind] || ['#000'])[0]}" aria-hidden="true"></i> ${s.phase}: ${s.limit}</td></tr>`);
  $('#plan-segments').innerHTML = `<caption class="visually-hidden">What binds on each segment</caption><thead><tr><th scope="col">t from (s)</th><th scope="col">t to (s)</th><th scope="col">s from</th><th scope="col">s to</th><th scope="col">what binds</th></tr></thead><tbody>${rows.join('')}</tbody>`;
  const kinds = [...new Set(r.segments.map((s) => s.kind))];
  $('#plan-legend').innerHTML = kinds.map((k) => `<span><b style="background:${(LIMITS[k] || ['#000'])[0]}"></b>${(LIMITS[k] || [0, k])[1]}</span>`).join('') + '<span class="sub">thick: on the limit curve (the speed is the largest admitted there); thin: accelerating or braking</span>';
  const at = $('#plan-at');
  at.max = String(r.poses.length - 1);
  if (Number(at.value) > r.poses.length - 1) at.value = '0';
  staleScope('plan', false);
  drawPlanView();
  render3d();
}

/** The robot at the chosen pose of the plan, its path coloured by what binds. */
function render3d() {
  const r = app.results.plan;
  if (!r || !app.calculator) return;
  const k = Number($('#plan-at').value);
  const pose = { ...r.poses[k], external_force: [0, 0, 0] };
  $('#plan-at-out').textContent = `t = ${fmt(r.grid.t[k], 4)} s, ${fmt(r.grid.speed[k], 4)} m/s`;
  let report;
  try { report = app.calculator.pose(pose, r.model); } catch (e) { $('#plan-status').textContent = errorMessage(e); return; }
  const { cables, range } = sceneCables(report);
  view3d.setScene({ pulleys: app.calculator.robot().pulleys, midline: app.midline.centre, position: pose.position, cables, tensionRange: range });
}

/** The plan's path in the 3D view (View3D's overlay). */
function drawPathIn3d({ ctx, project, ratio }) {
  const r = app.results.plan;
  if (!r) return;
  ctx.setLineDash([]);
  pathSegments(r, (a, b, colour, thick) => {
    const p = project(a), q = project(b);
    ctx.strokeStyle = colour;
    ctx.lineWidth = (thick ? 6 : 3) * ratio;
    ctx.beginPath(); ctx.moveTo(p[0], p[1]); ctx.lineTo(q[0], q[1]); ctx.stroke();
  });
}

/** The buttons that save the plan's files, as `cablestab plan --output` names them. */
export function wirePlanExports() {
  const save = (name, key) => () => {
    const r = app.results.plan;
    if (!r) return;
    if (r[key] === null) { $('#plan-status').textContent = r.winches_error; return; }
    download(name, r[key], 'text/csv');
  };
  $('#plan-export-poses').addEventListener('click', save('plan.csv', 'plan_csv'));
  $('#plan-export-winches').addEventListener('click', save('winches.csv', 'winches_csv'));
  $('#plan-export-profile').addEventListener('click', save('profile.csv', 'profile_csv'));
}
