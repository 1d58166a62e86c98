// Small helpers shared by the page and the worker: number formatting, colour maps,
// CSV, downloads and the URL state.

export const CABLE_COLOURS = ['#2563eb', '#dc2626', '#16a34a', '#9333ea'];

/** Formats a number for a table cell with `digits` significant digits. */
export function fmt(value, digits = 5) {
  if (value === null || value === undefined) return '—';
  if (typeof value !== 'number' || !Number.isFinite(value)) return String(value);
  if (value === 0) return '0';
  const a = Math.abs(value);
  if (a >= 1e6 || a < 1e-4) return value.toExponential(digits - 1);
  const decimals = Math.max(0, digits - 1 - Math.floor(Math.log10(a)));
  return value.toFixed(Math.min(decimals, 10));
}

// Viridis, 9 stops (matplotlib), linearly interpolated.
const VIRIDIS = [
  [68, 1, 84], [72, 40, 120], [62, 74, 137], [49, 104, 142], [38, 130, 142],
  [31, 158, 137], [53, 183, 121], [109, 205, 89], [180, 222, 44], [253, 231, 37],
];
// Cool-to-hot for tensions (blue, cyan, yellow, red).
const TENSION = [[37, 99, 235], [6, 182, 212], [234, 179, 8], [220, 38, 38]];

function ramp(stops, t) {
  const x = Math.min(1, Math.max(0, Number.isFinite(t) ? t : 0)) * (stops.length - 1);
  const i = Math.min(stops.length - 2, Math.floor(x));
  const f = x - i;
  return stops[i].map((c, k) => Math.round(c + f * (stops[i + 1][k] - c)));
}

export const viridis = (t) => ramp(VIRIDIS, t);
export const tensionColour = (t) => ramp(TENSION, t);
export const rgb = ([r, g, b]) => `rgb(${r},${g},${b})`;

/** A CSV cell: numbers at full precision, null as an empty cell, text quoted when it must be. */
function cell(v) {
  if (v === null || v === undefined) return '';
  const s = String(v);
  return /[",\n]/.test(s) ? `"${s.replace(/"/g, '""')}"` : s;
}

/** CSV text from a header and rows (numbers at full precision, null as an empty cell). */
export function csv(header, rows) {
  return [header, ...rows].map((r) => r.map(cell).join(',')).join('\n') + '\n';
}

/**
 * The rows of a trajectory's CSV, after its column names: t, x, y, z, speed, the pose
 * record (`columns`, a cell left empty where its quantity does not exist), binding
 * and reason. Used by the page and by the worker (large files).
 */
export function trajectoryRows(r, columns) {
  const { series } = r;
  const lines = new Array(r.t.length);
  for (let k = 0; k < r.t.length; k++) {
    const cells = [r.t[k], r.x[k], r.y[k], r.z[k], r.speed[k]];
    for (const c of columns) cells.push(series.defined[c.name][k] ? series[c.name][k] : null);
    cells.push(r.binding[k], series.reason[k]);
    lines[k] = cells.map(cell).join(',');
  }
  return lines.length ? `${lines.join('\n')}\n` : '';
}

/** Offers `content` (text or a Blob) as a file download. */
export function download(name, content, type) {
  const blob = content instanceof Blob ? content : new Blob([content], { type });
  const a = document.createElement('a');
  a.href = URL.createObjectURL(blob);
  a.download = name;
  document.body.appendChild(a);
  a.click();
  a.remove();
  setTimeout(() => URL.revokeObjectURL(a.href), 1000);
}

/** JSON that keeps typed arrays as arrays. */
export function toJson(value) {
  return JSON.stringify(value, (_k, v) => (ArrayBuffer.isView(v) ? Array.from(v) : v), 2);
}

/** The fields of `value` that differ from `base` (deep, for plain objects). */
export function diff(value, base) {
  if (typeof value !== 'object' || value === null || Array.isArray(value)) {
    return JSON.stringify(value) === JSON.stringify(base) ? undefined : value;
  }
  const out = {};
  for (const key of Object.keys(value)) {
    const d = diff(value[key], base ? base[key] : undefined);
    if (d !== undefined) out[key] = d;
  }
  return Object.keys(out).length ? out : undefined;
}

/** Deep merge of plain objects (`patch` wins; arrays replaced). */
export function merge(base, patch) {
  if (typeof patch !== 'object' || patch === null || Array.isArray(patch)) return patch === undefined ? base : patch;
  const out = Array.isArray(base) ? [...base] : { ...base };
  for (const [k, v] of Object.entries(patch)) out[k] = merge(base ? base[k] : undefined, v);
  return out;
}

export const clone = (v) => JSON.parse(JSON.stringify(v));

/** A debounced function (trailing call after `ms`). */
export function debounce(fn, ms) {
  let timer = null;
  return (...args) => {
    clearTimeout(timer);
    timer = setTimeout(() => fn(...args), ms);
  };
}

/**
 * Reads a number typed by a person: `{value}` or `{error}` in their words. A decimal
 * comma is accepted when it cannot mean anything else ("2,5" = 2.5); "1,000.5" and
 * "1.000,5" are refused, since their reading depends on the country.
 */
export function readNumber(text, { integer = false, optional = false, range = null } = {}) {
  let t = String(text).trim().replace(/\u2212/g, '-');
  if (t === '') return optional ? { value: null } : { error: 'enter a number' };
  if (/^[+-]?\d*,\d+$/.test(t)) t = t.replace(',', '.');
  else if (t.includes(',')) return { error: `"${text}" mixes commas and points: write a decimal point (2.5) and no thousands separator` };
  if (!/^[+-]?(\d+\.?\d*|\.\d+)(e[+-]?\d+)?$/i.test(t)) return { error: `"${text}" is not a number` };
  const value = Number(t);
  if (!Number.isFinite(value)) return { error: `${text} is too large` };
  if (integer && !Number.isInteger(value)) return { error: `must be a whole number, got ${text}` };
  if (range && !(value >= range[0] && value <= range[1])) return { error: `must be between ${range[0]} and ${range[1]}, got ${value}` };
  return { value };
}

/** A number for an input box: full precision up to 10 significant digits, and
 * round-off noise next to zero (3.8e-16 from cos(pi/2)) shown as 0. */
export function inputText(value, scale = 1) {
  if (!Number.isFinite(value)) return '';
  if (Math.abs(value) < 1e-12 * Math.max(1, Math.abs(scale))) return '0';
  return String(Number(value.toPrecision(10)));
}
