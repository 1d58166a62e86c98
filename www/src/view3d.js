// A small orbitable 3D view on a 2D canvas: perspective projection of the frame,
// the pulleys, the end-effector and the cable shapes coloured by local tension, with
// an axis triad; labels take the colour of their cable and are placed so that they
// never overlap.
// Drag to orbit, wheel (or pinch) to zoom, double-click to reset.

import { CABLE_COLOURS, fmt, rgb, tensionColour } from './util.js';

/** The cables of a pose report as a scene draws them (each with the core's tension along
 * it) and the range of their end tensions: `{cables: null, range: [0, 1]}` when the
 * report has no distribution. */
export function sceneCables(report) {
  if (!report.distribution || !report.profiles) return { cables: null, range: [0, 1] };
  const cables = report.profiles.map((points, i) => ({ points, tensions: report.tensions[i] }));
  const all = report.distribution.cables.flatMap((c) => [c.tension_effector, c.tension_pulley]);
  return { cables, range: [Math.min(...all), Math.max(...all)] };
}

export class View3D {
  constructor(canvas, legend) {
    this.canvas = canvas;
    this.legend = legend;
    this.scene = null;
    this.reset();
    this.attach();
    new ResizeObserver(() => this.resize()).observe(canvas);
  }

  reset() {
    this.yaw = -0.65;
    this.pitch = 0.42;
    this.zoom = 1;
    this.draw();
  }

  attach() {
    let last = null;
    const c = this.canvas;
    c.addEventListener('pointerdown', (e) => {
      last = [e.clientX, e.clientY];
      c.setPointerCapture(e.pointerId);
    });
    c.addEventListener('pointermove', (e) => {
      if (!last) return;
      this.yaw -= (e.clientX - last[0]) * 0.008;
      this.pitch = Math.min(1.5, Math.max(-0.2, this.pitch + (e.clientY - last[1]) * 0.006));
      last = [e.clientX, e.clientY];
      this.draw();
    });
    const end = () => { last = null; };
    c.addEventListener('pointerup', end);
    c.addEventListener('pointercancel', end);
    c.addEventListener('wheel', (e) => {
      e.preventDefault();
      this.zoom = Math.min(4, Math.max(0.4, this.zoom * Math.exp(-e.deltaY * 0.001)));
      this.draw();
    }, { passive: false });
    c.addEventListener('dblclick', () => this.reset());
  }

  /** The base frame's x, y, z axes, rotated like the scene, in the lower-left corner. */
  triad(ctx, ratio, H, cy, sy, cp, sp) {
    const origin = [34 * ratio, H - 44 * ratio];
    const length = 22 * ratio;
    const axes = [['x', [1, 0, 0], '#dc2626'], ['y', [0, 1, 0], '#16a34a'], ['z', [0, 0, 1], '#2563eb']];
    ctx.setLineDash([]);
    ctx.lineWidth = 2 * ratio;
    ctx.font = `700 ${11 * ratio}px system-ui, sans-serif`;
    for (const [name, [dx, dy, dz], colour] of axes) {
      const rx = cy * dx - sy * dy;
      const ry = sy * dx + cy * dy;
      const up = cp * dz - sp * ry;
      const end = [origin[0] + rx * length, origin[1] - up * length];
      ctx.strokeStyle = colour;
      ctx.beginPath(); ctx.moveTo(...origin); ctx.lineTo(...end); ctx.stroke();
      ctx.fillStyle = colour;
      ctx.fillText(name, end[0] + (rx >= 0 ? 3 : -9) * ratio, end[1] + (up >= 0 ? -3 : 10) * ratio);
    }
  }

  resize() {
    const ratio = window.devicePixelRatio || 1;
    const w = Math.max(200, this.canvas.clientWidth);
    const h = Math.max(200, this.canvas.clientHeight);
    if (this.canvas.width !== Math.round(w * ratio)) {
      this.canvas.width = Math.round(w * ratio);
      this.canvas.height = Math.round(h * ratio);
    }
    this.draw();
  }

  /** scene: {pulleys: [[x,y,z]x4], midline: [x_c, y_c], position: [x,y,z], cables: [{points: [[x,y,z]...], tensions: [N at each point]}] | null, tensionRange: [lo, hi]} */
  setScene(scene) {
    this.scene = scene;
    this.draw();
  }

  draw() {
    const s = this.scene;
    const ctx = this.canvas.getContext('2d');
    const W = this.canvas.width;
    const H = this.canvas.height;
    const ratio = window.devicePixelRatio || 1;
    ctx.setTransform(1, 0, 0, 1, 0, 0);
    const bg = ctx.createLinearGradient(0, 0, 0, H);
    bg.addColorStop(0, '#f8fafc');
    bg.addColorStop(1, '#e2e8f0');
    ctx.fillStyle = bg;
    ctx.fillRect(0, 0, W, H);
    if (!s) return;
    const xs = s.pulleys.map((p) => p[0]);
    const ys = s.pulleys.map((p) => p[1]);
    const zs = s.pulleys.map((p) => p[2]);
    const centre = [(Math.min(...xs) + Math.max(...xs)) / 2, (Math.min(...ys) + Math.max(...ys)) / 2, Math.max(...zs) / 2];
    const size = Math.max(Math.max(...xs) - Math.min(...xs), Math.max(...ys) - Math.min(...ys), Math.max(...zs), 1);
    const cy = Math.cos(this.yaw), sy = Math.sin(this.yaw);
    const cp = Math.cos(this.pitch), sp = Math.sin(this.pitch);
    const distance = 2.2 * size;
    const focal = (Math.min(W, H * 1.5) * 0.62 * this.zoom * distance) / size;
    const project = ([x, y, z]) => {
      const dx = x - centre[0], dy = y - centre[1], dz = z - centre[2];
      const rx = cy * dx - sy * dy;
      const ry = sy * dx + cy * dy;
      const depth = distance + cp * ry + sp * dz;
      const up = cp * dz - sp * ry;
      const f = focal / Math.max(depth, 0.05 * distance);
      return [W / 2 + rx * f, H * 0.55 - up * f, depth];
    };
    const line = (a, b, style, width = 1, dash = []) => {
      const p = project(a), q = project(b);
      ctx.strokeStyle = style;
      ctx.lineWidth = width * ratio;
      ctx.setLineDash(dash.map((d) => d * ratio));
      ctx.beginPath();
      ctx.moveTo(p[0], p[1]);
      ctx.lineTo(q[0], q[1]);
      ctx.stroke();
    };
    // Ground: a floor under the pulleys' footprint and a grid.
    const [x0, x1, y0, y1] = [Math.min(...xs), Math.max(...xs), Math.min(...ys), Math.max(...ys)];
    ctx.setLineDash([]);
    ctx.fillStyle = 'rgba(148, 163, 184, 0.18)';
    ctx.beginPath();
    s.pulleys.map((b) => project([b[0], b[1], 0])).forEach(([px, py], i) => (i ? ctx.lineTo(px, py) : ctx.moveTo(px, py)));
    ctx.closePath();
    ctx.fill();
    const step = niceStep((x1 - x0) / 10);
    for (let x = Math.ceil(x0 / step) * step; x <= x1 + 1e-9; x += step) line([x, y0, 0], [x, y1, 0], '#cbd5e1');
    for (let y = Math.ceil(y0 / step) * step; y <= y1 + 1e-9; y += step) line([x0, y, 0], [x1, y, 0], '#cbd5e1');
    // Frame: posts and the top outline.
    s.pulleys.forEach((b, i) => {
      line([b[0], b[1], 0], b, '#475569', 3);
      line(b, s.pulleys[(i + 1) % 4], '#94a3b8', 1, [6, 5]);
    });
    // Midline (its centre from the core).
    const mid = s.midline;
    line([mid[0], mid[1], 0], [mid[0], mid[1], Math.max(...zs)], '#a3a3a3', 1, [2, 4]);
    // End-effector shadow and drop line.
    const P = s.position;
    line([P[0], P[1], 0], P, '#64748b', 1, [3, 3]);
    const shadow = project([P[0], P[1], 0]);
    ctx.setLineDash([]);
    ctx.fillStyle = 'rgba(15,23,42,0.25)';
    ctx.beginPath();
    ctx.ellipse(shadow[0], shadow[1], 7 * ratio, 3 * ratio, 0, 0, 2 * Math.PI);
    ctx.fill();
    // Cables, segment by segment, coloured by the core's tension along each (the mean of a
    // segment's ends; a straight cable's two points carry its one tension).
    const [lo, hi] = s.tensionRange || [0, 1];
    const span = Math.max(hi - lo, 1e-9);
    (s.cables || []).forEach((cable, i) => {
      const pts = cable.points;
      for (let k = 0; k + 1 < pts.length; k++) {
        const a = pts[k], b = pts[k + 1];
        const t = 0.5 * (cable.tensions[k] + cable.tensions[k + 1]);
        line(a, b, rgb(tensionColour((t - lo) / span)), 3.2);
      }
    });
    // What a card draws over the scene with the same projection (the Plan card's path).
    if (this.overlay) this.overlay({ ctx, project, ratio });
    const labels = new Labels(ctx, ratio, W, H);
    (s.cables || []).forEach((cable, i) => {
      const anchor = project(cable.points[Math.floor(cable.points.length * 0.55)]);
      labels.place(`cable ${i + 1}`, anchor, CABLE_COLOURS[i], `600 ${12 * ratio}px system-ui, sans-serif`);
    });
    if (!s.cables) {
      s.pulleys.forEach((b) => line(P, b, '#9ca3af', 1.5, [4, 4]));
    }
    // Pulleys and labels.
    s.pulleys.forEach((b, i) => {
      const p = project(b);
      ctx.setLineDash([]);
      ctx.fillStyle = '#0f172a';
      ctx.beginPath();
      ctx.arc(p[0], p[1], 5 * ratio, 0, 2 * Math.PI);
      ctx.fill();
      labels.place(`B${i + 1}`, p, CABLE_COLOURS[i], `700 ${12 * ratio}px system-ui, sans-serif`);
    });
    // End-effector.
    const e = project(P);
    ctx.fillStyle = s.cables ? '#f59e0b' : '#ef4444';
    ctx.strokeStyle = '#78350f';
    ctx.lineWidth = 1.5 * ratio;
    ctx.fillRect(e[0] - 6 * ratio, e[1] - 6 * ratio, 12 * ratio, 12 * ratio);
    ctx.strokeRect(e[0] - 6 * ratio, e[1] - 6 * ratio, 12 * ratio, 12 * ratio);
    labels.place(`P (${fmt(P[0], 4)}, ${fmt(P[1], 4)}, ${fmt(P[2], 4)}) m`, e, '#1e293b', `${11 * ratio}px system-ui, sans-serif`);
    this.triad(ctx, ratio, H, cy, sy, cp, sp);
    this.placed = labels.boxes;
    ctx.font = `${11 * ratio}px system-ui, sans-serif`;
    ctx.fillStyle = '#475569';
    ctx.fillText('drag to orbit · wheel to zoom · double-click to reset', 10 * ratio, H - 10 * ratio);
    if (this.legend) {
      this.legend.innerHTML = s.cables
        ? `<span>${fmt(lo, 4)} N</span><i class="ramp"></i><span>${fmt(hi, 4)} N</span><span class="sub">local tension along the cables</span>`
        : `<span class="warn">infeasible pose: no tension distribution</span>`;
    }
  }
}

/** Labels placed beside their anchor, trying eight positions until one is free. */
class Labels {
  constructor(ctx, ratio, W, H) {
    Object.assign(this, { ctx, ratio, W, H, boxes: [] });
  }

  place(text, [x, y], colour, font) {
    const { ctx, ratio } = this;
    ctx.font = font;
    const w = ctx.measureText(text).width + 4 * ratio;
    const h = 14 * ratio;
    const gap = 8 * ratio;
    const spots = [[gap, -gap - h], [gap, gap], [-gap - w, -gap - h], [-gap - w, gap], [-w / 2, -2 * gap - h], [-w / 2, 2 * gap], [2 * gap, -h / 2], [-2 * gap - w, -h / 2]];
    const inside = (b) => b.x >= 0 && b.y >= 0 && b.x + b.w <= this.W && b.y + b.h <= this.H;
    const free = (b) => inside(b) && this.boxes.every((o) => b.x + b.w <= o.x || o.x + o.w <= b.x || b.y + b.h <= o.y || o.y + o.h <= b.y);
    let box = null;
    for (let ring = 1; ring <= 4 && !box; ring++) {
      box = spots.map(([dx, dy]) => ({ x: x + dx * ring, y: y + dy * ring, w, h })).find(free) || null;
    }
    box = box || { x: x + gap, y: y - gap - h, w, h };
    this.boxes.push({ ...box, text });
    ctx.fillStyle = 'rgba(248, 250, 252, 0.85)';
    ctx.fillRect(box.x, box.y, box.w, box.h);
    ctx.fillStyle = colour;
    ctx.textBaseline = 'middle';
    ctx.fillText(text, box.x + 2 * ratio, box.y + h / 2);
    ctx.textBaseline = 'alphabetic';
  }
}

function niceStep(raw) {
  const p = 10 ** Math.floor(Math.log10(raw));
  const m = raw / p;
  return (m < 1.5 ? 1 : m < 3.5 ? 2 : m < 7.5 ? 5 : 10) * p;
}
