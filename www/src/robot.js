// The robot panel shared by every view: pulleys, cable and limits, weights; checked
// by the core as the person types, the last good robot kept meanwhile.

import { Calculator, MapCalculator, robotFields, validateRobot } from './pkg/cablestab_wasm.js';
import { $, $$, clearErrors, fieldRow, numberInput, showError, valueOf } from './fields.js';
import { app, errorField, errorMessage, writeHash } from './state.js';
import { CABLE_COLOURS, clone, fmt } from './util.js';

const GREEK = { rho: 'ρ', omega: 'ω' };

/** A table symbol as HTML: `T_min` -> T<sub>min</sub>, `rho` -> ρ. */
export function symbolHtml(symbol) {
  const [base, sub] = symbol.split('_');
  return `${GREEK[base] || base}${sub ? `<sub>${sub}</sub>` : ''}`;
}

/** A table unit as the page writes it: `1` (a pure number) -> none, `m/s2` -> m/s². */
export function unitText(unit) {
  return unit === '1' ? '' : unit.replace(/s2$/, 's²');
}

/**
 * The robot's numbers from the core's table (`robotFields`): the pulleys' coordinates,
 * the weights, and the other numbers, which are the form's scalar rows. An optional
 * field left empty means what its placeholder says (docs/SPEC.md sections 4 and 12).
 */
function robotForm() {
  const fields = robotFields();
  const under = (prefix) => fields.filter((f) => f.field.startsWith(prefix));
  const weights = under('robot.weights.');
  const pulleys = under('robot.pulleys[');
  const scalars = fields.filter((f) => !weights.includes(f) && !pulleys.includes(f));
  return { pulleys, weights, scalars };
}

export function buildRobotForm() {
  const { state } = app;
  const form = robotForm();
  const rows = $('#pulley-rows');
  rows.innerHTML = '';
  state.robot.pulleys.forEach((b, i) => {
    const tr = document.createElement('tr');
    tr.dataset.groupLabel = `Pulley B${i + 1} (m)`;
    tr.innerHTML = `<th scope="row"><span class="dot" style="background:${CABLE_COLOURS[i]}"></span>B${i + 1}</th>`;
    let first = null;
    form.pulleys.slice(3 * i, 3 * i + 3).forEach((f, k) => {
      const td = document.createElement('td');
      const input = numberInput({ scope: 'robot', field: f.field, label: f.label, unit: unitText(f.unit), value: b[k] });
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
  for (const f of form.scalars) {
    const key = f.field.slice('robot.'.length);
    const optional = f.absent !== null;
    scalars.appendChild(fieldRow({ scope: 'robot', field: f.field, label: f.label, unit: unitText(f.unit), value: state.robot[key], optional, placeholder: f.absent || undefined }, `${f.label} ${symbolHtml(f.symbol)}`));
  }
  const weights = $('#weights-row');
  weights.innerHTML = '';
  for (const f of form.weights) {
    const key = f.field.slice('robot.weights.'.length);
    const label = document.createElement('label');
    const input = numberInput({ scope: 'robot', field: f.field, label: f.label, value: state.robot.weights[key] });
    label.innerHTML = symbolHtml(f.symbol);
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
    if ((m = f.match(/^robot\.pulleys\[(\d)\]\.([xyz])$/))) spec.pulleys[Number(m[1])]['xyz'.indexOf(m[2])] = value;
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
