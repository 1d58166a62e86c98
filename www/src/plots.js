// uPlot charts with axis labels that carry quantity and unit, and legend markers
// drawn with each series' dash, so that straight and catenary differ in the legend too.

import uPlot from './vendor/uPlot.esm.js';

const plots = {};

/** Straight cables: dashed and a lighter tone of the cable colour; catenary: solid. */
export const MODEL_STYLE = {
  straight: { dash: [6, 4], width: 1.6, alpha: 0.6 },
  catenary: { dash: undefined, width: 2.2, alpha: 1 },
};

export function tone(hex, alpha) {
  if (alpha >= 1) return hex;
  const n = parseInt(hex.slice(1), 16);
  const mix = (c) => Math.round(c * alpha + 255 * (1 - alpha));
  return `rgb(${mix(n >> 16)},${mix((n >> 8) & 255)},${mix(n & 255)})`;
}

function width(el) {
  return Math.max(240, el.clientWidth - 4);
}

/**
 * Draws (or updates) plot `key` in `el`: `x` and `y` are `[quantity, unit]`,
 * `series` uPlot series after the x one, `data` `[xs, ...ys]`.
 */
export function makePlot(key, el, { x, y, series }, data) {
  const label = ([q, unit]) => (unit ? `${q} (${unit})` : q);
  const signature = JSON.stringify([x, y, series.map((s) => s.label)]);
  if (plots[key] && plots[key].signature === signature) {
    plots[key].setData(data);
    if (el.offsetParent && plots[key].width !== width(el)) plots[key].setSize({ width: width(el), height: 260 });
    return plots[key];
  }
  if (plots[key]) plots[key].destroy();
  const opts = {
    width: width(el),
    height: 260,
    scales: { x: { time: false } },
    series: [{ label: label(x) }, ...series],
    axes: [{ label: label(x) }, { label: label(y), size: 64 }],
    legend: { markers: { dash: (u, i) => (u.series[i].dash && u.series[i].dash.length ? 'dashed' : 'solid') } },
  };
  plots[key] = new uPlot(opts, data, el);
  plots[key].signature = signature;
  return plots[key];
}

/**
 * Plot data `[xs, ...ys]` of series given as `{values, defined}` (typed arrays; a
 * value whose `defined` is 0 is a gap, null). A long series keeps the samples that
 * keep its lines as drawn: of each of `buckets` runs of x, the first and last sample
 * and, per series, its lowest, its highest and its first gap.
 */
export function plotData(xs, series, buckets = 1500) {
  const n = xs.length;
  let keep;
  if (n <= 4 * buckets) {
    keep = Array.from({ length: n }, (_, k) => k);
  } else {
    keep = [];
    const run = new Int32Array(2 + 3 * series.length);
    for (let b = 0; b < buckets; b++) {
      const from = Math.floor((b * n) / buckets);
      const to = Math.floor(((b + 1) * n) / buckets);
      let m = 0;
      run[m++] = from;
      run[m++] = to - 1;
      for (const { values, defined } of series) {
        let lo = -1, hi = -1, gap = -1;
        for (let k = from; k < to; k++) {
          if (!defined[k]) { if (gap < 0) gap = k; continue; }
          if (lo < 0 || values[k] < values[lo]) lo = k;
          if (hi < 0 || values[k] > values[hi]) hi = k;
        }
        if (lo >= 0) { run[m++] = lo; run[m++] = hi; }
        if (gap >= 0) run[m++] = gap;
      }
      const sorted = run.subarray(0, m).sort();
      for (let j = 0; j < m; j++) if (j === 0 || sorted[j] !== sorted[j - 1]) keep.push(sorted[j]);
    }
  }
  const out = [new Float64Array(keep.length)];
  for (let j = 0; j < keep.length; j++) out[0][j] = xs[keep[j]];
  for (const { values, defined } of series) {
    const y = new Array(keep.length);
    for (let j = 0; j < keep.length; j++) y[j] = defined[keep[j]] ? values[keep[j]] : null;
    out.push(y);
  }
  return out;
}

export function resizePlots() {
  for (const p of Object.values(plots)) if (p.root.parentElement.offsetParent) p.setSize({ width: width(p.root.parentElement), height: 260 });
}

/** The axis labels of plot `key` (uPlot draws them on its canvas; for tests and tools). */
export const axisLabels = (key) => (plots[key] ? plots[key].axes.map((a) => a.label) : null);
