// Inputs with a programmatic label and unit, and errors in the user's words: a
// message names the field by its label and unit, outlines only that field, sets
// aria-invalid and aria-describedby, and is announced through the live region.

import { readNumber } from './util.js';

export const $ = (sel, root = document) => root.querySelector(sel);
export const $$ = (sel, root = document) => [...root.querySelectorAll(sel)];

let uid = 0;

/**
 * A labelled text input for a number. `field` is the core's dotted name of the value
 * (`robot.tension_min`, `pose.position.x`, `spiral.radius`), `scope` the form it
 * belongs to, `label` and `unit` what the person reads; `name` is the accessible name
 * when the visible label is shared (vector rows).
 */
export function numberInput({ scope, field, label, unit = '', value, id, integer = false, range = null, optional = false, placeholder, digits }) {
  const input = document.createElement('input');
  input.type = 'text';
  input.inputMode = 'decimal';
  input.id = id || `in-${++uid}`;
  input.dataset.scope = scope;
  input.dataset.field = field;
  input.dataset.label = unit ? `${label} (${unit})` : label;
  if (integer) input.dataset.integer = '1';
  if (range) { input.dataset.min = String(range[0]); input.dataset.max = String(range[1]); }
  if (optional) input.dataset.optional = '1';
  if (placeholder) input.placeholder = placeholder;
  input.autocomplete = 'off';
  input.spellcheck = false;
  if (digits) input.dataset.digits = String(digits);
  setValue(input, value);
  return input;
}

/**
 * Puts `value` in `input`: with the input's `digits` significant digits when it has
 * them (the full value is kept and read back while the text is left as shown).
 */
export function setValue(input, value) {
  delete input.dataset.full;
  if (value === null || value === undefined || value === '') { input.value = ''; return; }
  const digits = Number(input.dataset.digits);
  if (!digits || typeof value !== 'number' || !Number.isFinite(value)) { input.value = String(value); return; }
  const shown = String(Number(value.toPrecision(digits)));
  input.value = shown;
  if (shown !== String(value)) { input.dataset.full = String(value); input.dataset.shown = shown; }
}

/** A `.field` row: label (with unit) for the input, the input, its error slot. */
export function fieldRow(options, labelHtml) {
  const div = document.createElement('div');
  div.className = 'field';
  const input = numberInput(options);
  const label = document.createElement('label');
  label.htmlFor = input.id;
  label.innerHTML = `${labelHtml || options.label}${options.unit ? ` <span class="unit">(${options.unit})</span>` : ''}`;
  div.append(label, input);
  div.insertAdjacentHTML('beforeend', `<div class="error" id="err-${input.id}" role="presentation"></div>`);
  return div;
}

/** The value of an input, or throws a FieldError naming it in the user's words. */
export function valueOf(input) {
  if (input.dataset.full !== undefined && input.value === input.dataset.shown) return Number(input.dataset.full);
  const range = input.dataset.min === undefined ? null : [Number(input.dataset.min), Number(input.dataset.max)];
  const r = readNumber(input.value, { integer: !!input.dataset.integer, optional: !!input.dataset.optional, range });
  if (r.error) throw fieldError(input.dataset.field, `${input.dataset.label}: ${r.error}`);
  return r.value;
}

/** The field the person changed last, per scope (errors go there). */
const edited = {};
document.addEventListener('input', (e) => {
  const el = e.target;
  if (el && el.dataset && el.dataset.scope && el.dataset.field) edited[el.dataset.scope] = el;
  // What the person types is what counts, even when it reads as the rounded text shown.
  if (el && el.dataset) delete el.dataset.full;
}, true);

export function fieldError(field, message) {
  return Object.assign(new Error(message), { field, worded: true });
}

function matches(inputField, field) {
  return inputField === field || inputField.startsWith(`${field}.`) || inputField.startsWith(`${field}[`);
}

/** The label of a core field: its input's, or the group's for a vector. */
function labelFor(inputs, field) {
  if (inputs.length === 1) return inputs[0].dataset.label;
  for (let el = inputs[0] && inputs[0].parentElement; el; el = el.parentElement) {
    if (el.dataset && el.dataset.groupLabel && inputs.every((i) => el.contains(i))) return el.dataset.groupLabel;
  }
  return null;
}

/** A number of a message with at most 6 significant digits (9.800000000000001e30: 9.8e30). */
export function shortNumber(text) {
  const v = Number(text);
  if (!Number.isFinite(v)) return text;
  const a = Math.abs(v);
  if (a !== 0 && (a >= 1e7 || a < 1e-4)) return v.toExponential(5).replace(/\.?0+e/, 'e').replace('e+', 'e');
  return String(Number(v.toPrecision(6)));
}

/** The core's words for what went wrong, in a designer's (no formulas, no matrices, no sections). */
const REWORDED = [
  [/\s*\(docs\/SPEC\.md[^)]*\)/g, ''],
  [/the structure matrix is rank-deficient here \(the cables cannot span the load, for example at the pulleys' height\)/g, 'the cables cannot hold the load here (for example at the height of the pulleys)'],
  [/: the structure matrix is rank-deficient/g, ': the cables cannot hold a load in every direction'],
  [/the cable is too slack to represent: w l \/ \(2H\) = \S+ exceeds \S+ \(H must be at least (\S+) N\)/g, 'too small: the cable hangs too slack to compute (H must be at least $1 N)'],
  [/invalid type: unit value, expected f64/g, 'enter a number'],
  [/invalid type: floating point `([^`]*)`, expected usize/g, 'must be a whole number, got $1'],
  [/invalid type: [^,]*, expected [a-z0-9]+/g, 'enter a number'],
  [/unknown field `([^`]*)`/g, 'unknown field "$1" (a typo?)'],
  [/\bgot NaN\b/g, 'got no number'],
];

/** "Maximum tension" as inside a sentence: "maximum tension" (symbols keep their case). */
const lowerFirst = (label) => label.charAt(0).toLowerCase() + label.slice(1);

/** The labels of a scope's inputs by the core's bare name (`tension_max`: "Maximum tension"). */
function labelsByName(scope) {
  const out = new Map();
  for (const input of $$(`[data-scope="${scope}"][data-field]`)) {
    const name = input.dataset.field.split('.').pop();
    if (/^[a-z]+_[a-z_]+$/.test(name)) out.set(name, { input, label: input.dataset.label.replace(/ \([^)]*\)$/, '') });
  }
  return out;
}

/** Serde's and the core's words that a person should not have to read. */
function plainWords(text, scope) {
  let out = REWORDED.reduce((t, [pattern, words]) => t.replace(pattern, words), text);
  out = out.replace(/(?<![\w.])-?\d+\.\d{7,}(?:e[+-]?\d+)?|(?<![\w.])-?\d+(?:\.\d+)?e[+-]?\d+/gi, shortNumber);
  if (scope) {
    const names = labelsByName(scope);
    out = out.replace(/(?<![\w.])[a-z]+_[a-z_]+\b/g, (name, offset) => (names.has(name) && offset > 0 ? `the ${lowerFirst(names.get(name).label)}` : name));
  }
  return out;
}

/**
 * An error the core finds at another field than the one the person just changed: it
 * goes to the changed field, said from there. A bound between the two ("must be below
 * tension_max (5 N), got 10 N") is turned round; any other names the field it concerns.
 */
function fromEditedField(scope, field, message) {
  const input = edited[scope];
  if (!input || !field || matches(input.dataset.field, field) || !document.contains(input)) return null;
  const other = $$(`[data-scope="${scope}"][data-field]`).find((i) => matches(i.dataset.field, field));
  if (!other) return null;
  const name = input.dataset.field.split('.').pop();
  const otherLabel = lowerFirst(other.dataset.label.replace(/ \([^)]*\)$/, ''));
  const reason = message.startsWith(`${field}: `) ? message.slice(field.length + 2) : message;
  const m = reason.match(new RegExp(`^must be (below|above) ${name} \\(([^)]*)\\), got (.*)$`));
  const text = m
    ? `must be ${m[1] === 'below' ? 'above' : 'below'} the ${otherLabel} (${m[3]}), got ${m[2]}`
    : `with this value, the ${otherLabel} ${reason}`;
  return { field: input.dataset.field, message: `${input.dataset.label}: ${text}` };
}

/**
 * Shows `message` (the core's, `field: reason`) in the user's words at the field it
 * names within `scope`, outlining only that field; elsewhere in the scope's slot.
 */
export function showError(scope, field, message, prefix = '', toEdited = true) {
  clearErrors(scope);
  // A file's error is the file's, not the last field typed; `toEdited` false keeps
  // every error at the field it names.
  const moved = prefix || !toEdited ? null : fromEditedField(scope, field, message);
  if (moved) ({ field, message } = moved);
  const inputs = field ? $$(`[data-scope="${scope}"][data-field]`).filter((i) => matches(i.dataset.field, field)) : [];
  let text = plainWords(message, scope);
  if (!(inputs.length && text.startsWith(inputs[0].dataset.label))) {
    const label = labelFor(inputs, field);
    if (field && text.startsWith(`${field}: `)) text = text.slice(field.length + 2);
    else if (field && text.startsWith(`${field}.`)) text = text.replace(/^[\w.[\]]+: /, '');
    if (label) text = `${label}: ${text}`;
    else if (!inputs.length && scope && text.startsWith(`${scope}: `)) text = text.slice(scope.length + 2);
  }
  text = prefix + text;
  const slot = (inputs[0] && document.getElementById(`err-${inputs[0].id}`)) || document.querySelector(`[data-error="${scope}"]`);
  if (slot) {
    slot.textContent = text;
    slot.classList.add('shown');
  }
  for (const input of inputs) {
    input.classList.add('invalid');
    input.setAttribute('aria-invalid', 'true');
    if (slot && slot.id) input.setAttribute('aria-describedby', slot.id);
  }
  announce(text);
  staleScope(scope, true);
  return text;
}

/** Clears the errors of `scope` and un-dims its results. */
export function clearErrors(scope) {
  for (const input of $$(`[data-scope="${scope}"].invalid, [data-scope="${scope}"][aria-invalid]`)) {
    input.classList.remove('invalid');
    input.removeAttribute('aria-invalid');
    input.removeAttribute('aria-describedby');
    const slot = document.getElementById(`err-${input.id}`);
    if (slot) { slot.textContent = ''; slot.classList.remove('shown'); }
  }
  for (const slot of $$(`[data-error="${scope}"], [data-scope-errors="${scope}"] .error.shown`)) {
    slot.textContent = '';
    slot.classList.remove('shown');
  }
  staleScope(scope, false);
}

/** Dims (or un-dims) the results that `scope`'s inputs feed: they are the last good ones. */
export function staleScope(scope, stale) {
  for (const el of $$(`[data-results~="${scope}"]`)) el.classList.toggle('stale', stale);
}

let announceTimer = null;
/** Reads `text` out through the polite live region. */
export function announce(text) {
  const region = document.getElementById('announcer');
  if (!region) return;
  clearTimeout(announceTimer);
  announceTimer = setTimeout(() => { region.textContent = text; }, 50);
}
