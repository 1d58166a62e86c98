// The forward-statics card (docs/SPEC.md section 12.3): four unstrained winch lengths and
// the external force in; where the end-effector rests, the tensions, which cables are
// slack and f_min out, and the pose in the 3D view. The core solves it (wasm
// `Calculator.forward`); this file only reads the form and shows the result.

import { $, clearErrors, fieldRow, setValue, showError, valueOf } from './fields.js';
import { app, errorField, errorMessage } from './state.js';
import { fmt } from './util.js';
import { cell, render3d } from './pose.js';

const LENGTHS = [0, 1, 2, 3].map((i) => [`forward-length-${i + 1}`, `forward.lengths[${i + 1}]`, `Winch length L0_${i + 1}`, `L<sub>0,${i + 1}</sub> winch ${i + 1}`]);
const FORCES = ['x', 'y', 'z'].map((axis, k) => [`forward-force-${axis}`, `forward.external_force[${k}]`, `External force ${axis}`, `f<sub>e,${axis}</sub>`]);

export function buildForwardForm() {
  const form = $('#forward-form');
  form.innerHTML = `<div class="field"><label for="forward-model">cables</label><select id="forward-model"><option value="catenary">catenary</option><option value="straight">straight</option></select></div>`;
  for (const [id, field, label, html] of LENGTHS) form.appendChild(fieldRow({ scope: 'forward', field, label, unit: 'm', value: '', id, digits: 7 }, html));
  for (const [id, field, label, html] of FORCES) form.appendChild(fieldRow({ scope: 'forward', field, label, unit: 'N', value: 0, id, digits: 7 }, html));
}

/** "Lengths of this pose": the winch lengths the pose card shows, for the chosen model. */
export function forwardFromPose() {
  const report = app.results.pose && app.results.pose[$('#forward-model').value];
  if (!report || !report.real_cables) {
    showError('forward', null, 'This pose is infeasible for these cables: it has no winch lengths to take.');
    return;
  }
  // Seven digits shown (0.1 mm at 1 km), the full lengths kept while the text is left as shown.
  report.real_cables.unstrained_lengths.forEach((l, i) => setValue($(`#${LENGTHS[i][0]}`), l));
  report.pose.external_force.forEach((f, k) => setValue($(`#${FORCES[k][0]}`), f));
  computeForward();
}

export function computeForward() {
  const { calculator } = app;
  if (!calculator) return;
  try {
    const input = {
      lengths: LENGTHS.map(([id]) => valueOf($(`#${id}`))),
      external_force: FORCES.map(([id]) => valueOf($(`#${id}`))),
      guess: null,
    };
    const model = $('#forward-model').value;
    const solution = calculator.forward(input, model);
    clearErrors('forward');
    app.results.forward = solution;
    app.show3d = 'forward';
    renderForward(solution);
    render3d();
  } catch (e) {
    app.results.forward = null;
    $('#forward-result').innerHTML = '';
    showError('forward', errorField(e), errorMessage(e));
  }
}

function renderForward(f) {
  const P = f.position;
  const frequency = f.stiffness && f.stiffness.frequencies
    ? `f<sub>min</sub> <span data-key="forward.f_min" data-value="${f.stiffness.frequencies[0]}">${fmt(f.stiffness.frequencies[0], 4)}</span> Hz`
    : f.stiffness ? 'no frequency: K is not positive definite' : 'rigid (straight inextensible cables)';
  const head = `<div class="forward-pose">P = (${['x', 'y', 'z'].map((a, k) => `<span data-key="forward.position.${k}" data-value="${P[k]}">${fmt(P[k], 7)}</span>`).join(', ')}) m ·
    ${f.stable ? '<span class="okay">stable</span>' : '<span class="warn">unstable equilibrium</span>'} · ${frequency} ·
    ${f.iterations} Newton steps${f.continued ? ' (continuation)' : ''} · residual ${fmt(f.residual, 2)} · shown in the 3D view</div>`;
  let table = '<thead><tr><th scope="col">cable</th><th scope="col">state</th><th scope="col">T<sub>P</sub> (N)</th><th scope="col">T<sub>B</sub> (N)</th><th scope="col">H (N)</th><th scope="col">stretch (m)</th></tr></thead><tbody>';
  f.cables.forEach((c, i) => {
    table += `<tr><th scope="row">${i + 1}</th><td data-key="forward.taut.${i}">${c.taut ? 'taut' : '<span class="warn">slack</span>'}</td>${cell(c.tension_effector, `forward.tension_effector.${i}`)}${cell(c.tension_pulley, `forward.tension_pulley.${i}`)}${cell(c.horizontal_force, `forward.horizontal_force.${i}`)}${cell(c.stretch, `forward.stretch.${i}`)}</tr>`;
  });
  $('#forward-result').innerHTML = `${head}<div class="table-wrap" tabindex="0" role="region" aria-label="Forward statics cables"><table class="results compact">${table}</tbody></table></div>`;
}
