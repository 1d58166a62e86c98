// The paper's study: the spiral under both models, Omega_d in four cases, eps, the
// grey relational degrees with a zeta slider, and Tables 3 and 4 beside the paper's.

import { inputLimits, paperTables } from './pkg/cablestab_wasm.js';
import { graOfVarying } from './gra.js';
import { $, clearErrors, fieldRow, showError, valueOf } from './fields.js';
import { MODELS, app, errorField, errorMessage, numbersShown, writeHash } from './state.js';
import { CABLE_COLOURS, clone, fmt } from './util.js';
import { MODEL_STYLE, makePlot, tone } from './plots.js';
import { cell } from './pose.js';

export const STUDY_FIELDS = [
  ['spiral.acceleration', 'spiral.acceleration', 'Vertical acceleration a', 'm/s²'],
  ['duration', 'duration', 'Duration', 's'],
  ['samples', 'samples', 'Samples', '', true],
  ['spiral.radius', 'spiral.radius', 'Radius R', 'm'],
  ['spiral.angular_speed', 'spiral.angular_speed', 'Angular speed ω', 'rad/s'],
  ['spiral.centre.0', 'spiral.centre.x', 'Centre x₀', 'm'],
  ['spiral.centre.1', 'spiral.centre.y', 'Centre y₀', 'm'],
  ['spiral.start_height', 'spiral.start_height', 'Start height z₀', 'm'],
  ['spiral.start_speed', 'spiral.start_speed', 'Start speed v₀', 'm/s'],
];

const getPath = (obj, path) => path.split('.').reduce((o, k) => (o == null ? o : o[k]), obj);
function setPath(obj, path, value) {
  const keys = path.split('.');
  const last = keys.pop();
  keys.reduce((o, k) => o[k], obj)[last] = value;
}

let PAPER = null;
export const paper = () => PAPER || (PAPER = paperTables());

export function buildStudyForm() {
  const form = $('#study-form');
  form.innerHTML = '';
  for (const [path, field, label, unit, integer] of STUDY_FIELDS) {
    const range = integer ? inputLimits().samples : null;
    form.appendChild(fieldRow({ scope: 'study', field, label, unit, value: getPath(app.state.study, path), id: `study-${path.replace(/\./g, '-')}`, integer, range }));
  }
}

function readStudyForm() {
  const out = clone(app.state.study);
  for (const [path] of STUDY_FIELDS) setPath(out, path, valueOf($(`#study-${path.replace(/\./g, '-')}`)));
  return out;
}

export function computeStudy() {
  const { calculator, timings } = app;
  if (!calculator) return;
  try {
    const params = readStudyForm();
    const t0 = performance.now();
    const study = calculator.paperStudy(params);
    const t1 = performance.now();
    timings.study.push(t1 - t0);
    clearErrors('study');
    app.state.study = params;
    app.results.study = study;
    renderStudy();
    timings.studyRender.push(performance.now() - t0);
    numbersShown();
    $('#study-info').textContent = `${params.samples} samples × 2 models solved in ${fmt(t1 - t0, 3)} ms (rendered in ${fmt(performance.now() - t0, 3)} ms); z_M = ${fmt(study.summary.midline_top[0], 6)} m straight, ${fmt(study.summary.midline_top[1], 6)} m catenary`;
    writeHash();
  } catch (e) {
    showError('study', errorField(e), errorMessage(e));
  }
}

function renderStudy() {
  const s = app.results.study;
  const t = s.times;
  const time = ['time t', 's'];
  const tSeries = [];
  const tData = [t];
  for (const m of MODELS) {
    const style = MODEL_STYLE[m];
    for (let i = 0; i < 4; i++) {
      tSeries.push({ label: `T${i + 1} ${m}`, stroke: tone(CABLE_COLOURS[i], style.alpha), width: style.width, dash: style.dash, value: (u, v) => fmt(v, 5) });
      tData.push(s[`${m}_T${i + 1}`]);
    }
  }
  makePlot('tensions', $('#plot-tensions'), { x: time, y: ['tension at P, T_P', 'N'], series: tSeries }, tData);
  const cases = [['omega_d11', 'Ω11 straight, no f(v)', '#1d4ed8', [6, 4]], ['omega_d12', 'Ω12 straight, f(v)', '#1d4ed8', []], ['omega_d21', 'Ω21 catenary, no f(v)', '#c2410c', [6, 4]], ['omega_d22', 'Ω22 catenary, f(v)', '#c2410c', []]];
  makePlot('omega', $('#plot-omega'), { x: time, y: ['dynamic stability index Ωd', ''], series: cases.map(([, label, stroke, dash], k) => ({ label, stroke, width: k % 2 ? 2.2 : 1.6, dash, value: (u, v) => fmt(v, 5) })) }, [t, ...cases.map(([k]) => s[k])]);
  makePlot('eps', $('#plot-eps'), { x: time, y: ['stability difference ε', ''], series: [{ label: 'ε = (Ω11 − Ω22)/Ω22', stroke: '#0f766e', width: 2, fill: 'rgba(15,118,110,0.08)', value: (u, v) => fmt(v, 5) }] }, [t, s.epsilon]);
  $('#eps-min').textContent = `min ε = ${fmt(s.summary.epsilon_min, 5)} (paper: ${paper().epsilon_min})`;
  renderTables();
  computeGra();
}

export function computeGra() {
  const s = app.results.study;
  if (!s) return;
  const zeta = app.state.zeta;
  $('#zeta-out').textContent = zeta.toFixed(2);
  const table4 = paper().table4;
  try {
    const factors = table4.map((r) => r.factor);
    const comparisons = [s.x, s.y, s.z, s.catenary_T1, s.catenary_T2, s.catenary_T3, s.catenary_T4, s.speed];
    const r = graOfVarying(s.omega_d22, comparisons, factors, zeta);
    app.results.gra = r.factors ? { zeta, factors: r.factors, degrees: Array.from(r.degrees), ranks: Array.from(r.ranks), constant: r.constant } : null;
    $('#gra-bars').innerHTML = graView(r, 'Ω<sub>d,22</sub>', zeta === paper().zeta ? table4 : null) + `<div class="bar-note">bars: our degrees at ζ = ${zeta.toFixed(2)}${zeta === paper().zeta ? "; ticks: the paper's Table 4" : ''}</div>`;
  } catch (e) {
    $('#gra-bars').innerHTML = `<div class="error shown">${errorMessage(e)}</div>`;
  }
}

/** The bars of `graOfVarying`'s result with a note on what was left out and why. */
export function graView(r, referenceName, reference = null, prefix = 'gra') {
  if (r.referenceConstant) return `<p class="hint" data-gra-note="reference">${referenceName} is the same at every sample (for example 0 throughout, above v<sub>max</sub>): there is no variation for the factors to explain, so there are no degrees.</p>`;
  const note = r.constant.length ? `<p class="hint" data-gra-note="constant">Left out: ${r.constant.join(', ')}, the same at every sample, so ${r.constant.length > 1 ? 'they explain' : 'it explains'} none of the variation of ${referenceName}.</p>` : '';
  return graBars(r.factors, r, reference, prefix) + note;
}

/** Bars of grey relational degrees (also used by the trajectory view). */
export function graBars(factors, r, reference, prefix = 'gra') {
  const max = Math.max(...r.degrees);
  return factors.map((f, i) => {
    const ref = reference && reference.find((t) => t.factor === f);
    const tick = ref ? `<i class="paper" style="left:${ref.degree * 100}%" title="paper ${ref.degree}"></i>` : '';
    return `<div class="bar-row ${r.ranks[i] === 1 ? 'top' : ''}"><span class="name">${f}</span>
      <div class="bar"><b style="width:${r.degrees[i] * 100}%; opacity:${0.45 + 0.55 * (r.degrees[i] / max)}"></b>${tick}</div>
      <span class="num" data-key="${prefix}.${f}" data-value="${r.degrees[i]}">${r.degrees[i].toFixed(4)}</span><span class="rank">#${r.ranks[i]}</span></div>`;
  }).join('');
}

function renderTables() {
  const s = app.results.study.summary;
  const { table3, table4 } = paper();
  const ref3 = Object.fromEntries(table3.map((r) => [r.model, r]));
  let t3 = '<thead><tr><th scope="col">model</th><th scope="col">ours min (N)</th><th scope="col">ours max (N)</th><th scope="col">paper min (N)</th><th scope="col">paper max (N)</th></tr></thead><tbody>';
  for (const mt of s.tensions) {
    t3 += `<tr><th scope="row">${mt.model}</th>${cell(mt.min, `table3.${mt.model}.min`, 5)}${cell(mt.max, `table3.${mt.model}.max`, 5)}<td class="paper">${ref3[mt.model].min}</td><td class="paper">${ref3[mt.model].max}</td></tr>`;
  }
  $('#table3').innerHTML = `${t3}</tbody>`;
  const [a, b] = s.sensitivity;
  let t4 = `<thead><tr><th scope="col">factor</th><th scope="col">ζ = ${a.zeta}</th><th scope="col">rank</th><th scope="col">ζ = ${b.zeta}</th><th scope="col">rank</th><th scope="col">paper</th><th scope="col">rank</th></tr></thead><tbody>`;
  a.factors.forEach((f, i) => {
    const ref = table4.find((r) => r.factor === f);
    t4 += `<tr><th scope="row">${f}</th>${cell(a.degrees[i], `table4.${a.zeta}.${f}`, 4)}<td>${a.ranks[i]}</td>${cell(b.degrees[i], `table4.${b.zeta}.${f}`, 4)}<td>${b.ranks[i]}</td><td class="paper">${ref.degree.toFixed(4)}</td><td class="paper">${ref.rank}</td></tr>`;
  });
  $('#table4').innerHTML = `${t4}</tbody>`;
  const p = s.parameters;
  $('#table4-note').textContent = `Our degrees at two ζ; the paper's at ζ = ${paper().zeta}. Reference Ω_d,22(t); catenary tensions at P; min-max normalisation, global extremes. Parameters: a = ${p.spiral.acceleration} m/s², ${p.duration} s, ${p.samples} samples, v_max = ${app.state.robot.speed_max} m/s, r_max = ${app.state.robot.sag_ratio_max}, z_M computed unless set. Not tuned to match the paper.`;
}
