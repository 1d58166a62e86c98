// The robot panel shared by every view: pulleys, cable and limits, weights; checked
// by the core as the person types, the last good robot kept meanwhile.

import { Calculator, MapCalculator, validateRobot } from './pkg/cablestab_wasm.js';
import { $, $$, clearErrors, fieldRow, numberInput, showError, valueOf } from './fields.js';
import { app, errorField, errorMessage, writeHash } from './state.js';
import { CABLE_COLOURS, clone, fmt } from './util.js';

const SCALARS = [
  ['cable_density', 'Cable density', 'ρ', 'kg/m'],
  ['end_effector_mass', 'End-effector mass', 'm<sub>p</sub>', 'kg'],
  ['tension_min', 'Minimum tension', 'T<sub>min</sub>', 'N'],
  ['tension_max', 'Maximum tension', 'T<sub>max</sub>', 'N'],
  ['sag_ratio_max', 'Largest sag-to-span ratio', 'r<sub>max</sub>', ''],
  ['gravity', 'Gravity', 'g', 'm/s²'],
  ['speed_max', 'Maximum speed', 'v<sub>max</sub>', 'm/s'],
  ['midline_top', 'Midline top', 'z<sub>M</sub>', 'm'],
  ['cable_stiffness', 'Cable stiffness', 'EA', 'N'],
];

/** Optional fields: empty means what the placeholder says (docs/SPEC.md sections 4 and 12). */
const OPTIONAL = { midline_top: 'computed', cable_stiffness: 'inextensible' };

export function buildRobotForm() {
  const { state } = app;
  const rows = $('#pulley-rows');
  rows.innerHTML = '';
  state.robot.pulleys.forEach((b, i) => {
    const tr = document.createElement('tr');
    tr.dataset.groupLabel = `Pulley B${i + 1} (m)`;
    tr.innerHTML = `<th scope="row"><span class="dot" style="background:${CABLE_COLOURS[i]}"></span>B${i + 1}</th>`;
    let first = null;
    ['x', 'y', 'z'].forEach((axis, k) => {
      const td = document.createElement('td');
      const input = numberInput({ scope: 'robot', field: `robot.pulleys[${i + 1}].${axis}`, label: `Pulley B${i + 1} ${axis}`, unit: 'm', value: b[k] });
      input.setAttribute('aria-label', input.dataset.label);
      first = first || input;
      td.appendChild(input);
      tr.appendChild(td);
    });
    rows.appendChild(tr);
    const err = document.createElement('tr');
    err.innerHTML = `<td colspan="4"><div class="error" id="err-${first.id}"></div></td>`;
    rows.appendChild(err);
  });
  const scalars = $('#robot-scalars');
  scalars.querySelectorAll('.field').forEach((n) => n.remove());
  for (const [key, label, symbol, unit] of SCALARS) {
    const optional = key in OPTIONAL;
    scalars.appendChild(fieldRow({ scope: 'robot', field: `robot.${key}`, label, unit, value: state.robot[key], optional, placeholder: OPTIONAL[key] }, `${label} ${symbol}`));
  }
  const weights = $('#weights-row');
  weights.innerHTML = '';
  for (const key of ['p1', 'p2', 'q1', 'q2']) {
    const label = document.createElement('label');
    const input = numberInput({ scope: 'robot', field: `robot.weights.${key}`, label: `Weight ${key}`, value: state.robot.weights[key] });
    label.innerHTML = `${key[0]}<sub>${key[1]}</sub>`;
    label.htmlFor = input.id;
    weights.append(label, input);
  }
  $('[data-weights-error]').id = `err-${weights.querySelector('input').id}`;
}

/** The robot as typed; throws a worded error at the first field that is not a number. */
export function readRobotForm() {
  const spec = clone(app.state.robot);
  for (const input of $$('#robot-form [data-field]')) {
    const f = input.dataset.field;
    const value = valueOf(input);
    let m;
    if ((m = f.match(/^robot\.pulleys\[(\d)\]\.([xyz])$/))) spec.pulleys[Number(m[1]) - 1]['xyz'.indexOf(m[2])] = value;
    else if ((m = f.match(/^robot\.weights\.(\w+)$/))) spec.weights[m[1]] = value;
    else spec[f.slice('robot.'.length)] = value;
  }
  return spec;
}

/** Validates the robot as typed; true when it is good. */
export function checkRobotForm() {
  try {
    validateRobot(readRobotForm());
    clearErrors('robot');
    document.body.classList.remove('robot-invalid');
    return true;
  } catch (e) {
    robotError(e);
    return false;
  }
}

function robotError(e) {
  // A folded robot panel opens: the message is beside its field.
  if ($('#robot-body').hidden) {
    $('#robot-body').hidden = false;
    $('#robot-toggle').setAttribute('aria-expanded', 'true');
    $('#robot-summary').textContent = '';
  }
  showError('robot', errorField(e), errorMessage(e));
  document.body.classList.add('robot-invalid');
}

/** Builds the calculator of `spec` (or keeps the last good one and says why not). */
export function applyRobot(spec) {
  try {
    const robot = validateRobot(spec);
    const next = new Calculator(robot);
    if (app.calculator) app.calculator.free();
    app.calculator = next;
    // One map calculator per model for the pose card's margins and reference, built
    // on first use (after the first numbers are on screen).
    for (const m of Object.values(app.mappers || {})) m.free();
    app.mappers = null;
    app.mapperRobot = robot;
    app.bestCache = new Map();
    clearErrors('robot');
    document.body.classList.remove('robot-invalid');
    app.state.robot = spec;
    const top = next.midlineTop();
    app.midline = top;
    $('#midline-info').innerHTML = `midline (${fmt(top.centre[0], 4)}, ${fmt(top.centre[1], 4)}) m; z<sub>M</sub> = ${fmt(top.straight, 6)} m (straight), ${fmt(top.catenary, 6)} m (catenary)`;
    app.results.study = null;
    app.results.workspace = null;
    writeHash();
    return true;
  } catch (e) {
    robotError(e);
    return false;
  }
}

/** The map calculators of the current robot, built now if they are not yet. */
export function mappers() {
  if (!app.mappers) app.mappers = { straight: new MapCalculator(app.mapperRobot, 'straight'), catenary: new MapCalculator(app.mapperRobot, 'catenary') };
  return app.mappers;
}

/** Reads the form and applies it; a field that is not a number is reported. */
export function applyRobotForm() {
  try {
    return applyRobot(readRobotForm());
  } catch (e) {
    robotError(e);
    return false;
  }
}
