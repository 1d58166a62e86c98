// The browser calculator: the cablestab core (WebAssembly) behind a robot form and
// five views (pose, paper study, workspace, trajectory, single cable). The whole
// state lives in the URL hash, so a link reproduces the view. Each view is a module;
// this file starts the core and wires the page.

import init, { defaultRobot, validateRobot } from './pkg/cablestab_wasm.js';
import { Heatmap } from './heatmap.js';
import { View3D } from './view3d.js';
import { $, $$, clearErrors, showError } from './fields.js';
import { VIEWS, app, errorMessage, readHash, writeHash } from './state.js';
import { clone, debounce, download, fmt } from './util.js';
import { applyRobot, applyRobotForm, buildRobotForm, checkRobotForm } from './robot.js';
import { buildPoseForm, computePose, poseFromSpiral, render3d, setPoseInputs } from './pose.js';
import { buildStudyForm, computeGra, computeStudy } from './study.js';
import { buildWorkspaceForm, computeWorkspace, keepScale, showQuantity, workerCount } from './workspace.js';
import { buildCableForm, computeCable } from './cable.js';
import { buildForwardForm, computeForward, forwardFromPose } from './forward.js';
import { load as loadTrajectory, setupTrajectory } from './trajectory.js';
import { axisLabels, resizePlots } from './plots.js';
import { exportText } from './export.js';

window.cablestab = { timings: app.timings, axisLabels, view3dLabels: () => app.view3d && app.view3d.placed, heatmapRange: () => app.heatmap && app.heatmap.range, export: (kind, format) => exportText(kind, format), loadTrajectory: (name, text) => loadTrajectory(name, text), workerCount, ready: false };

function showView(view, focus = false) {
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
  if (view === 'cable') { computeCable(); resizePlots(); }
  writeHash();
}

function recomputeActive() {
  const { view } = app.state;
  if (view === 'pose') computePose();
  if (view === 'study') computeStudy();
  if (view === 'workspace') computeWorkspace();
  if (view === 'cable') computeCable();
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
  $('#cable-form').addEventListener('input', computeCable);
  $('#cable-form').addEventListener('change', (e) => { if (e.target.id === 'cable-given') computeCable(); });
  $('#view3d-model').addEventListener('change', (e) => { state.model3d = e.target.value; render3d(); writeHash(); });
  $('#view3d-reset').addEventListener('click', () => app.view3d.reset());
  for (const b of $$('#tabs [role="tab"]')) {
    b.addEventListener('click', () => showView(b.dataset.view));
    b.addEventListener('keydown', tabKeys);
  }
  for (const b of $$('[data-export]')) {
    b.addEventListener('click', () => {
      const { export: kind, format } = b.dataset;
      const text = exportText(kind, format);
      if (text) download(`cablestab-${kind}.${format}`, text, format === 'json' ? 'application/json' : 'text/csv');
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
  app.paperRobot = defaultRobot();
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
  app.heatmap = new Heatmap($('#heatmap'), $('#heatmap-tip'));
  setupTrajectory();
  wire();
  applyRobot(app.state.robot) || $('#status').classList.add('bad');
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
