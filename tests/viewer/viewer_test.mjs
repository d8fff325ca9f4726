// Browser test of the plan viewer (`mawpf view`) in Debian's headless
// Chromium, driven by playwright-core. Usage (run.sh does it for CTest):
//   node viewer_test.mjs MAWPF_BINARY DIR_WITH_NODE_MODULES
// It solves a small instance with the real binary, opens the page, steps
// through the plan with the page's own controls and checks, by reading the
// canvas pixels, that every agent's colour is drawn exactly at the cell where
// the result file puts it (and not at cells where it is not). Then it opens a
// deliberately broken plan (a teleport) and a solved=0 result.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { spawnSync } from 'node:child_process';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { createRequire } from 'node:module';
import { pathToFileURL } from 'node:url';

const [binary, work] = process.argv.slice(2);
if (!binary || !work) throw new Error('usage: node viewer_test.mjs MAWPF_BINARY DIR_WITH_NODE_MODULES');
const require = createRequire(path.join(path.resolve(work), 'package.json'));
const { chromium } = require('playwright-core');

// How Chromium must start on this machine and in CI (no network, root).
const CHROMIUM_ARGS = ['--headless', '--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run',
  '--disable-background-networking', '--disable-component-update', '--disable-sync'];

const tmp = fs.mkdtempSync(path.join(os.tmpdir(), 'mawpf-viewer-test-'));
const file = (name) => path.join(tmp, name);

function mawpf(args, codes = [0]) {
  const r = spawnSync(binary, args, { encoding: 'utf8' });
  if (!codes.includes(r.status)) {
    throw new Error(`mawpf ${args.join(' ')} exited ${r.status}: ${r.stderr}${r.stdout}`);
  }
  return r;
}

// A small warehouse: shelves in rows 1, 3, 5; free aisles around them.
const ROWS = [
  '..............',
  '..@@..@@..@@..',
  '..............',
  '..@@..@@..@@..',
  '..............',
  '..@@..@@..@@..',
  '..............',
  '..............',
];
const MAP_TEXT = `type octile\nheight ${ROWS.length}\nwidth ${ROWS[0].length}\nmap\n${ROWS.join('\n')}\n`;

// The result file's plan, read independently of mawpf: plan[t][i] = {x, y, theta, v}.
function readPlan(text) {
  const lines = text.split('\n');
  const plan = [];
  const parse = (s) => [...s.matchAll(/\((-?\d+),(-?\d+),([0-9.]+),(-?\d+)\)/g)]
    .map((m) => ({ x: +m[1], y: +m[2], theta: +m[3], v: +m[4] }));
  const keys = {};
  let inPlan = false;
  for (const line of lines) {
    if (inPlan && /^\d+:/.test(line)) plan.push(parse(line.slice(line.indexOf(':') + 1)));
    else if (!inPlan && line.includes('=')) {
      keys[line.slice(0, line.indexOf('='))] = line.slice(line.indexOf('=') + 1);
      if (line.startsWith('solution=')) inPlan = true;
    }
  }
  return { keys, plan, starts: parse(keys.starts), goals: keys.goals ? parse(keys.goals) : [] };
}

// Solves the test instance; tries a few seeds so that a change in pp's
// tie-breaking cannot make the test depend on one lucky instance.
function solveInstance() {
  const map = file('test.map');
  fs.writeFileSync(map, MAP_TEXT);
  for (let seed = 1; seed <= 10; ++seed) {
    const scen = file(`test-${seed}.scen`), result = file(`test-${seed}.txt`);
    mawpf(['gen', '-m', map, '-N', '6', '--seed', String(seed), '-o', scen]);
    const r = mawpf(['solve', '-m', map, '-i', scen, '-N', '6', '--solver', 'pp', '-t', '10', '-o', result], [0, 1]);
    if (r.status === 0) return { map, result };
  }
  throw new Error('pp solved none of the test instances');
}

let context, page, map, resultFile, plan;
const pageErrors = [];
const requests = [];

async function open(result, name, extra = []) {
  const html = file(name);
  mawpf(['view', '-m', map, result, '-o', html, ...extra]);
  await page.goto(pathToFileURL(html).href);
  await page.waitForFunction(() => window.mawpfViewer !== undefined);
  await page.evaluate(() => window.mawpfViewer.pause());
}

// Pixels at the centres of the given cells, read from the canvas.
function pixelsAt(cells) {
  return page.evaluate((cs) => cs.map(([x, y]) => {
    const c = window.mawpfViewer.cellCenter(x, y);
    return window.mawpfViewer.pixel(c.x, c.y);
  }), cells);
}

const close = (a, b, tol) => Math.max(...[0, 1, 2].map((k) => Math.abs(a[k] - b[k]))) <= tol;
const timeLabelStep = async () => Number(await page.locator('#time-label').getAttribute('data-step'));

// Every agent's colour at its cell at step t, and not at the cells it
// visits at other times that are free at t.
async function checkStep(t, colors) {
  const q = plan.plan[t];
  const occupied = new Set(q.map((s) => `${s.x},${s.y}`));
  const here = await pixelsAt(q.map((s) => [s.x, s.y]));
  q.forEach((s, i) => assert.ok(close(here[i], colors[i], 3),
    `step ${t}: agent ${i} at (${s.x},${s.y}): pixel ${here[i]} is not its colour ${colors[i]}`));
  let absent = 0;
  for (let i = 0; i < q.length; ++i) {
    const elsewhere = [...new Set(plan.plan.map((c) => `${c[i].x},${c[i].y}`))].filter((k) => !occupied.has(k));
    const px = await pixelsAt(elsewhere.map((k) => k.split(',').map(Number)));
    px.forEach((p, j) => assert.ok(!close(p, colors[i], 40),
      `step ${t}: agent ${i}'s colour drawn at ${elsewhere[j]}, where it is not`));
    absent += px.length;
  }
  return absent;
}

before(async () => {
  ({ map, result: resultFile } = solveInstance());
  plan = readPlan(fs.readFileSync(resultFile, 'utf8'));
  context = await chromium.launchPersistentContext(fs.mkdtempSync(path.join(tmp, 'profile-')), {
    executablePath: '/usr/bin/chromium', headless: true, args: CHROMIUM_ARGS,
    viewport: { width: 1000, height: 700 }, deviceScaleFactor: 1,
  });
  page = context.pages()[0] || await context.newPage();
  page.on('pageerror', (e) => pageErrors.push(String(e)));
  page.on('request', (r) => requests.push(r.url()));
});

after(async () => {
  if (context) await context.close();
  fs.rmSync(tmp, { recursive: true, force: true });
});

test('agents are drawn at their planned cells at every step', async () => {
  await open(resultFile, 'plan.html');
  const n = plan.plan[0].length, last = plan.plan.length - 1;
  assert.equal(await page.evaluate(() => window.mawpfViewer.steps), last + 1);
  assert.equal(await page.locator('#violation').isHidden(), true, 'a valid plan shows no violation');
  const colors = await page.evaluate((k) => [...Array(k).keys()].map((i) => window.mawpfViewer.agentColor(i)), n);
  for (let i = 0; i < n; ++i) {
    for (let j = 0; j < i; ++j) assert.ok(!close(colors[i], colors[j], 40), `agents ${i} and ${j} look alike`);
  }
  // Through the page's own controls: the step-forward button, then back.
  const target = Math.min(5, last);
  for (let k = 0; k < target; ++k) await page.click('#step-forward');
  assert.equal(await timeLabelStep(), target);
  assert.equal(await page.evaluate(() => window.mawpfViewer.time()), target);
  await checkStep(target, colors);
  if (target > 0) {
    await page.click('#step-back');
    assert.equal(await timeLabelStep(), target - 1);
    await checkStep(target - 1, colors);
  }
  // The timeline: scrub to the middle.
  const middle = Math.floor(last / 2);
  await page.locator('#timeline').fill(String(middle));
  assert.equal(await timeLabelStep(), middle);
  await checkStep(middle, colors);
  // And every step through the test hook.
  let absent = 0;
  for (let t = 0; t <= last; ++t) {
    await page.evaluate((u) => window.mawpfViewer.seek(u), t);
    absent += await checkStep(t, colors);
  }
  assert.ok(absent > 0, 'the "not where it is not" check ran on some cells');
  assert.deepEqual(pageErrors, []);
});

test('the page loads nothing from the network', () => {
  const foreign = requests.filter((u) => !u.startsWith('file:') && !u.startsWith('data:') && !u.startsWith('about:'));
  assert.deepEqual(foreign, []);
});

test('a broken plan opens at its first violation', async () => {
  // Teleport agent 0 at step k to the far bottom corner: an illegal step k-1 -> k.
  const text = fs.readFileSync(resultFile, 'utf8');
  const last = plan.plan.length - 1, k = Math.max(1, Math.floor(last / 2));
  const s = plan.plan[k][0];
  const corner = s.x < 7 ? [13, 7] : [0, 7];
  const broken = text.split('\n').map((line) => {
    if (!line.startsWith(`${k}:`)) return line;
    return line.replace(/\([^)]*\)/, `(${corner[0]},${corner[1]},${s.theta},${s.v})`);
  }).join('\n');
  const brokenFile = file('broken.txt');
  fs.writeFileSync(brokenFile, broken);
  const verdict = mawpf(['validate', '-m', map, brokenFile], [1]).stdout.trim();
  assert.match(verdict, /^invalid: /);
  const message = verdict.slice('invalid: '.length);
  const step = Number(/^step (\d+)->/.exec(message)?.[1] ?? /^configuration (\d+)/.exec(message)?.[1]);
  assert.ok(Number.isInteger(step), `a step in: ${message}`);

  await open(brokenFile, 'broken.html');
  const box = page.locator('#violation');
  assert.equal(await box.isVisible(), true);
  assert.equal(await page.locator('#violation-text').textContent(), message);
  assert.equal(await box.getAttribute('data-step'), String(step));
  assert.equal(await timeLabelStep(), step, 'the page opens at the violation step');
  assert.match(await page.locator('#verdict').textContent(), /invalid/);
  // The agents involved are ringed in red at that step.
  const involved = await page.evaluate(() => window.mawpfViewer.violation.agents);
  assert.ok(involved.includes(0), `agent 0 in ${involved}`);
  const brokenPlan = readPlan(broken);
  for (const i of involved) {
    const c = brokenPlan.plan[step][i];
    const ring = await page.evaluate(([x, y]) => {
      const v = window.mawpfViewer, p = v.cellCenter(x, y), r = v.ringRadius();
      return [v.pixel(p.x + r, p.y), v.pixel(p.x - r, p.y)];
    }, [c.x, c.y]);
    for (const px of ring) assert.ok(close(px, [224, 40, 28], 30), `red ring around agent ${i}: ${px}`);
  }
  // Going elsewhere and back with the banner's button.
  await page.evaluate(() => window.mawpfViewer.seek(0));
  await page.click('#violation-go');
  assert.equal(await timeLabelStep(), step);
  assert.deepEqual(pageErrors, []);
});

test('an unsolved result shows starts, goals and a notice', async () => {
  const text = fs.readFileSync(resultFile, 'utf8');
  const unsolved = text.slice(0, text.indexOf('solution=') + 'solution='.length).replace(/^solved=1$/m, 'solved=0')
    .replace(/^status=.*$/m, 'status=timeout') + '\n';
  const unsolvedFile = file('unsolved.txt');
  fs.writeFileSync(unsolvedFile, unsolved);
  await open(unsolvedFile, 'unsolved.html');
  assert.equal(await page.locator('#notice').isVisible(), true);
  assert.match(await page.locator('#notice').textContent(), /no plan/);
  assert.equal(await page.evaluate(() => window.mawpfViewer.steps), 1);
  const colors = await page.evaluate((k) => [...Array(k).keys()].map((i) => window.mawpfViewer.agentColor(i)),
    plan.starts.length);
  const px = await pixelsAt(plan.starts.map((s) => [s.x, s.y]));
  px.forEach((p, i) => assert.ok(close(p, colors[i], 3), `agent ${i} at its start: ${p}`));
  assert.deepEqual(pageErrors, []);
});

// SPEC 8 replayed here on its own: task k to agent k at t = 0; at each t >= 1
// agents (index order) at rest on their task's cell finish and take the next.
function replayTasks(p, cells) {
  const n = p[0].length;
  let next = Math.min(n, cells.length);
  const task = [...Array(n).keys()].map((i) => (i < cells.length ? i : -1));
  const taskAt = [task.slice()], finished = [0];
  for (let t = 1; t < p.length; ++t) {
    let done = finished[t - 1];
    for (let i = 0; i < n; ++i) {
      const s = p[t][i], k = task[i];
      if (k < 0 || s.v !== 0 || s.x !== cells[k][0] || s.y !== cells[k][1]) continue;
      done += 1;
      task[i] = next < cells.length ? next++ : -1;
    }
    taskAt.push(task.slice());
    finished.push(done);
  }
  return { taskAt, finished };
}

test('a lifelong result shows each agent\'s task and the finished counter', async () => {
  const scen = file('ll.scen'), tasks = file('ll.tasks'), result = file('ll.txt');
  mawpf(['gen', '-m', map, '-N', '6', '--seed', '3', '-o', scen]);
  mawpf(['gen-tasks', '-m', map, '--count', '40', '--seed', '3', '-o', tasks]);
  mawpf(['lifelong', '-m', map, '-i', scen, '-N', '6', '--tasks', tasks, '--steps', '60', '-o', result]);
  mawpf(['validate', '-m', map, result, '-i', scen, '--tasks', tasks]);
  const ll = readPlan(fs.readFileSync(result, 'utf8'));
  const cells = fs.readFileSync(tasks, 'utf8').split('\n').slice(1).filter((l) => l.trim())
    .map((l) => l.trim().split(/\s+/).map(Number));
  const expected = replayTasks(ll.plan, cells);
  const last = ll.plan.length - 1;
  assert.equal(expected.finished[last], Number(ll.keys.tasks_finished));
  assert.ok(expected.finished[last] > 0, 'some task was finished in 60 steps');

  await open(result, 'll.html', ['--tasks', tasks]);
  assert.equal(await page.evaluate(() => window.mawpfViewer.lifelong), true);
  assert.match(await page.locator('#summary').textContent(), new RegExp(`${ll.keys.tasks_finished} tasks finished`));
  const colors = await page.evaluate(() => [...Array(6).keys()].map((i) => window.mawpfViewer.agentColor(i)));
  let rings = 0;
  for (let t = 0; t <= last; t += 5) {
    await page.evaluate((u) => window.mawpfViewer.seek(u), t);
    assert.equal(await timeLabelStep(), t);
    const label = page.locator('#time-label');
    assert.equal(Number(await label.getAttribute('data-finished')), expected.finished[t], `finished by t=${t}`);
    assert.match(await label.textContent(), new RegExp(`finished ${expected.finished[t]}$`));
    // Each agent's task ring, in its colour, where no agent stands and no
    // move of step t -> t+1 sweeps (the viewer tints those cells over the rings).
    const occupied = new Set(ll.plan[t].map((s) => `${s.x},${s.y}`));
    if (t < last) {
      ll.plan[t].forEach((a, j) => {
        const b = ll.plan[t + 1][j];
        for (let x = Math.min(a.x, b.x); x <= Math.max(a.x, b.x); ++x) {
          for (let y = Math.min(a.y, b.y); y <= Math.max(a.y, b.y); ++y) occupied.add(`${x},${y}`);
        }
      });
    }
    for (let i = 0; i < 6; ++i) {
      const k = expected.taskAt[t][i];
      if (k < 0 || occupied.has(cells[k].join(','))) continue;
      const held = expected.taskAt[t].filter((j) => j >= 0 && cells[j].join(',') === cells[k].join(','));
      if (held.length > 1) continue;  // two rings on one cell: the later one is on top
      const px = await page.evaluate(([x, y]) => {
        const v = window.mawpfViewer, p = v.cellCenter(x, y), r = v.goalRadius();
        return v.pixel(p.x + r, p.y);
      }, cells[k]);
      assert.ok(close(px, colors[i], 40), `t=${t}: agent ${i}'s task ring at ${cells[k]}: ${px} vs ${colors[i]}`);
      rings += 1;
    }
  }
  assert.ok(rings > 10, `task rings checked: ${rings}`);
  // Without --tasks the page still opens (steps checked, no task rings).
  await open(result, 'll-plain.html');
  assert.equal(await page.evaluate(() => window.mawpfViewer.lifelong), false);
  assert.equal(await page.locator('#violation').isHidden(), true);
  assert.deepEqual(pageErrors, []);
});
