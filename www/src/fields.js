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
export function numberInput({ scope, field, label, unit = '', value, id, integer = false, optional = false, placeholder }) {
  const input = document.createElement('input');
  input.type = 'text';
  input.inputMode = 'decimal';
  input.id = id || `in-${++uid}`;
  input.dataset.scope = scope;
  input.dataset.field = field;
  input.dataset.label = unit ? `${label} (${unit})` : label;
  if (integer) input.dataset.integer = '1';
  if (optional) input.dataset.optional = '1';
  if (placeholder) input.placeholder = placeholder;
  input.autocomplete = 'off';
  input.spellcheck = false;
  input.value = value === null || value === undefined ? '' : String(value);
  return input;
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
  const r = readNumber(input.value, { integer: !!input.dataset.integer, optional: !!input.dataset.optional });
  if (r.error) throw fieldError(input.dataset.field, `${input.dataset.label}: ${r.error}`);
  return r.value;
}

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

/** Serde's and the core's words that a person should not have to read. */
function plainWords(text) {
  return text
    .replace(/invalid type: unit value, expected f64/g, 'enter a number')
    .replace(/invalid type: floating point `([^`]*)`, expected usize/g, 'must be a whole number, got $1')
    .replace(/invalid type: [^,]*, expected [a-z0-9]+/g, 'enter a number')
    .replace(/unknown field `([^`]*)`/g, 'unknown field "$1" (a typo?)')
    .replace(/\bgot NaN\b/g, 'got no number');
}

/**
 * Shows `message` (the core's, `field: reason`) in the user's words at the field it
 * names within `scope`, outlining only that field; elsewhere in the scope's slot.
 */
export function showError(scope, field, message, prefix = '') {
  clearErrors(scope);
  const inputs = field ? $$(`[data-scope="${scope}"][data-field]`).filter((i) => matches(i.dataset.field, field)) : [];
  let text = plainWords(message);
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
