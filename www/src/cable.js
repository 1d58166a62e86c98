// The single-cable calculator: span, rise, weight per metre and H or L in; the
// cable's state, its profile against the chord, and checks against the robot's limits.
// A result the core cannot compute is an error beside its field, never a dash.

import { cableBounds, solveCable } from './pkg/cablestab_wasm.js';
import { $, clearErrors, fieldRow, setValue, showError, valueOf } from './fields.js';
import { DEFAULTS, app, errorField, errorMessage, numbersShown, writeHash } from './state.js';
import { fmt } from './util.js';
import { makePlot } from './plots.js';
import { cell } from './pose.js';

const FIELDS = [
  ['span', 'span', 'Horizontal span l', 'm'],
  ['rise', 'rise', 'Rise c (high end above low end)', 'm'],
  ['weight', 'weight', 'Weight per metre w = ρg', 'N/m'],
  ['value', 'horizontal_force', 'Horizontal force H', 'N'],
];

const GIVEN = {
  horizontal_force: { label: 'Horizontal force H', unit: 'N' },
  length: { label: 'Cable length L', unit: 'm' },
};

export function buildCableForm() {
  const form = $('#cable-form');
  form.innerHTML = `<div class="field wide"><label for="cable-given">Known besides span and weight</label><select id="cable-given"><option value="horizontal_force">horizontal force H</option><option value="length">cable length L</option></select></div>`;
  for (const [key, field, label, unit] of FIELDS) form.appendChild(fieldRow({ scope: 'cable', field, label, unit, value: app.state.cable[key], id: `cable-${key}`, digits: 7 }));
  form.insertAdjacentHTML('beforeend', `<div class="field wide"><label for="cable-from">Take a cable of the current pose</label><span class="from-pose"><select id="cable-from">${[1, 2, 3, 4].map((i) => `<option value="${i - 1}">cable ${i}</option>`).join('')}</select><button type="button" class="ghost" id="cable-from-pose">Take it</button></span></div>`);
  $('#cable-given').value = app.state.cable.given;
  cableLabel();
  // A cable from a link is the person's, for the robot of that link.
  editedFor = JSON.stringify(app.state.cable) === JSON.stringify(DEFAULTS.cable) ? null : JSON.stringify(app.mapperRobot);
}

/**
 * The robot for which the person set the cable (null: they did not): the calculator
 * follows the robot until they do, and again once the robot is another one.
 */
let editedFor = null;
export const cableEdited = () => { editedFor = JSON.stringify(app.mapperRobot); };

/**
 * Starts the calculator from the user's robot: cable `index` of the current pose (by
 * default its weakest), catenary model: its span, rise, weight per metre rho g and H.
 * Without `index` only while the person has not set a cable for this robot, and not on
 * the paper's robot, whose worked cable is the default.
 */
export function cableFromRobot(index = null) {
  const robotNow = JSON.stringify(app.mapperRobot);
  if (index === null && (editedFor === robotNow || robotNow === JSON.stringify(app.paperValid))) return;
  const robot = app.calculator && app.calculator.robot();
  const report = app.results.pose && app.results.pose.catenary;
  if (!robot) return;
  if (report) setValue($('#cable-weight'), report.cable_weight);
  if (report) {
    const i = index ?? (report.stability.weakest_cable ?? 0);
    // The core's span of cable i at the pose: horizontal distance and rise from P to B_i.
    const span = report.spans[i];
    $('#cable-from').value = String(i);
    setValue($('#cable-span'), span.horizontal);
    setValue($('#cable-rise'), span.vertical);
    if (report.distribution) {
      $('#cable-given').value = 'horizontal_force';
      cableLabel();
      setValue($('#cable-value'), report.distribution.cables[i].horizontal_force);
    }
  }
  if (index !== null) { editedFor = robotNow; computeCable(); }
}

function cableLabel() {
  const given = GIVEN[$('#cable-given').value];
  const input = $('#cable-value');
  input.dataset.field = $('#cable-given').value;
  input.dataset.label = `${given.label} (${given.unit})`;
  input.closest('.field').querySelector('label').innerHTML = `${given.label} <span class="unit">(${given.unit})</span>`;
}

const ROWS = [
  ['horizontal_force', 'H horizontal force', 'N'], ['tension_effector', 'T at the low end', 'N'], ['tension_pulley', 'T at the high end', 'N'],
  ['slope_effector', 'tan γ at the low end', ''], ['slope_pulley', 'tan γ at the high end', ''], ['length', 'L length', 'm'], ['sag', 'd sag', 'm'], ['sag_ratio', 'd / l sag ratio', ''],
];

/** A check that passes only with a finite value on the right side of its limit. */
function check(pass, text) {
  return `<div class="${pass ? 'okay' : 'warn'}">${pass ? '✓' : '✗'} ${text}</div>`;
}

export function computeCable() {
  const given = $('#cable-given').value;
  try {
    const values = { ...app.state.cable };
    for (const [key] of FIELDS) values[key] = valueOf($(`#cable-${key}`));
    if (given !== app.state.cable.given && app.results.cable) {
      // Switching between H and L: carry the current cable over, so it stays the same.
      values.value = given === 'length' ? app.results.cable.length : app.results.cable.horizontal_force;
      setValue($('#cable-value'), values.value);
    }
    values.given = given;
    cableLabel();
    const r = solveCable(values.span, values.rise, values.weight, { [given]: values.value }, 101);
    clearErrors('cable');
    app.state.cable = values;
    app.results.cable = r;
    $('#cable-result').innerHTML = `<thead><tr><th scope="col">quantity</th><th scope="col">value</th><th scope="col">unit</th></tr></thead><tbody>${ROWS.map(([k, label, unit]) => `<tr><th scope="row">${label}</th>${cell(r[k], `cable.${k}`, 7)}<td class="unit">${unit}</td></tr>`).join('')}</tbody>`;
    const robot = app.state.robot;
    // The core's checks of this cable against the robot's bounds (ratios 1 at the bound).
    const b = cableBounds(robot, r.tension_effector, r.tension_pulley, r.sag_ratio);
    const high = Math.max(r.tension_effector, r.tension_pulley);
    const low = Math.min(r.tension_effector, r.tension_pulley);
    $('#cable-checks').innerHTML = `<div class="sub">against the robot's limits</div>` +
      check(b.holds.sag_ratio, `sag ratio ${fmt(r.sag_ratio, 4)} ${b.holds.sag_ratio ? '≤' : '>'} r_max = ${robot.sag_ratio_max}`) +
      check(b.holds.tension_max, `largest tension ${fmt(high, 5)} N ${b.holds.tension_max ? '≤' : '>'} T_max = ${robot.tension_max} N`) +
      check(b.holds.tension_min, `smallest tension ${fmt(low, 5)} N ${b.holds.tension_min ? '≥' : '<'} T_min = ${robot.tension_min} N`);
    const xs = r.profile.map((p) => p[0]);
    const zs = r.profile.map((p) => p[1]);
    const chord = xs.map((x) => (values.rise * x) / values.span);
    numbersShown();
    makePlot('cable', $('#plot-cable'), { x: ['horizontal distance from the low end', 'm'], y: ['height above the low end', 'm'], series: [{ label: 'catenary cable', stroke: '#c2410c', width: 2.5 }, { label: 'straight chord', stroke: '#1d4ed8', dash: [6, 4], width: 1.6 }] }, [xs, zs, chord]);
    writeHash();
  } catch (e) {
    cableLabel();
    showError('cable', errorField(e), errorMessage(e));
  }
}
