// Unit tests of the wasm API in Node (node --test), on the bindings that
// `cargo xtask www` built into target/www/pkg: the same module the page loads.

import { test } from 'node:test';
import assert from 'node:assert/strict';
import fs from 'node:fs';
import os from 'node:os';
import { execFileSync } from 'node:child_process';
import path from 'node:path';
import { fileURLToPath } from 'node:url';

const root = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '../..');
const pkg = path.join(root, 'target/www/pkg');
const api = await import(path.join(pkg, 'cablestab_wasm.js'));
api.initSync({ module: fs.readFileSync(path.join(pkg, 'cablestab_wasm_bg.wasm')) });
const { Calculator, defaultRobot, paperDefaults, recordColumns, robotFields, validateRobot, solveCable, graSequences } = api;

const close = (got, want, rel = 1e-6) => assert.ok(Math.abs(got - want) <= rel * Math.abs(want), `${got} vs ${want}`);

/** Every number in a plain object is finite (NaN and infinities become null). */
function assertNoNaN(value, where = 'value') {
  if (typeof value === 'number') assert.ok(Number.isFinite(value), `${where} is ${value}`);
  else if (ArrayBuffer.isView(value)) value.forEach((v, i) => assert.ok(Number.isFinite(v), `${where}[${i}] is ${v}`));
  else if (value && typeof value === 'object') for (const [k, v] of Object.entries(value)) assertNoNaN(v, `${where}.${k}`);
}

/** Runs `fn`, expects a thrown JS Error, returns it. */
function thrown(fn) {
  try {
    fn();
  } catch (e) {
    assert.ok(e instanceof Error, `threw a ${typeof e}, not an Error: ${e}`);
    return e;
  }
  assert.fail('did not throw');
}

test('defaultRobot is the paper robot and validates', () => {
  const robot = defaultRobot();
  assert.deepEqual(robot.pulleys[2], [100, 90, 23]);
  assert.equal(robot.cable_density, 0.188);
  assert.equal(robot.midline_top, null);
  assert.deepEqual(validateRobot({}), robot);
});

test('robotFields is every number of the paper robot, where the core names it', () => {
  const robot = defaultRobot();
  const fields = robotFields();
  const at = (field) => {
    const m = field.match(/^robot\.pulleys\[(\d)\]\.([xyz])$/);
    if (m) return robot.pulleys[Number(m[1])]['xyz'.indexOf(m[2])];
    const w = field.match(/^robot\.weights\.(\w+)$/);
    return w ? robot.weights[w[1]] : robot[field.slice('robot.'.length)] ?? 0;
  };
  for (const f of fields) assert.equal(typeof at(f.field), 'number', f.field);
  assert.equal(fields.length, 12 + 14);
  assert.deepEqual(fields.filter((f) => f.absent).map((f) => [f.field, f.absent]), [['robot.midline_top', 'computed'], ['robot.cable_stiffness', 'inextensible']]);
  // A bad value of each field is refused with that field's name (or a group above it).
  for (const f of fields.filter((g) => !g.field.startsWith('robot.weights'))) {
    const e = thrown(() => validateRobot(setField(robot, f.field, -1e300)));
    assert.ok(f.field.startsWith(e.field), `${f.field}: ${e.field}`);
  }
});

/** A copy of `robot` with `field` set to `value`. */
function setField(robot, field, value) {
  const copy = JSON.parse(JSON.stringify(robot));
  const m = field.match(/^robot\.pulleys\[(\d)\]\.([xyz])$/);
  if (m) copy.pulleys[Number(m[1])]['xyz'.indexOf(m[2])] = value;
  else copy[field.slice('robot.'.length)] = value;
  return copy;
}

test('paperDefaults is the paper spiral and its start pose', () => {
  const { spiral, pose, cable_weight } = paperDefaults();
  assert.deepEqual(spiral.centre, [18.5, 20]);
  assert.deepEqual(pose.position, [28.5, 20, 10]);
  close(pose.velocity[1], 2 * Math.PI, 1e-15);
  close(pose.acceleration[0], -0.4 * Math.PI * Math.PI, 1e-15);
  assert.equal(cable_weight, defaultRobot().cable_density * defaultRobot().gravity);
});

test('a bad robot throws the core message with the field', () => {
  const e = thrown(() => validateRobot({ ...defaultRobot(), tension_min: -5 }));
  assert.equal(e.field, 'robot.tension_min');
  assert.match(e.message, /^robot\.tension_min: must be positive, got -5$/);
  const nan = thrown(() => validateRobot({ ...defaultRobot(), gravity: NaN }));
  assert.equal(nan.field, 'robot.gravity');
  assert.match(nan.message, /finite/);
  const unknown = thrown(() => validateRobot({ mass: 3 }));
  assert.match(unknown.message, /unknown field/);
  const collinear = thrown(() => validateRobot({ pulleys: [[0, 0, 23], [50, 0, 23], [100, 0, 23], [75, 0, 23]] }));
  assert.equal(collinear.field, 'robot.pulleys');
});

test('pose: both models, worked straight tensions, no NaN', () => {
  const calc = new Calculator(defaultRobot());
  const both = calc.poseBoth({ position: [28.5, 20, 10], acceleration: [-3.947842, 0, -0.2] });
  const want = [849.2521, 442.2346, 270.6154, 423.5681];
  both.straight.distribution.cables.forEach((c, i) => close(c.tension_effector, want[i], 1e-6));
  assert.equal(both.catenary.model, 'catenary');
  assert.equal(both.catenary.profiles.length, 4);
  assertNoNaN(both.straight.stability, 'straight.stability');
  assertNoNaN(both.catenary.distribution.cables, 'catenary.cables');
  const top = calc.midlineTop();
  assert.ok(top.straight > 10 && top.straight < 23, `z_M ${top.straight}`);
  calc.free();
});

test('pose errors are Errors with a field, and the calculator keeps working', () => {
  const calc = new Calculator(defaultRobot());
  const under = thrown(() => calc.pose({ position: [0, 0, 10] }, 'catenary'));
  assert.equal(under.field, 'pose.position');
  assert.match(under.message, /directly under pulley 1/);
  const model = thrown(() => calc.pose({ position: [50, 45, 10] }, 'elastic'));
  assert.equal(model.field, 'model');
  const nan = thrown(() => calc.pose({ position: [NaN, 45, 10] }, 'straight'));
  assert.equal(nan.field, 'pose.position.x');
  const report = calc.pose({ position: [50, 45, 10] }, 'straight');
  assert.ok(report.stability.omega_s > 0);
  calc.free();
});

test('an infeasible pose reports zero stability, not NaN', () => {
  const calc = new Calculator(defaultRobot());
  const report = calc.pose({ position: [50, 45, 22.99] }, 'catenary');
  assert.equal(report.distribution, null);
  assert.ok(report.infeasibility.binding.length > 0);
  assert.equal(report.stability.omega_d, 0);
  assert.equal(report.stability.flags.stable, false);
  assert.equal(report.profiles, null);
  calc.free();
});

test('paper study: Float64Array series, summary tables', () => {
  const calc = new Calculator(defaultRobot());
  const study = calc.paperStudy({ samples: 101 });
  for (const key of ['times', 'x', 'y', 'z', 'speed', 'omega_d11', 'omega_d12', 'omega_d21', 'omega_d22', 'epsilon', 'straight_T1', 'catenary_T4']) {
    assert.ok(study[key] instanceof Float64Array, key);
    assert.equal(study[key].length, 101, key);
    assertNoNaN(study[key], key);
  }
  assert.equal(study.times[100], 10);
  assert.equal(study.summary.sensitivity.length, 2);
  assert.deepEqual(study.summary.sensitivity[0].factors, ['x', 'y', 'z', 'T1', 'T2', 'T3', 'T4', 'v']);
  // The GRA of the exported series reproduces the core's table.
  const r = graSequences(study.omega_d22, [study.x, study.y, study.z, study.catenary_T1, study.catenary_T2, study.catenary_T3, study.catenary_T4, study.speed], { zeta: 0.5 });
  Array.from(r.degrees).forEach((d, i) => close(d, study.summary.sensitivity[0].degrees[i], 1e-12));
  assert.deepEqual(Array.from(r.ranks), study.summary.sensitivity[0].ranks);
  const bad = thrown(() => calc.paperStudy({ samples: 1 }));
  assert.match(bad.message, /samples/);
  const typo = thrown(() => calc.paperStudy({ sample: 10 }));
  assert.equal(typo.field, 'study.sample');
  assert.match(typo.message, /unknown field `sample`/);
  calc.free();
});

test('trajectory: warm-started series equal single poses', () => {
  const calc = new Calculator(defaultRobot());
  const poses = Array.from({ length: 11 }, (_, k) => ({ position: [30 + 2 * k, 40, 12 - 0.5 * k], velocity: [2, 0, -0.5] }));
  const r = calc.trajectory(poses, 'catenary');
  assert.ok(r.T1 instanceof Float64Array && r.T1.length === 11);
  assert.ok(Array.from(r.feasible).every((f) => f === 1));
  const single = calc.pose(poses[6], 'catenary');
  close(r.T2[6], single.distribution.cables[1].tension_effector, 1e-9);
  close(r.omega_d[6], single.stability.omega_d, 1e-9);
  assert.equal(thrown(() => calc.trajectory([{ position: [1, 2, 3], speed: 2 }], 'catenary')).field, 'poses[0].speed');
  thrown(() => calc.trajectory([], 'straight'));
  calc.free();
});

test('GRA in both modes, errors as Errors', () => {
  const r = graSequences(new Float64Array([1, 2, 3, 2.5]), [[1, 2.1, 2.9, 2.4], new Float64Array([3, 1, 2, 4])], {});
  assert.ok(r.degrees instanceof Float64Array);
  assert.ok(r.ranks instanceof Uint32Array);
  assert.deepEqual(Array.from(r.ranks), [1, 2]);
  thrown(() => graSequences([1, 2, 3], [[1, 1, 1]], {}));
  thrown(() => graSequences([1, 2, 3], [[1, 2, 3]], { zeta: 2 }));
});

test('single cable: worked numbers, inverse, errors', () => {
  const w = 0.188 * 9.8;
  const c = solveCable(100, 13, w, { horizontal_force: 800 }, 11);
  close(c.tension_effector, 800.080682);
  close(c.tension_pulley, 824.031882);
  close(c.length, 101.060757);
  close(c.sag, 2.906094);
  assert.equal(c.profile.length, 11);
  const inverse = solveCable(100, 13, w, { length: c.length }, 11);
  close(inverse.horizontal_force, 800, 1e-9);
  const short = thrown(() => solveCable(100, 13, w, { length: 50 }, 11));
  assert.equal(short.field, 'length');
  const span = thrown(() => solveCable(0, 13, w, { horizontal_force: 800 }, 11));
  assert.equal(span.field, 'span');
});

test('workspace grid: nx by ny cells over the frame, bad sizes refused', () => {
  const calc = new Calculator(defaultRobot());
  const grid = calc.workspaceGrid(10, 21, 19);
  assert.equal(grid.nx, 21);
  assert.equal(grid.ny, 19);
  // The side at fault is named, with the limits the page states up front.
  const { grid: [lo, hi] } = api.inputLimits();
  assert.deepEqual([lo, hi], [2, 1000]);
  for (const [nx, ny, field] of [[1, 5, 'grid.nx'], [5, 0, 'grid.ny'], [1001, 5, 'grid.nx'], [2, 1000, null]]) {
    if (field === null) { assert.equal(calc.workspaceGrid(10, nx, ny).ny, 1000); continue; }
    const e = thrown(() => calc.workspaceGrid(10, nx, ny));
    assert.equal(e.field, field);
    assert.equal(e.message, `${field}: must be between 2 and 1000, got ${field === 'grid.nx' ? nx : ny}`);
  }
  assert.deepEqual(api.inputLimits().samples, [2, 100000]);
  assert.equal(api.inputLimits().poses, 100000);
  calc.free();
});

test('random and extreme inputs give results or Errors, never a trap or NaN', () => {
  // A fixed-seed generator, so a failure is reproducible.
  let seed = 20221212;
  const random = () => ((seed = (seed * 1103515245 + 12345) % 2147483648) / 2147483648);
  const extremes = [0, -0, 1e-300, -1e-300, 1e300, -1e300, 1e-9, 23, 23.000000001, 50, 45, NaN, Infinity, -Infinity];
  const pick = () => (random() < 0.3 ? extremes[Math.floor(random() * extremes.length)] : (random() - 0.3) * 150);
  const vector = () => [pick(), pick(), pick()];
  const calc = new Calculator(defaultRobot());
  let results = 0;
  let errors = 0;
  for (let k = 0; k < 400; k++) {
    const pose = { position: [random() * 100, random() * 90, random() * 30 - 5], velocity: vector(), acceleration: vector(), external_force: vector() };
    if (k % 3 === 0) pose.position = vector();
    for (const model of ['straight', 'catenary']) {
      try {
        const report = calc.pose(pose, model);
        assertNoNaN(report.stability, `pose ${k} ${model} stability`);
        if (report.distribution) assertNoNaN(report.distribution.cables, `pose ${k} ${model} cables`);
        results++;
      } catch (e) {
        assert.ok(!(e instanceof WebAssembly.RuntimeError), `trap for ${JSON.stringify(pose)} ${model}: ${e}`);
        assert.ok(e instanceof Error && e.message.length > 0, `pose ${k}: ${e}`);
        errors++;
      }
    }
  }
  assert.ok(results > 100 && errors > 50, `${results} results, ${errors} errors`);
  for (let k = 0; k < 150; k++) {
    const spec = defaultRobot();
    const keys = ['cable_density', 'end_effector_mass', 'tension_min', 'tension_max', 'sag_ratio_max', 'gravity', 'speed_max', 'midline_top'];
    spec[keys[k % keys.length]] = pick();
    if (k % 5 === 0) spec.pulleys[k % 4] = vector();
    try {
      const c = new Calculator(spec);
      c.poseBoth({ position: [40 + random() * 20, 35 + random() * 20, random() * 20] });
      c.free();
    } catch (e) {
      assert.ok(!(e instanceof WebAssembly.RuntimeError), `trap for robot ${JSON.stringify(spec)}: ${e}`);
      assert.ok(e instanceof Error && e.message.length > 0);
    }
  }
  for (let k = 0; k < 200; k++) {
    try {
      solveCable(pick(), pick(), pick(), random() < 0.5 ? { horizontal_force: pick() } : { length: pick() }, 5);
    } catch (e) {
      assert.ok(!(e instanceof WebAssembly.RuntimeError), `trap in solveCable: ${e}`);
    }
  }
  calc.free();
});

test('trajectory: the pose record of every case, zeros and reasons as in the batch', () => {
  const calc = new Calculator(defaultRobot());
  const columns = recordColumns();
  const poses = [
    { position: [28.5, 20, 10], velocity: [0, 2 * Math.PI, 0], acceleration: [-0.4 * Math.PI * Math.PI, 0, -0.2] },
    { position: [50, 45, 22.2], acceleration: [0, 0, -9] },
    { position: [28.5, 20, 10], velocity: [0, 12, 0] },
    { position: [50, 45, 30] },
    { position: [0, 0, 10] },
  ];
  const r = calc.trajectory(poses, 'catenary');
  assert.deepEqual(Object.keys(r).filter((k) => !['reason', 'defined', 'binding'].includes(k)), columns.map((c) => c.name));
  // The binding-constraint code of each pose, from the same solve: 0 where the index is defined, 6 under a pulley.
  assert.deepEqual(Array.from(r.binding, (code) => code === 0), Array.from(r.stable, (s) => s === 1));
  assert.equal(r.binding[4], 6);
  // Which quantities exist: the tensions where P is feasible, the index where it is stable.
  assert.deepEqual(Object.keys(r.defined), columns.map((c) => c.name));
  assert.deepEqual(Array.from(r.defined.T1), [1, 1, 1, 0, 0]);
  assert.deepEqual(Array.from(r.defined.omega_d), [1, 0, 1, 0, 0]);
  assert.deepEqual(Array.from(r.defined.feasible), [1, 1, 1, 1, 1]);
  assert.deepEqual(Array.from(r.defined.f_v), [1, 1, 1, 1, 0]);
  assert.deepEqual(Array.from(r.feasible), [1, 1, 1, 0, 0]);
  assert.deepEqual(Array.from(r.stable), [1, 0, 1, 0, 0]);
  assert.deepEqual(Array.from(r.speed_exceeded), [0, 0, 1, 0, 0]);
  assert.ok(r.T1[1] > 1000 && r.omega_d[1] === 0, 'unstable keeps its tensions, not its index');
  assert.equal(r.reason[0], '');
  assert.match(r.reason[1], /midline point Q/);
  assert.match(r.reason[2], /v_max/);
  assert.match(r.reason[4], /directly under pulley 1/);
  assert.ok(columns.every((c) => Array.from(r[c.name]).every(Number.isFinite)));
  const single = calc.pose(poses[1], 'catenary');
  const at = (name) => columns.findIndex((c) => c.name === name);
  assert.equal(single.record.length, columns.length);
  assert.equal(single.record[at('stable')], 0);
  close(single.record[at('T1')], r.T1[1], 1e-9);
  calc.free();
});

test('trajectory: the same pose record as `cablestab batch`, column by column', () => {
  const cli = process.env.CABLESTAB_CLI ?? path.join(root, 'target/debug/cablestab');
  const poses = [
    [28.5, 20, 10, 0, 2 * Math.PI, 0, -0.4 * Math.PI * Math.PI, 0, -0.2, 0, 0, 0],
    [50, 45, 22.2, 0, 0, 0, 0, 0, -9, 0, 0, 0],
    [28.5, 20, 10, 0, 12, 0, -3.9, 0, -0.2, 0, 0, 0],
    [60, 50, 5, 1, 2, 0, 0.5, 0, 0, 100, -50, 200],
    [30, 40, 10, 0, 0, 0, 0, 0, 0, 0, 0, 1e6],
    [0, 0, 10, 0, 0, 0, 0, 0, 0, 0, 0, 0],
  ];
  const dir = fs.mkdtempSync(path.join(os.tmpdir(), 'cablestab-doors-'));
  const input = path.join(dir, 'poses.csv');
  const output = path.join(dir, 'results.csv');
  const header = 't,x,y,z,vx,vy,vz,ax,ay,az,fex,fey,fez';
  fs.writeFileSync(input, [header, ...poses.map((p) => [0, ...p].join(','))].join('\n') + '\n');
  execFileSync(cli, ['batch', '--input', input, '--output', output]);
  const lines = fs.readFileSync(output, 'utf8').trim().split('\n');
  const names = lines[0].split(',');
  const rows = lines.slice(1).map((line) => line.split(',').slice(0, names.length - 1).map(Number));
  fs.rmSync(dir, { recursive: true });
  const calc = new Calculator(defaultRobot());
  const toPose = (p) => ({ position: p.slice(0, 3), velocity: p.slice(3, 6), acceleration: p.slice(6, 9), external_force: p.slice(9, 12) });
  const r = calc.trajectory(poses.map(toPose), 'catenary');
  const columns = recordColumns().map((c) => c.name).filter((name) => name !== 'iterations');
  rows.forEach((row, k) => {
    for (const name of columns) {
      const want = row[names.indexOf(name)];
      assert.ok(Math.abs(r[name][k] - want) <= 1e-9 * Math.abs(want) + 1e-12, `pose ${k}, ${name}: wasm ${r[name][k]}, CLI ${want}`);
    }
  });
  calc.free();
});

test('page functions: spiral pose and path, paper tables, checked single cable', () => {
  const { spiralPose, spiralPath, paperTables } = api;
  const pose = spiralPose({}, 2.5);
  close(pose.position[0], 10 * Math.cos(0.2 * Math.PI * 2.5) + 18.5, 1e-12);
  assert.equal(thrown(() => spiralPose({}, Infinity)).field, 'spiral.t');
  assert.equal(thrown(() => spiralPose({}, 1e200)).field, 'spiral.t');
  const path = spiralPath({ duration: 10 }, 11);
  assert.equal(path.length, 11);
  assert.deepEqual(path[10], spiralPose({}, 10).position);
  const tables = paperTables();
  assert.deepEqual(tables.table4.map((r) => r.factor), ['x', 'y', 'z', 'T1', 'T2', 'T3', 'T4', 'v']);
  assert.equal(tables.zeta, 0.5);
  assert.equal(thrown(() => solveCable(100, 13, 1.8424, { horizontal_force: 0.2 }, 11)).field, 'horizontal_force');
  assert.equal(thrown(() => solveCable(1e308, 13, 1.8424, { horizontal_force: 800 }, 11)).field, 'span');
  assert.equal(thrown(() => solveCable(100, 1e308, 1.8424, { horizontal_force: 800 }, 11)).field, 'rise');
  assertNoNaN(solveCable(100, 13, 1.8424, { horizontal_force: 800 }, 11));
});

test('map rows: Omega_d at a speed, largest tension, binding codes; trajectory CSV', () => {
  const { MapCalculator, parseTrajectoryCsv, Calculator: Calc } = api;
  const calc = new Calc(defaultRobot());
  const grid = calc.workspaceGrid(10, 21, 9);
  const map = new MapCalculator(defaultRobot(), 'catenary');
  const row = map.row(grid, 4, [5, 0, 0], false);
  // The map's cells are the static poses of the pose door.
  row.x.forEach((x, i) => {
    if (i % 5) return;
    const single = calc.poseBoth({ position: [x, row.y, 10] }).catenary;
    close(row.omega_s[i], single.stability.omega_s, 1e-9);
  });
  assert.ok(row.omega_d.every((v, i) => v <= row.omega_s[i]));
  assert.ok(row.tension_max.some((v) => v > 0));
  assert.ok(row.binding.every((code, i) => (code === 0) === (row.stable[i] === 1)));
  assert.ok(row.speed_limit.every((v) => v === 0), 'no speed limit unless asked');
  // A speed along a direction is the velocity it makes.
  const along = map.row(grid, 4, [5, 1, 0, 0], false);
  assert.deepEqual(Array.from(along.omega_d), Array.from(row.omega_d));
  assert.equal(thrown(() => map.row(grid, 4, [0, 0, 0], true)).field, 'motion');
  assert.equal(thrown(() => map.row(grid, 4, [1, 2], false)).field, 'motion');
  assert.equal(thrown(() => map.row(grid, 4, [-1, 1, 0, 0], false)).field, 'speed');
  const csvText = 't,x,y,z,vx,vy,vz,ax,ay,az\n0,30,40,12,0,0,0,0,0,0\n0.1,31,40,12,3,4,0,0,0,0\n';
  const parsed = parseTrajectoryCsv('p.csv', csvText);
  assert.deepEqual(Array.from(parsed.speed), [0, 5]);
  assert.equal(parsed.poses.length, 2);
  assert.deepEqual(Array.from(calc.trajectory(parsed.poses, 'catenary').binding), [0, 0]);
  assert.match(thrown(() => parseTrajectoryCsv('p.csv', 't,x\n1,2\n')).message, /missing column "y"/);
  // A spreadsheet's semicolons and decimal commas read as the comma file.
  const excel = parseTrajectoryCsv('p.csv', csvText.replace(/,/g, ';').replace('0.1', '0,1'));
  assert.deepEqual(Array.from(excel.t), Array.from(parsed.t));
  assert.deepEqual(excel.poses, parsed.poses);
  map.free();
  calc.free();
});

test('the map at a velocity: the page counts and cells are the CLI map of the same grid', () => {
  const { MapCalculator, Calculator: Calc } = api;
  const cli = process.env.CABLESTAB_CLI ?? path.join(root, 'target/debug/cablestab');
  const calc = new Calc(defaultRobot());
  const grid = calc.workspaceGrid(10, 21, 9);
  const map = new MapCalculator(defaultRobot(), 'catenary');
  for (const [args, motion] of [
    [['--vx', '3', '--vy', '4', '--vz', '0'], [3, 4, 0]],
    [['--speed', '6', '--direction', '0,1,0'], [6, 0, 1, 0]],
  ]) {
    for (const quantity of ['omega_d', 'margin', 'speed_limit']) {
      const common = ['map', '--z', '10', '--nx', '21', '--ny', '9', '--quantity', quantity, ...args];
      const want = JSON.parse(execFileSync(cli, [...common, '--json'], { encoding: 'utf8' })).cells;
      const summary = execFileSync(cli, common, { encoding: 'utf8' });
      const counts = { feasible: 0, stable: 0, within_margin: 0 };
      for (let j = 0; j < grid.ny; j++) {
        const row = map.row(grid, j, motion, quantity === 'speed_limit');
        for (let i = 0; i < grid.nx; i++) {
          const cell = want[j * grid.nx + i];
          const where = `${quantity} ${args.join(' ')} cell (${i}, ${j})`;
          for (const flag of ['feasible', 'stable', 'within_margin']) {
            assert.equal(row[flag][i] === 1, cell[flag], `${where}: ${flag}`);
            counts[flag] += row[flag][i];
          }
          for (const name of ['omega_s', 'omega_d', 'margin', 'speed_limit']) {
            assert.ok(Math.abs(row[name][i] - cell[name]) <= 1e-9 * Math.abs(cell[name]) + 1e-12, `${where}: ${name} wasm ${row[name][i]}, CLI ${cell[name]}`);
          }
        }
      }
      const [, feasible, stable, within] = summary.match(/: (\d+) feasible .*, (\d+) stable, (\d+) within the margin/);
      assert.deepEqual([counts.feasible, counts.stable, counts.within_margin], [feasible, stable, within].map(Number), summary);
      assert.ok(counts.stable > 0 && counts.within_margin < counts.stable + 1);
    }
  }
  map.free();
  calc.free();
});

test('real cables: winch lengths and f_min in every pose, elastic robots, forward statics gives the pose back', () => {
  const position = [30, 40, 15];
  for (const ea of [null, 1e6]) {
    const calc = new Calculator({ ...defaultRobot(), cable_stiffness: ea });
    const both = calc.poseBoth({ position });
    for (const model of ['straight', 'catenary']) {
      const real = both[model].real_cables;
      assert.equal(real.unstrained_lengths.length, 4);
      real.stretches.forEach((s, i) => assert.equal(s > 0, ea !== null, `${model} EA ${ea} stretch ${i + 1}: ${s}`));
      // Straight inextensible cables are rigid: no frequency (SPEC 12.4).
      assert.equal(real.lowest_frequency === null, model === 'straight' && ea === null, `${model} EA ${ea}`);
      const solution = calc.forward({ lengths: real.unstrained_lengths, external_force: [0, 0, 0], guess: null }, model);
      solution.position.forEach((p, k) => assert.ok(Math.abs(p - position[k]) < 1e-8, `${model} EA ${ea}: P[${k}] = ${p}`));
      assert.equal(solution.profiles.length, 4);
      assertNoNaN(solution);
      // The record has the same numbers, in its columns.
      const columns = recordColumns().map((c) => c.name);
      const record = both[model].record;
      close(record[columns.indexOf('L0_3')], real.unstrained_lengths[2], 1e-15);
      // A frequency that does not exist is null in the record, not 0.
      assert.equal(record[columns.indexOf('f_min')], real.lowest_frequency);
    }
    const r = calc.trajectory([{ position }, { position: [50, 45, 30] }], 'catenary');
    assert.ok(r.L0_1[0] > 0 && r.f_min[0] > 0);
    assert.deepEqual([r.L0_1[1], r.stretch1[1], r.f_min[1]], [0, 0, 0], 'infeasible: zeros');
    calc.free();
  }
  const calc = new Calculator(defaultRobot());
  assert.equal(thrown(() => calc.forward({ lengths: [50, -1, 80, 60], external_force: [0, 0, 0], guess: null }, 'catenary')).field, 'forward.lengths[1]');
  assert.equal(thrown(() => calc.forward({ lengths: [50, 80, 80], external_force: [0, 0, 0], guess: null }, 'catenary')).field, 'forward');
  assert.ok(thrown(() => calc.forward({ lengths: [1, 1, 1, 1], external_force: [0, 0, 0], guess: null }, 'catenary')).message.length > 0);
  assert.equal(thrown(() => new Calculator({ ...defaultRobot(), cable_stiffness: -5 })).field, 'robot.cable_stiffness');
  calc.free();
});

/** `cablestab plan ... --output DIR --json`: the summary and the files it writes. */
function cliPlan(args) {
  const cli = process.env.CABLESTAB_CLI ?? path.join(root, 'target/debug/cablestab');
  const dir = fs.mkdtempSync(path.join(os.tmpdir(), 'cablestab-plan-'));
  const summary = JSON.parse(execFileSync(cli, ['plan', ...args, '--output', dir, '--json'], { encoding: 'utf8' }));
  const read = (name) => fs.readFileSync(path.join(dir, name), 'utf8');
  const files = { plan: read('plan.csv'), profile: read('profile.csv'), winches: read('winches.csv') };
  fs.rmSync(dir, { recursive: true });
  return { summary, files };
}

/** The rows of a CSV text as numbers (text cells kept as text). */
const table = (text) => text.trim().split('\n').map((l) => l.split(',').map((c) => (Number.isNaN(Number(c)) ? c : Number(c))));

/** Two CSV texts with the same header, rows and text cells, and numbers within `rel`. */
function sameTable(got, want, rel, what) {
  const [a, b] = [table(got), table(want)];
  assert.deepEqual(a[0], b[0], `${what}: header`);
  assert.equal(a.length, b.length, `${what}: rows`);
  for (let r = 1; r < a.length; r++) {
    for (let c = 0; c < a[r].length; c++) {
      const [x, y] = [a[r][c], b[r][c]];
      if (typeof y === 'string') assert.equal(x, y, `${what}: row ${r}, column ${b[0][c]}`);
      else assert.ok(Math.abs(x - y) <= rel * Math.abs(y) + 1e-12, `${what}: row ${r}, column ${b[0][c]}: page ${x}, CLI ${y}`);
    }
  }
}

test('planPath: the same plan as `cablestab plan`, waypoints and spiral, duration, profile and files', () => {
  const { planPath } = api;
  const dir = fs.mkdtempSync(path.join(os.tmpdir(), 'cablestab-path-'));
  const waypoints = 'x,y,z\n30,30,10\n50,45,12\n70,40,10\n';
  const file = path.join(dir, 'path.csv');
  fs.writeFileSync(file, waypoints);
  const cases = [
    [['--path', file, '--a-max', '2', '--points', '60'], { path_csv: waypoints, a_max: 2, points: 60 }],
    [['--path', file, '--curve', 'polyline', '--a-max', '1.5', '--v-max', '3', '--points', '50'], { path_csv: waypoints, curve: 'polyline', a_max: 1.5, v_max: 3, points: 50 }],
    [['--spiral', '--a-max', '5', '--points', '80'], { path_csv: null, a_max: 5, points: 80 }],
  ];
  for (const [args, input] of cases) {
    const cli = cliPlan(args);
    const page = planPath(defaultRobot(), input);
    assertNoNaN(page.grid);
    close(page.duration, cli.summary.duration, 1e-9);
    assert.equal(page.points, cli.summary.points);
    const binding = ({ phase, limit }) => [phase.replace('_', ' '), limit.kind === 'cable' ? limit.constraint.kind : limit.kind, limit.kind === 'cable' && limit.constraint.cable !== undefined ? limit.constraint.cable + 1 : 0];
    assert.deepEqual(page.segments.map((s) => [s.phase, s.kind, s.cable]), cli.summary.segments.map((s) => binding(s.binding)));
    assert.deepEqual(page.segments.map((s) => s.points), cli.summary.segments.map((s) => s.points));
    sameTable(page.profile_csv, cli.files.profile, 1e-9, `${args.join(' ')}: profile`);
    sameTable(page.plan_csv, cli.files.plan, 1e-9, `${args.join(' ')}: plan.csv`);
    sameTable(page.winches_csv, cli.files.winches, 1e-9, `${args.join(' ')}: winches.csv`);
    assert.equal(page.grid.speed[0], 0);
    // The limit curve is found to the boundary searches' relative tolerance (1e-4).
    page.grid.speed.forEach((v, k) => assert.ok(v <= page.grid.speed_limit[k] * (1 + 1e-4) && v <= page.limits.v_max * (1 + 1e-12), `grid point ${k}: ${v} m/s, limit ${page.grid.speed_limit[k]}`));
    assert.equal(page.poses.length, page.points);
  }
  fs.rmSync(dir, { recursive: true });
});

test('planPath: bad input names its field, and the CLI refuses it for the same reason', () => {
  const { planPath } = api;
  const line = 'x,y,z\n30,30,10\n70,60,10\n';
  const bad = [
    [{ path_csv: 'x,y,z\n30,30,10\n', a_max: 1 }, 'path', /at least 2 waypoints/],
    [{ path_csv: 'x,y,z\n30,30,10\n30,30,10\n', a_max: 1 }, 'path[2]', /repeats waypoint 1/],
    [{ path_csv: 'x,y,z\n30,30,10\nNaN,30,10\n', a_max: 1 }, 'path', /^path: line 3, column x: "NaN" is not a number$/],
    [{ path_csv: 'x,y,z\n30,30,10\n40,Infinity,10\n', a_max: 1 }, 'path[2].y', /finite/],
    [{ path_csv: 'x,y,z\n30,30,10\n300,30,10\n', a_max: 1 }, 'path[2]', /outside the workspace/],
    [{ path_csv: 'x,y,z\n30,30,10\n50,45,40\n', a_max: 1 }, 'path[2]', /not below the lowest pulley/],
    [{ path_csv: line, a_max: 0 }, 'plan.a_max', /must be positive/],
    [{ path_csv: line, a_max: -2 }, 'plan.a_max', /must be positive/],
    [{ path_csv: line }, 'plan.a_max', /required/],
    [{ path_csv: line, a_max: 1, omega_min: 1 }, 'plan.omega_min', /\[0, 1\)/],
    [{ path_csv: line, a_max: 1, omega_min: -0.1 }, 'plan.omega_min', /\[0, 1\)/],
    [{ path_csv: line, a_max: 1, v_max: 1e300 }, 'plan.v_max', /speed_max/],
    [{ path_csv: line, a_max: 1, curve: 'bezier' }, 'plan.curve', /polyline or spline/],
    [{ path_csv: 'x,y\n1,2\n', a_max: 1 }, 'path', /missing column "z"/],
    [{ path_csv: line, a_max: 1, speed: 3 }, 'plan.speed', /unknown field/],
  ];
  for (const [input, field, message] of bad) {
    const e = thrown(() => planPath(defaultRobot(), { points: 20, ...input }));
    assert.equal(e.field, field, `${JSON.stringify(input)}: ${e.message}`);
    assert.match(e.message, message);
  }
  // Door against door: the CLI's message for the same path ends with the same reason.
  const dir = fs.mkdtempSync(path.join(os.tmpdir(), 'cablestab-badpath-'));
  const file = path.join(dir, 'path.csv');
  fs.writeFileSync(file, 'x,y,z\n30,30,10\n300,30,10\n');
  const cli = process.env.CABLESTAB_CLI ?? path.join(root, 'target/debug/cablestab');
  let stderr = '';
  try { execFileSync(cli, ['plan', '--path', file, '--a-max', '1'], { encoding: 'utf8', stdio: 'pipe' }); } catch (e) { stderr = e.stderr; }
  fs.rmSync(dir, { recursive: true });
  const page = thrown(() => planPath(defaultRobot(), { path_csv: 'x,y,z\n30,30,10\n300,30,10\n', a_max: 1 }));
  assert.ok(stderr.includes(page.message), `CLI: ${stderr} page: ${page.message}`);
});

test('planPath: loosening a_max or v_max never makes the plan slower; a larger omega_min never faster', () => {
  const { planPath } = api;
  const path_csv = 'x,y,z\n30,30,10\n50,45,12\n70,40,10\n';
  const duration = (extra) => planPath(defaultRobot(), { path_csv, points: 40, a_max: 1, ...extra }).duration;
  const base = duration({});
  assert.ok(duration({ a_max: 2 }) <= base);
  assert.ok(duration({ v_max: 2 }) >= base);
  // A larger margin: never faster, until the path fails at rest (named).
  let last = 0;
  for (const omega_min of [0, 0.05, 0.08, 0.09, 0.095, 0.1]) {
    let d;
    try { d = duration({ omega_min }); } catch (e) { assert.equal(e.field, 'path'); assert.match(e.message, /fails at rest .*Omega_d >= omega_min/); last = Infinity; continue; }
    assert.ok(d >= last, `omega_min ${omega_min}: ${d} s after ${last} s`);
    last = d;
  }
  assert.equal(last, Infinity, 'omega_min 0.1 fails at the first point');
});
