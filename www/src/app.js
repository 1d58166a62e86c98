// The browser calculator: the cablestab core (WebAssembly) behind a robot form and
// six views (pose, paper study, workspace, trajectory, plan, single cable). The whole
// state lives in the URL hash, so a link reproduces the view. Each view is a module;
// this file starts the core and wires the page.

import init, { defaultRobot, inputLimits, paperDefaults, validateRobot } from './pkg/cablestab_wasm.js';
import { Heatmap } from './heatmap.js';
import { View3D } from './view3d.js';
import { $, $$, clearErrors, showError } from './fields.js';
import { VIEWS, app, errorMessage, readHash, setPaperDefaults, writeHash } from './state.js';
import { clone, debounce, download, fmt } from './util.js';
import { applyRobot, applyRobotForm, buildRobotForm, checkRobotForm } from './robot.js';
import { buildPoseForm, computePose, poseFromSpiral, render3d, setPoseInputs } from './pose.js';
import { buildStudyForm, computeGra, computeStudy } from './study.js';
import { buildWorkspaceForm, computeWorkspace, keepScale, showQuantity, showSpiral, workerCount } from './workspace.js';
import { buildCableForm, cableEdited, cableFromRobot, computeCable } from './cable.js';
import { buildForwardForm, computeForward, forwardFromPose } from './forward.js';
import { exportInWorker, load as loadTrajectory, setupTrajectory } from './trajectory.js';
import { axisLabels, resizePlots } from './plots.js';
import { buildPlanCard, runPlan, showPlan, wirePlanExports } from './plan.js';
import { exportText, trajectoryHead } from './export.js';

window.cablestab = { timings: app.timings, axisLabels, view3dLabels: () => app.view3d && app.view3d.placed, heatmapRange: () => app.heatmap && app.heatmap.range, heatmapPath: () => app.heatmap && app.heatmap.path, export: (kind, format) => exportText(kind, format), loadTrajectory: (name, text) => loadTrajectory(name, text), workerCount, ready: false };

/** One column (phone, narrow window): the robot panel folds away and views scroll into sight. */
const narrow = () => window.matchMedia('(max-width: 980px)').matches;

/** The robot panel open or folded (to a one-line summary). */
export function foldRobot(open) {
  $('#robot-toggle').setAttribute('aria-expanded', String(open));
  $('#robot-body').hidden = !open;
  const r = app.state.robot;
  const xs = r.pulleys.map((b) => b[0]), ys = r.pulleys.map((b) => b[1]), zs = r.pulleys.map((b) => b[2]);
  const short = (v) => String(Number(v.toPrecision(4)));
  const span = (v) => short(Math.max(...v) - Math.min(...v));
  const height = Math.min(...zs) === Math.max(...zs) ? short(zs[0]) : `${short(Math.min(...zs))}–${short(Math.max(...zs))}`;
  $('#robot-summary').textContent = open ? '' : `pulleys ${span(xs)} × ${span(ys)} m at ${height} m · ρ ${short(r.cable_density)} kg/m · m_p ${short(r.end_effector_mass)} kg`;
}

/** What a download button saves, for its accessible name ("CSV of the pose record"). */
const EXPORT_NAMES = {
  robot: 'robot', pose: 'pose reports of both models', 'pose-record': 'pose record', study: 'study series', gra: 'grey relational degrees',
  table3: 'Table 3', table4: 'Table 4', workspace: 'workspace map', trajectory: 'trajectory results', cable: 'single cable', 'cable-profile': 'cable profile',
};

function showView(view, focus = false, tapped = false) {
  const { state, results } = app;
  state.view = view;
  for (const b of $$('#tabs [role="tab"]')) {
    const selected = b.dataset.view === view;
    b.setAttribute('aria-selected', String(selected));
    b.tabIndex = selected ? 0 : -1;
    if (selected && focus) b.focus();
  }
  for (const v of $$('.view')) v.hidden = v.id !== `view-${view}`;
  if (view === 'pose') { computePose(); app.view3d.resize(); }
  if (view === 'study') { if (!results.study) computeStudy(); resizePlots(); }
  if (view === 'workspace') { app.heatmap.resize(); if (!results.workspace) computeWorkspace(); }
  if (view === 'trajectory') resizePlots();
  if (view === 'plan') { showPlan(); resizePlots(); }
  if (view === 'cable') { cableFromRobot(); computeCable(); resizePlots(); }
  writeHash();
  if (tapped && narrow()) {
    // Show what the tab opened where the eye is: the view's top under the tabs.
    const top = $(`#view-${view}`).getBoundingClientRect().top;
    if (top > window.innerHeight * 0.4 || top < 0) $(`#view-${view}`).scrollIntoView({ block: 'start' });
  }
}

function recomputeActive() {
  const { view } = app.state;
  if (view === 'pose') computePose();
  if (view === 'study') computeStudy();
  if (view === 'workspace') computeWorkspace();
  if (view === 'cable') computeCable();
  if (view === 'plan') runPlan();
}

/** The ARIA tabs pattern: arrow keys, Home and End move between the tabs. */
function tabKeys(e) {
  const tabs = $$('#tabs [role="tab"]');
  const k = tabs.indexOf(e.target);
  const next = { ArrowRight: k + 1, ArrowLeft: k - 1, Home: 0, End: tabs.length - 1 }[e.key];
  if (next === undefined) return;
  e.preventDefault();
  showView(tabs[(next + tabs.length) % tabs.length].dataset.view, true);
}

function wire() {
  const { state } = app;
  app.heatmap.onpick = ({ x, y }) => {
    // Open the clicked cell as a pose at rest at the map's height.
    setPoseInputs({ position: [x, y, state.workspace.height], velocity: [0, 0, 0], acceleration: [0, 0, 0], external_force: [0, 0, 0] });
    showView('pose');
  };
  const robotChanged = debounce(() => { if (applyRobotForm()) recomputeActive(); }, 120);
  // Validate at once (cheap), rebuild the calculator after a pause.
  $('#robot-form').addEventListener('input', () => { if (checkRobotForm()) robotChanged(); });
  $('#robot-reset').addEventListener('click', () => { state.robot = clone(app.paperRobot); buildRobotForm(); applyRobot(state.robot); recomputeActive(); });
  $('#robot-open').addEventListener('click', () => $('#robot-file').click());
  $('#robot-file').addEventListener('change', async (e) => {
    const file = e.target.files[0];
    if (!file) return;
    let spec;
    try { spec = JSON.parse(await file.text()); } catch (err) { spec = err; }
    clearErrors('robot');
    if (spec instanceof Error) {
      showError('robot', 'robot', `${file.name}: not a JSON file (${spec.message})`);
    } else {
      try {
        state.robot = validateRobot(spec);
        buildRobotForm();
        if (applyRobot(state.robot)) recomputeActive();
      } catch (err) {
        showError('robot', err.field, errorMessage(err), `${file.name}: `);
        document.body.classList.add('robot-invalid');
      }
    }
    e.target.value = '';
  });
  $('#pose-form').addEventListener('input', (e) => { if (e.target.id !== 'spiral-t') computePose(); });
  $('#pose-form').addEventListener('submit', (e) => e.preventDefault());
  $('#pose-from-spiral').addEventListener('click', poseFromSpiral);
  $('#forward-run').addEventListener('click', computeForward);
  $('#forward-from-pose').addEventListener('click', forwardFromPose);
  $('#forward-form').addEventListener('submit', (e) => { e.preventDefault(); computeForward(); });
  $('#study-form').addEventListener('input', debounce(computeStudy, 150));
  $('#zeta').addEventListener('input', (e) => { state.zeta = Number(e.target.value); computeGra(); writeHash(); });
  $('#workspace-run').addEventListener('click', computeWorkspace);
  $('#workspace-form').addEventListener('change', (e) => {
    if (e.target.id === 'workspace-quantity') showQuantity();
    else if (e.target.id === 'workspace-keep') keepScale();
    else computeWorkspace();
  });
  $('#cable-form').addEventListener('input', () => { cableEdited(); computeCable(); });
  $('#cable-from-pose').addEventListener('click', () => cableFromRobot(Number($('#cable-from').value)));
  $('#cable-form').addEventListener('change', (e) => { if (e.target.id === 'cable-given') computeCable(); });
  $('#view3d-model').addEventListener('change', (e) => { state.model3d = e.target.value; render3d(); writeHash(); });
  $('#view3d-reset').addEventListener('click', () => app.view3d.reset());
  $('#workspace-spiral').addEventListener('change', showSpiral);
  $('#robot-toggle').addEventListener('click', () => foldRobot($('#robot-body').hidden));
  for (const link of $$('.skip-link')) {
    link.addEventListener('click', (e) => {
      // The robot's skip link opens a folded panel; both move the focus, not only the scroll.
      e.preventDefault();
      const target = $(link.getAttribute('href'));
      if (target.id === 'robot-panel') foldRobot(true);
      const view = `#view-${app.state.view}`;
      const first = target.id === 'content' ? $(`${view} input[type="text"], ${view} input[type="file"], ${view} select`) : $('#robot-form input');
      (first || target).focus();
    });
  }
  for (const b of $$('#tabs [role="tab"]')) {
    b.addEventListener('click', () => showView(b.dataset.view, false, true));
    b.addEventListener('keydown', tabKeys);
  }
  for (const b of $$('[data-export]')) {
    b.setAttribute('aria-label', `${b.textContent} of the ${EXPORT_NAMES[b.dataset.export]}`);
    b.addEventListener('click', () => {
      const { export: kind, format } = b.dataset;
      const name = `cablestab-${kind}.${format}`;
      if (kind === 'trajectory' && format === 'csv') {
        // Built in the worker that holds the results; on the page only when it no longer does.
        exportInWorker(trajectoryHead()).then((blob) => { const content = blob || exportText(kind, format); if (content) download(name, content, 'text/csv'); });
        return;
      }
      const text = exportText(kind, format);
      if (text) download(name, text, format === 'json' ? 'application/json' : 'text/csv');
    });
  }
  $('#copy-link').addEventListener('click', async () => {
    writeHash();
    await new Promise((r) => setTimeout(r, 200));
    try { await navigator.clipboard.writeText(location.href); $('#status').textContent = 'link copied'; } catch { $('#status').textContent = 'link is in the address bar'; }
  });
  window.addEventListener('resize', debounce(resizePlots, 100));
}

async function main() {
  const t0 = performance.now();
  await init();
  app.timings.load = performance.now() - t0;
  setPaperDefaults(paperDefaults());
  app.paperRobot = defaultRobot();
  app.paperValid = validateRobot(app.paperRobot);
  $('#trajectory-limit').textContent = inputLimits().poses.toLocaleString('en').replace(/,/g, '\u202f');
  app.state = readHash();
  buildRobotForm();
  buildPoseForm();
  buildForwardForm();
  buildStudyForm();
  buildWorkspaceForm();
  buildCableForm();
  $('#zeta').value = String(app.state.zeta);
  $('#view3d-model').value = app.state.model3d;
  app.view3d = new View3D($('#view3d'), $('#view3d-legend'));
  app.heatmap = new Heatmap($('#heatmap'), $('#heatmap-tip'), $('#heatmap-live'));
  setupTrajectory();
  buildPlanCard();
  wire();
  wirePlanExports();
  applyRobot(app.state.robot) || $('#status').classList.add('bad');
  foldRobot(!narrow());
  showView(VIEWS.includes(app.state.view) ? app.state.view : 'pose');
  $('#status').textContent = `core ready in ${fmt(app.timings.load, 3)} ms`;
  window.cablestab.ready = true;
  window.cablestab.state = () => clone(app.state);
  window.cablestab.results = app.results;
}

main().catch((e) => {
  $('#status').textContent = `failed to start: ${errorMessage(e)}`;
  $('#status').classList.add('bad');
  console.error(e);
});
