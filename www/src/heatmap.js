// Heat map over x-y of one quantity of the workspace (Omega_s, Omega_d, the largest
// tension: a colour bar; the binding constraint: categorical colours) with axes,
// pulley markers and a hover read-out; infeasible cells are hatched grey. Rows arrive
// one at a time, from several workers, in any order.

import { fmt, rgb, viridis } from './util.js';

const MARGIN = { left: 56, right: 120, top: 22, bottom: 44 };

export class Heatmap {
  constructor(canvas, tip, live) {
    this.canvas = canvas;
    this.tip = tip;
    this.live = live;
    this.grid = null;
    this.cursor = null;
    this.pointer = 'mouse';
    canvas.addEventListener('pointerdown', (e) => { this.pointer = e.pointerType; });
    canvas.addEventListener('mousemove', (e) => this.hover(e));
    canvas.addEventListener('mouseleave', () => { this.tip.hidden = true; });
    canvas.addEventListener('click', (e) => {
      const cell = this.cellAt(e);
      if (!cell) return;
      // On a touch screen the first tap shows the cell's values, a second one opens it.
      if (this.pointer === 'touch' && this.tapped !== cell.k) { this.tapped = cell.k; this.hover(e); return; }
      this.tapped = null;
      if (this.onpick) this.onpick(cell);
    });
    canvas.addEventListener('keydown', (e) => this.key(e));
    canvas.addEventListener('focus', () => { if (this.grid && !this.cursor) this.moveTo(this.bestCell() ?? 0); });
    new ResizeObserver(() => this.resize()).observe(canvas);
  }

  /** The arrow keys move over the cells (Shift: 10 at a time), Home goes to the best, Enter opens. */
  key(e) {
    if (!this.grid) return;
    const { nx, ny } = this.grid;
    const c = this.cursor || { i: 0, j: 0 };
    const step = e.shiftKey ? 10 : 1;
    const moves = { ArrowLeft: [-step, 0], ArrowRight: [step, 0], ArrowUp: [0, step], ArrowDown: [0, -step] };
    if (moves[e.key]) {
      e.preventDefault();
      const i = Math.min(nx - 1, Math.max(0, c.i + moves[e.key][0]));
      const j = Math.min(ny - 1, Math.max(0, c.j + moves[e.key][1]));
      this.moveTo(j * nx + i);
    } else if (e.key === 'Home') {
      e.preventDefault();
      const best = this.bestCell();
      if (best !== null) this.moveTo(best);
    } else if (e.key === 'Enter' || e.key === ' ') {
      e.preventDefault();
      if (this.cursor && this.onpick) this.onpick(this.cell(this.cursor.i, this.cursor.j));
    }
  }

  /** Puts the keyboard cursor on cell `k` and reads its value out. */
  moveTo(k) {
    const { nx } = this.grid;
    this.cursor = { i: k % nx, j: Math.floor(k / nx) };
    this.draw();
    const cell = this.cell(this.cursor.i, this.cursor.j);
    const best = this.bestCell();
    const text = `${this.describe(cell)}${best === k ? ', the most stable cell' : ''}`;
    this.canvas.dataset.cursor = text;
    if (this.live) this.live.textContent = text;
  }

  /** Cell (i, j): its coordinates and index. */
  cell(i, j) {
    const g = this.grid;
    const x = g.x_range[0] + (i * (g.x_range[1] - g.x_range[0])) / (g.nx - 1);
    const y = g.y_range[0] + (j * (g.y_range[1] - g.y_range[0])) / (g.ny - 1);
    return { x, y, k: j * g.nx + i };
  }

  /** A cell in words: where it is and the value shown. */
  describe({ x, y, k }) {
    const q = this.quantity;
    if (!this.known[Math.floor(k / this.grid.nx)]) return `x ${fmt(x, 4)} m, y ${fmt(y, 4)} m: not computed yet`;
    const v = this.values[q.key][k];
    const value = q.categories ? q.categories[v].label : this.feasible[k] ? `${q.short} ${fmt(v, 4)}${q.unit ? ` ${q.unit}` : ''}` : 'infeasible';
    return `x ${fmt(x, 4)} m, y ${fmt(y, 4)} m: ${value}`;
  }

  /** The most stable feasible cell of an index, or null. */
  bestCell() {
    const q = this.quantity;
    if (!this.grid || !q.best) return null;
    const v = this.values[q.key];
    let best = null;
    for (let k = 0; k < v.length; k++) if (this.feasible[k] && (best === null || v[k] > v[best])) best = k;
    return best;
  }

  resize() {
    const ratio = window.devicePixelRatio || 1;
    const w = Math.max(300, this.canvas.clientWidth);
    const h = Math.max(240, this.canvas.clientHeight);
    if (this.canvas.width !== Math.round(w * ratio) || this.canvas.height !== Math.round(h * ratio)) {
      this.canvas.width = Math.round(w * ratio);
      this.canvas.height = Math.round(h * ratio);
      this.draw();
    }
  }

  /**
   * Starts a new map: grid {nx, ny, x_range, y_range}, pulleys, marker [x, y], the
   * path in plan view, and the quantity shown: `{key, label, unit, categories?}`.
   */
  start(grid, pulleys, marker, path, quantity) {
    this.grid = grid;
    this.cursor = null;
    this.tapped = null;
    this.pulleys = pulleys;
    this.marker = marker;
    this.path = path;
    const n = grid.nx * grid.ny;
    this.values = { omega_s: new Float64Array(n), omega_d: new Float64Array(n), margin: new Float64Array(n), speed_limit: new Float64Array(n), tension_max: new Float64Array(n), binding: new Uint8Array(n) };
    // Where the index is defined (the values exist), and the core's other flags per cell.
    this.feasible = new Uint8Array(n);
    this.flags = { feasible: new Uint8Array(n), within_margin: new Uint8Array(n) };
    this.known = new Uint8Array(grid.ny);
    this.xs = null;
    this.ys = new Float64Array(grid.ny);
    this.image = new ImageData(grid.nx, grid.ny);
    this.quantity = quantity;
    this.range = [Infinity, -Infinity];
    this.draw();
  }

  /** Forgets the map: a blank canvas until the next `start`. */
  clear() {
    this.grid = null;
    this.tip.hidden = true;
    this.draw();
  }

  /** One row of every quantity (typed arrays of length nx). */
  setRow(row, data) {
    const { nx } = this.grid;
    for (const key of Object.keys(this.values)) this.values[key].set(data[key], row * nx);
    this.feasible.set(data.stable, row * nx);
    for (const key of Object.keys(this.flags)) this.flags[key].set(data[key], row * nx);
    this.known[row] = 1;
    // The core's cell coordinates, kept for exports.
    this.xs = this.xs || Float64Array.from(data.x);
    this.ys[row] = data.y;
  }

  /** Shows another quantity; `fixed` is a colour range to keep, or null for this map's. */
  setQuantity(quantity, fixed = this.fixed) {
    this.quantity = quantity;
    this.fixed = fixed;
    this.paint();
  }

  /** The range of the shown quantity over the feasible known cells. */
  dataRange() {
    const v = this.values[this.quantity.key];
    let lo = Infinity, hi = -Infinity;
    for (let j = 0; j < this.grid.ny; j++) {
      if (!this.known[j]) continue;
      for (let k = j * this.grid.nx; k < (j + 1) * this.grid.nx; k++) {
        if (this.feasible[k]) { lo = Math.min(lo, v[k]); hi = Math.max(hi, v[k]); }
      }
    }
    return [lo, hi];
  }

  /** Re-colours every known row (the colour range follows the data unless fixed). */
  paint() {
    if (!this.grid) return;
    const { nx, ny } = this.grid;
    const data = this.image.data;
    const [lo0, hi0] = this.dataRange();
    // An index or a tension is read from 0: dark means near 0, not "lowest on this map".
    this.range = this.fixed || (this.quantity.zero && hi0 >= lo0 ? [Math.min(0, lo0), hi0] : [lo0, hi0]);
    const [lo, hi] = this.range;
    const span = hi > lo ? hi - lo : 1;
    const q = this.quantity;
    const v = this.values[q.key];
    for (let j = 0; j < ny; j++) {
      const imageRow = ny - 1 - j; // y up
      for (let i = 0; i < nx; i++) {
        const k = j * nx + i;
        const o = 4 * (imageRow * nx + i);
        let c;
        if (!this.known[j]) c = [241, 245, 249];
        else if (q.categories) c = q.categories[v[k]].rgb;
        else if (!this.feasible[k]) c = (i + j) % 2 ? [203, 213, 225] : [186, 196, 210];
        else c = viridis((v[k] - lo) / span);
        data[o] = c[0]; data[o + 1] = c[1]; data[o + 2] = c[2]; data[o + 3] = 255;
      }
    }
    this.draw();
  }

  plotBox() {
    const ratio = window.devicePixelRatio || 1;
    const W = this.canvas.width, H = this.canvas.height;
    const g = this.grid;
    const aw = W - (MARGIN.left + MARGIN.right) * ratio;
    const ah = H - (MARGIN.top + MARGIN.bottom) * ratio;
    const sx = g.x_range[1] - g.x_range[0], sy = g.y_range[1] - g.y_range[0];
    const scale = Math.min(aw / sx, ah / sy);
    const x = MARGIN.left * ratio + Math.max(0, (aw - sx * scale) / 2);
    return { ratio, x, y: MARGIN.top * ratio, w: sx * scale, h: sy * scale };
  }

  draw() {
    const ctx = this.canvas.getContext('2d');
    const W = this.canvas.width, H = this.canvas.height;
    ctx.setTransform(1, 0, 0, 1, 0, 0);
    ctx.fillStyle = '#ffffff';
    ctx.fillRect(0, 0, W, H);
    if (!this.grid) return;
    const g = this.grid;
    const box = this.plotBox();
    const r = box.ratio;
    const bitmap = document.createElement('canvas');
    bitmap.width = g.nx; bitmap.height = g.ny;
    bitmap.getContext('2d').putImageData(this.image, 0, 0);
    ctx.imageSmoothingEnabled = false;
    // Cells are centred on grid points: extend by half a cell.
    const cw = box.w / (g.nx - 1), ch = box.h / (g.ny - 1);
    ctx.drawImage(bitmap, box.x - cw / 2, box.y - ch / 2, box.w + cw, box.h + ch);
    const X = (x) => box.x + ((x - g.x_range[0]) / (g.x_range[1] - g.x_range[0])) * box.w;
    const Y = (y) => box.y + box.h - ((y - g.y_range[0]) / (g.y_range[1] - g.y_range[0])) * box.h;
    // Axes.
    ctx.strokeStyle = '#334155'; ctx.lineWidth = r;
    ctx.strokeRect(box.x - cw / 2, box.y - ch / 2, box.w + cw, box.h + ch);
    ctx.fillStyle = '#334155';
    ctx.font = `${11 * r}px system-ui, sans-serif`;
    ctx.textAlign = 'center';
    // As many ticks as fit: x labels 56 px apart ("90" and "100" never run together), y labels 28 px.
    const room = (px, gap) => Math.max(2, Math.floor(px / (gap * r)));
    for (const x of ticks(g.x_range, room(box.w, 56))) {
      ctx.fillText(tickLabel(x), X(x), box.y + box.h + ch / 2 + 16 * r);
    }
    ctx.fillText('x (m)', box.x + box.w / 2, box.y + box.h + ch / 2 + 34 * r);
    ctx.textAlign = 'right';
    for (const y of ticks(g.y_range, room(box.h, 28))) ctx.fillText(tickLabel(y), box.x - cw / 2 - 6 * r, Y(y) + 4 * r);
    ctx.save();
    ctx.translate(box.x - cw / 2 - 38 * r, box.y + box.h / 2);
    ctx.rotate(-Math.PI / 2);
    ctx.textAlign = 'center';
    ctx.fillText('y (m)', 0, 0);
    ctx.restore();
    // Pulleys and the pose marker.
    ctx.textAlign = 'left';
    (this.pulleys || []).forEach((b, i) => {
      ctx.fillStyle = '#0f172a';
      ctx.beginPath(); ctx.arc(X(b[0]), Y(b[1]), 5 * r, 0, 2 * Math.PI); ctx.fill();
      ctx.font = `600 ${11 * r}px system-ui, sans-serif`;
      ctx.fillText(`B${i + 1}`, X(b[0]) + 6 * r, Y(b[1]) - 6 * r);
    });
    if (this.path && this.path.length > 1) {
      // The study's trajectory in plan view.
      ctx.strokeStyle = 'rgba(255, 255, 255, 0.9)'; ctx.lineWidth = 2 * r;
      ctx.setLineDash([6 * r, 4 * r]);
      ctx.beginPath();
      this.path.forEach(([x, y], i) => (i ? ctx.lineTo(X(x), Y(y)) : ctx.moveTo(X(x), Y(y))));
      ctx.stroke();
      ctx.setLineDash([]);
    }
    // The best cell of an index.
    const q = this.quantity;
    const v = this.values[q.key];
    const best = this.bestCell() ?? -1;
    if (best >= 0) {
      const bx0 = g.x_range[0] + ((best % g.nx) * (g.x_range[1] - g.x_range[0])) / (g.nx - 1);
      const by0 = g.y_range[0] + (Math.floor(best / g.nx) * (g.y_range[1] - g.y_range[0])) / (g.ny - 1);
      ctx.fillStyle = '#ffffff'; ctx.strokeStyle = '#0f172a'; ctx.lineWidth = 1.2 * r;
      star(ctx, X(bx0), Y(by0), 7 * r);
      ctx.fillStyle = '#0f172a';
      ctx.font = `600 ${11 * r}px system-ui, sans-serif`;
      const text = `max ${q.short} ${fmt(v[best], 4)} at (${fmt(bx0, 4)}, ${fmt(by0, 4)})`;
      const width = ctx.measureText(text).width;
      // Beside the star, on whichever side keeps it inside the map (never over the y ticks).
      const right = X(bx0) + 10 * r + width <= box.x + box.w;
      const left = right ? X(bx0) + 10 * r : Math.max(box.x + 2 * r, Math.min(X(bx0) - 10 * r - width, box.x + box.w - width));
      const ty = Y(by0) - 8 * r < box.y + 12 * r ? Y(by0) + 18 * r : Y(by0) - 8 * r;
      ctx.fillStyle = 'rgba(255, 255, 255, 0.8)';
      ctx.fillRect(left - 2 * r, ty - 11 * r, width + 4 * r, 14 * r);
      ctx.fillStyle = '#0f172a';
      ctx.fillText(text, left, ty);
    }
    if (this.marker) {
      const [mx, my] = this.marker;
      ctx.strokeStyle = '#f59e0b'; ctx.lineWidth = 2.5 * r;
      ctx.strokeRect(X(mx) - 6 * r, Y(my) - 6 * r, 12 * r, 12 * r);
    }
    if (this.cursor) {
      const c = this.cell(this.cursor.i, this.cursor.j);
      ctx.strokeStyle = '#ffffff'; ctx.lineWidth = 3 * r;
      ctx.strokeRect(X(c.x) - Math.max(cw, 6 * r) / 2 - 2 * r, Y(c.y) - Math.max(ch, 6 * r) / 2 - 2 * r, Math.max(cw, 6 * r) + 4 * r, Math.max(ch, 6 * r) + 4 * r);
      ctx.strokeStyle = '#0f172a'; ctx.lineWidth = 1.5 * r;
      ctx.strokeRect(X(c.x) - Math.max(cw, 6 * r) / 2 - 2 * r, Y(c.y) - Math.max(ch, 6 * r) / 2 - 2 * r, Math.max(cw, 6 * r) + 4 * r, Math.max(ch, 6 * r) + 4 * r);
    }
    if (q.categories) return this.drawCategories(box.x + box.w + cw / 2 + 14 * r, box.y, r);
    // Colour bar.
    const bx = box.x + box.w + cw / 2 + 48 * r, by = box.y, bh = box.h, bw = 16 * r;
    for (let k = 0; k < bh; k++) {
      ctx.fillStyle = rgb(viridis(1 - k / bh));
      ctx.fillRect(bx, by + k, bw, 1.5);
    }
    ctx.strokeStyle = '#334155'; ctx.lineWidth = r; ctx.strokeRect(bx, by, bw, bh);
    const [lo, hi] = this.range;
    ctx.fillStyle = '#334155';
    ctx.font = `${11 * r}px system-ui, sans-serif`;
    if (hi >= lo && Number.isFinite(hi)) {
      ctx.fillText(fmt(hi, 3), bx + bw + 4 * r, by + 8 * r);
      ctx.fillText(fmt((lo + hi) / 2, 3), bx + bw + 4 * r, by + bh / 2 + 4 * r);
      ctx.fillText(fmt(lo, 3), bx + bw + 4 * r, by + bh);
    }
    ctx.fillText(q.unit ? `${q.short} (${q.unit})` : q.short, bx - 20 * r, by - 6 * r);
    ctx.fillStyle = '#cbd5e1';
    ctx.fillRect(bx, by + bh + 12 * r, bw, 12 * r);
    ctx.fillStyle = '#334155';
    ctx.fillText('infeasible', bx - 10 * r, by + bh + 38 * r);
  }

  /** The legend of a categorical map: a swatch and a short name per category present. */
  drawCategories(x, y, r) {
    const ctx = this.canvas.getContext('2d');
    const present = new Set();
    const v = this.values[this.quantity.key];
    for (let j = 0; j < this.grid.ny; j++) if (this.known[j]) for (let k = j * this.grid.nx; k < (j + 1) * this.grid.nx; k++) present.add(v[k]);
    ctx.font = `${11 * r}px system-ui, sans-serif`;
    ctx.textAlign = 'left';
    this.quantity.categories.forEach((c, code) => {
      if (!present.has(code)) return;
      ctx.fillStyle = rgb(c.rgb);
      ctx.fillRect(x, y, 14 * r, 14 * r);
      ctx.strokeStyle = '#334155'; ctx.lineWidth = r; ctx.strokeRect(x, y, 14 * r, 14 * r);
      ctx.fillStyle = '#1e293b';
      ctx.fillText(c.short, x + 20 * r, y + 11 * r);
      y += 22 * r;
    });
  }

  /** The grid cell under a mouse event: {x, y, k} or null. */
  cellAt(e) {
    if (!this.grid) return null;
    const g = this.grid;
    const box = this.plotBox();
    const rect = this.canvas.getBoundingClientRect();
    const px = (e.clientX - rect.left) * box.ratio, py = (e.clientY - rect.top) * box.ratio;
    const i = Math.round(((px - box.x) / box.w) * (g.nx - 1));
    const j = Math.round(((box.y + box.h - py) / box.h) * (g.ny - 1));
    if (i < 0 || j < 0 || i >= g.nx || j >= g.ny || !this.known[j]) return null;
    return this.cell(i, j);
  }

  hover(e) {
    const cell = this.cellAt(e);
    if (!cell) { this.tip.hidden = true; return; }
    const { x, y, k } = cell;
    const rect = this.canvas.getBoundingClientRect();
    this.tip.hidden = false;
    const open = this.pointer === 'touch' ? 'tap again: open as pose' : 'click: open as pose';
    this.tip.textContent = `${this.describe({ x, y, k })} · ${open}`;
    // Beside the pointer, kept inside the map.
    const left = Math.min(e.clientX - rect.left + 14, rect.width - this.tip.offsetWidth - 4);
    this.tip.style.left = `${Math.max(0, left)}px`;
    this.tip.style.top = `${e.clientY - rect.top + 10}px`;
  }
}

function star(ctx, x, y, size) {
  ctx.beginPath();
  for (let i = 0; i < 10; i++) {
    const a = -Math.PI / 2 + (i * Math.PI) / 5;
    const rr = i % 2 ? size * 0.45 : size;
    ctx.lineTo(x + rr * Math.cos(a), y + rr * Math.sin(a));
  }
  ctx.closePath();
  ctx.fill();
  ctx.stroke();
}

function tickLabel(v) {
  const rounded = Math.round(v * 1e6) / 1e6;
  return Number.isInteger(rounded) ? String(rounded) : fmt(rounded, 3);
}

/** Round tick values over [a, b], at most about `count` of them. */
function ticks([a, b], count = 10) {
  const raw = (b - a) / Math.min(10, count);
  const p = 10 ** Math.floor(Math.log10(raw));
  const m = raw / p;
  // The smallest round step at least `raw`: never more than count + 1 ticks.
  const step = (m <= 1 + 1e-9 ? 1 : m <= 2 + 1e-9 ? 2 : m <= 5 + 1e-9 ? 5 : 10) * p;
  const out = [];
  for (let v = Math.ceil(a / step) * step; v <= b + 1e-9; v += step) out.push(v);
  return out;
}
