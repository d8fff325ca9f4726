// mawpf plan viewer (docs/viewer.md). Plain JS, no dependencies: the page is
// one self-contained file written by `mawpf view`.
//
// Rendering: the map is drawn once into an offscreen canvas (one pixel block
// per cell). On every view change (zoom, pan, resize, toggles) a screen-sized
// "static layer" is composed from it, with grid lines and goal markers. Each
// animation frame then blits the static layer and draws, per agent, its swept
// cells and its body: the per-frame work is O(agents), whatever the map size.
(function () {
  'use strict';

  const data = JSON.parse(document.getElementById('mawpf-data').textContent);
  const $ = (id) => document.getElementById(id);

  // ------------------------------------------------------------------ plan
  const W = data.width, H = data.height, N = data.n, STEPS = data.steps, LAST = STEPS - 1;
  const TROT = data.trot, VMAX = data.vmax, NH = 4 * TROT, VS = VMAX + 2, K = (NH + 1) * VS;

  // Packed state p = (cell * (NH + 1) + h) * VS + v; h = NH and v = VMAX + 1
  // mean "out of the model" (read from the file, flagged by the validator);
  // p = -1 is an off-map state. Decoded once into flat typed arrays indexed
  // [t * N + i].
  const X = new Int16Array(STEPS * N), Y = new Int16Array(STEPS * N);
  const HEAD = new Uint8Array(STEPS * N), SPEED = new Uint8Array(STEPS * N);
  const ONMAP = new Uint8Array(STEPS * N);
  function unpack(p) {
    if (p < 0) return null;
    const cell = Math.floor(p / K), rest = p % K;
    return { x: cell % W, y: Math.floor(cell / W), h: Math.floor(rest / VS), v: rest % VS };
  }
  for (let k = 0; k < STEPS * N; ++k) {
    const s = unpack(data.states[k]);
    if (!s) continue;
    X[k] = s.x; Y[k] = s.y; HEAD[k] = s.h; SPEED[k] = s.v; ONMAP[k] = 1;
  }
  const goals = data.goals.map(unpack), starts = data.starts.map(unpack);
  data.states = null;  // the typed arrays hold it now

  // Lifelong results (SPEC 8): each agent's task over time, from the first
  // task and the finishes the validator recomputed (mawpf view --tasks).
  const LL = data.lifelong && data.lifelong.has_tasks ? data.lifelong : null;
  const taskLog = [];  // per agent: [{t, cell}] in time order; cell null = idle
  const finishedBy = new Int32Array(STEPS);  // tasks finished at or before t
  if (LL) {
    for (let i = 0; i < N; ++i) taskLog.push([{ t: 0, cell: LL.first[i] }]);
    for (const [t, i, cell] of LL.finishes) {
      taskLog[i].push({ t, cell });
      if (t < STEPS) finishedBy[t] += 1;
    }
    for (let t = 1; t < STEPS; ++t) finishedBy[t] += finishedBy[t - 1];
  }
  // Index into taskLog[i] of the task agent i holds at t.
  function taskIndex(t, i) {
    const log = taskLog[i];
    let k = 0;
    while (k + 1 < log.length && log[k + 1].t <= t) ++k;
    return k;
  }
  function taskAt(t, i) {
    const cell = taskLog[i][taskIndex(t, i)].cell;
    return cell ? { x: cell[0], y: cell[1], h: NH, v: 0 } : null;
  }

  const degrees = (h) => (h >= NH ? 0 : (h * 90) / TROT);
  function fmtDeg(h) {
    if (h >= NH) return '?';
    const d = (h * 90) / TROT;
    return Number.isInteger(d) ? String(d) : String(+d.toFixed(4));
  }
  const fmtSpeed = (v) => (v > VMAX ? '?' : String(v));
  const fmtState = (s) => (s ? `(${s.x},${s.y},${fmtDeg(s.h)},${fmtSpeed(s.v)})` : 'off-map');
  function stateAt(t, i) {
    const k = t * N + i;
    return ONMAP[k] ? { x: X[k], y: Y[k], h: HEAD[k], v: SPEED[k] } : null;
  }

  // ---------------------------------------------------------------- colours
  // Golden-angle hues with three lightness levels: neighbouring ids differ
  // strongly, and 1000 agents still get distinguishable colours.
  function hslToRgb(h, s, l) {
    const a = s * Math.min(l, 1 - l);
    const f = (n) => {
      const k = (n + h / 30) % 12;
      return Math.round(255 * (l - a * Math.max(-1, Math.min(k - 3, 9 - k, 1))));
    };
    return [f(0), f(8), f(4)];
  }
  const RGB = [], FILL = [], TINT = [];
  for (let i = 0; i < N; ++i) {
    const rgb = hslToRgb((i * 137.508) % 360, 0.72, [0.5, 0.4, 0.6][i % 3]);
    RGB.push(rgb);
    FILL.push(`rgb(${rgb[0]},${rgb[1]},${rgb[2]})`);
    TINT.push(`rgba(${rgb[0]},${rgb[1]},${rgb[2]},0.30)`);
  }
  const COLORS = {
    page: '#dfe3ea', free: '#f6f7f9', blocked: '#3a4150', grid: 'rgba(58,65,80,0.13)',
    outline: '#1f2430', mark: '#1f2430', nose: '#ffffff', bad: '#e0281c',
  };

  // ---------------------------------------------------------------- canvas
  const canvas = $('view'), ctx = canvas.getContext('2d', { alpha: false });
  const stage = $('stage');
  const layer = document.createElement('canvas'), layerCtx = layer.getContext('2d', { alpha: false });
  // The map, one block of MAP_PX pixels per cell, capped so that a 340x164
  // warehouse stays a few megabytes.
  const MAP_PX = Math.max(1, Math.min(16, Math.floor(4096 / Math.max(W, H, 1))));
  const mapCanvas = document.createElement('canvas');
  let dpr = 1, cssW = 1, cssH = 1;
  const view = { scale: 10, ox: 0, oy: 0 };  // CSS px per cell; CSS px of cell (0,0)'s corner

  function drawMap() {
    mapCanvas.width = Math.max(1, W * MAP_PX);
    mapCanvas.height = Math.max(1, H * MAP_PX);
    const m = mapCanvas.getContext('2d');
    m.fillStyle = COLORS.blocked;
    m.fillRect(0, 0, mapCanvas.width, mapCanvas.height);
    m.fillStyle = COLORS.free;
    for (let y = 0; y < H; ++y) {
      const row = data.map[y];
      for (let x = 0; x < W;) {  // one rectangle per run of free cells
        if (row[x] !== '.') { ++x; continue; }
        let end = x;
        while (end < W && row[end] === '.') ++end;
        m.fillRect(x * MAP_PX, y * MAP_PX, (end - x) * MAP_PX, MAP_PX);
        x = end;
      }
    }
  }

  // ------------------------------------------------------------ playback
  const state = {
    tau: 0, playing: false, speed: 2, loop: false, last: null, selected: -1, hover: -1,
    showGoals: true, showSwept: true, layerDirty: true, dirty: true,
  };
  const violation = data.violation;

  // ------------------------------------------------------- static layer
  function composeLayer() {
    const c = layerCtx, s = view.scale;
    c.setTransform(1, 0, 0, 1, 0, 0);
    c.fillStyle = COLORS.page;
    c.fillRect(0, 0, layer.width, layer.height);
    c.setTransform(dpr, 0, 0, dpr, 0, 0);
    c.imageSmoothingEnabled = s < MAP_PX;  // crisp cells when zoomed in
    c.drawImage(mapCanvas, view.ox, view.oy, W * s, H * s);
    if (s >= 9) drawGridLines(c);
    if (state.showGoals && !LL) {
      for (let i = 0; i < N; ++i) drawGoal(c, i, false);
    }
    state.layerDirty = false;
  }

  // Grid lines over the visible part of the map only.
  function drawGridLines(c) {
    const s = view.scale;
    const x0 = Math.max(0, Math.floor(-view.ox / s)), x1 = Math.min(W, Math.ceil((cssW - view.ox) / s));
    const y0 = Math.max(0, Math.floor(-view.oy / s)), y1 = Math.min(H, Math.ceil((cssH - view.oy) / s));
    c.beginPath();
    for (let x = x0; x <= x1; ++x) {
      const px = Math.round(view.ox + x * s) + 0.5;
      c.moveTo(px, view.oy + y0 * s); c.lineTo(px, view.oy + y1 * s);
    }
    for (let y = y0; y <= y1; ++y) {
      const py = Math.round(view.oy + y * s) + 0.5;
      c.moveTo(view.ox + x0 * s, py); c.lineTo(view.ox + x1 * s, py);
    }
    c.strokeStyle = COLORS.grid;
    c.lineWidth = 1;
    c.stroke();
  }

  // Goal: a ring in the agent's colour with a tick towards the goal heading.
  // The cell's centre stays uncovered (the browser test relies on it).
  // Lifelong tasks (any heading) have h = NH: a ring without a tick.
  function drawGoal(c, i, emphasis, g = goals[i]) {
    const s = view.scale;
    if (!g || (s < 3 && !emphasis)) return;
    const cx = view.ox + (g.x + 0.5) * s, cy = view.oy + (g.y + 0.5) * s;
    if (cx < -s || cy < -s || cx > cssW + s || cy > cssH + s) return;
    const a = (degrees(g.h) * Math.PI) / 180, r = 0.3 * s;
    c.strokeStyle = FILL[i];
    c.lineWidth = Math.max(1, (emphasis ? 0.14 : 0.09) * s);
    c.beginPath();
    c.arc(cx, cy, r, 0, 2 * Math.PI);
    if (g.h < NH) {
      c.moveTo(cx + Math.cos(a) * 0.12 * s, cy - Math.sin(a) * 0.12 * s);
      c.lineTo(cx + Math.cos(a) * r, cy - Math.sin(a) * r);
    }
    c.stroke();
  }

  // ------------------------------------------------------------- frame
  // Interpolated pose of every agent at time tau, in cell units (centres).
  const PX = new Float32Array(N), PY = new Float32Array(N), PA = new Float32Array(N);
  function computePoses(tau) {
    const t0 = Math.min(Math.floor(tau), LAST), t1 = Math.min(t0 + 1, LAST), f = tau - t0;
    for (let i = 0; i < N; ++i) {
      let a = t0 * N + i, b = t1 * N + i;
      if (!ONMAP[a] && !ONMAP[b]) { PX[i] = NaN; continue; }
      if (!ONMAP[a]) a = b;
      if (!ONMAP[b]) b = a;
      PX[i] = X[a] + (X[b] - X[a]) * f + 0.5;  // a move of v cells is one straight slide
      PY[i] = Y[a] + (Y[b] - Y[a]) * f + 0.5;
      const da = degrees(HEAD[a]), db = degrees(HEAD[b]);
      const diff = ((db - da + 540) % 360) - 180;  // the short way round
      PA[i] = ((da + diff * f) * Math.PI) / 180;
    }
    return t0;
  }

  // Cells agent i sweeps in step t -> t+1: the straight segment between its
  // two cells (both ends); for an illegal jump, just the two cells.
  function drawSwept(c, t) {
    if (t >= LAST) return;
    const s = view.scale;
    for (let i = 0; i < N; ++i) {
      const a = t * N + i, b = a + N;
      if (!ONMAP[a] || !ONMAP[b] || (X[a] === X[b] && Y[a] === Y[b])) continue;
      c.fillStyle = TINT[i];
      if (X[a] === X[b] || Y[a] === Y[b]) {
        const x = Math.min(X[a], X[b]), y = Math.min(Y[a], Y[b]);
        const w = Math.abs(X[a] - X[b]) + 1, h = Math.abs(Y[a] - Y[b]) + 1;
        c.fillRect(view.ox + x * s, view.oy + y * s, w * s, h * s);
      } else {
        c.fillRect(view.ox + X[a] * s, view.oy + Y[a] * s, s, s);
        c.fillRect(view.ox + X[b] * s, view.oy + Y[b] * s, s, s);
      }
    }
  }

  // AGV body in local cell units, heading along +u: a chamfered box. Nose
  // (white triangle) and wheels (dark) are gathered into one path each for
  // all agents; bodies need one fill per agent (each has its own colour).
  const BODY = [[-0.4, -0.32], [0.26, -0.32], [0.42, -0.14], [0.42, 0.14], [0.26, 0.32], [-0.4, 0.32]];
  const NOSE = [[0.37, 0], [0.15, -0.17], [0.15, 0.17]];
  const WHEELS = [[[-0.14, -0.41], [0.14, -0.41], [0.14, -0.32], [-0.14, -0.32]],
    [[-0.14, 0.32], [0.14, 0.32], [0.14, 0.41], [-0.14, 0.41]]];

  function polygon(c, pts, cx, cy, cos, sin, s) {
    for (let k = 0; k < pts.length; ++k) {
      const u = pts[k][0], v = pts[k][1];
      const x = cx + (u * cos + v * sin) * s, y = cy + (-u * sin + v * cos) * s;
      if (k === 0) c.moveTo(x, y); else c.lineTo(x, y);
    }
    c.closePath();
  }

  function drawAgents(c, t) {
    const s = view.scale, detailed = s >= 6;
    const nose = new Path2D(), wheels = new Path2D(), marks = new Path2D(), outline = new Path2D();
    for (let i = 0; i < N; ++i) {
      if (Number.isNaN(PX[i])) continue;
      const cx = view.ox + PX[i] * s, cy = view.oy + PY[i] * s;
      if (cx < -2 * s || cy < -2 * s || cx > cssW + 2 * s || cy > cssH + 2 * s) continue;  // off screen
      c.fillStyle = FILL[i];
      if (!detailed) {  // far away: a plain square is all one can see
        const r = s < 2.5 ? 0.5 * s : 0.42 * s;
        c.fillRect(cx - r, cy - r, 2 * r, 2 * r);
        continue;
      }
      const cos = Math.cos(PA[i]), sin = Math.sin(PA[i]);
      c.beginPath();
      polygon(c, BODY, cx, cy, cos, sin, s);
      c.fill();
      polygon(outline, BODY, cx, cy, cos, sin, s);
      polygon(nose, NOSE, cx, cy, cos, sin, s);
      polygon(wheels, WHEELS[0], cx, cy, cos, sin, s);
      polygon(wheels, WHEELS[1], cx, cy, cos, sin, s);
      // Speed: one chevron per cell of the current step's move, ahead of the nose.
      const k = t * N + i, v = ONMAP[k] && SPEED[k] <= VMAX ? SPEED[k] : 0;
      for (let j = 0; j < v; ++j) {
        const u = 0.5 + 0.3 * j;
        marks.moveTo(cx + (u * cos - 0.15 * sin) * s, cy + (-u * sin - 0.15 * cos) * s);
        marks.lineTo(cx + (u + 0.12) * cos * s, cy - (u + 0.12) * sin * s);
        marks.lineTo(cx + (u * cos + 0.15 * sin) * s, cy + (-u * sin + 0.15 * cos) * s);
      }
    }
    if (!detailed) return;
    c.fillStyle = COLORS.mark; c.fill(wheels);
    c.strokeStyle = COLORS.outline; c.lineWidth = Math.max(1, 0.04 * s); c.stroke(outline);
    c.fillStyle = COLORS.nose; c.fill(nose);
    c.strokeStyle = COLORS.mark; c.lineWidth = Math.max(1.2, 0.07 * s); c.lineJoin = 'round';
    c.stroke(marks);
  }

  // The selected agent: its remaining path, a line to its goal, a ring.
  function drawSelection(c, t) {
    const i = state.selected;
    if (i < 0 || Number.isNaN(PX[i])) return;
    const s = view.scale, cx = view.ox + PX[i] * s, cy = view.oy + PY[i] * s;
    c.save();
    c.strokeStyle = FILL[i]; c.lineWidth = Math.max(1.5, 0.1 * s); c.globalAlpha = 0.85;
    c.beginPath();
    c.moveTo(cx, cy);
    for (let u = t + 1; u <= LAST; ++u) {
      const k = u * N + i;
      if (ONMAP[k]) c.lineTo(view.ox + (X[k] + 0.5) * s, view.oy + (Y[k] + 0.5) * s);
    }
    c.stroke();
    c.restore();
    drawGoal(c, i, true, LL ? taskAt(t, i) : goals[i]);
    ring(c, cx, cy, 0.62 * s, COLORS.outline, Math.max(2, 0.08 * s));
  }

  function ring(c, cx, cy, r, color, width) {
    c.strokeStyle = color; c.lineWidth = width;
    c.beginPath(); c.arc(cx, cy, r, 0, 2 * Math.PI); c.stroke();
  }

  // The violation near its step: its cell outlined, its agents ringed in red.
  function drawViolation(c, tau) {
    if (!violation || violation.step < 0 || Math.abs(tau - violation.step) > 1.0001) return;
    const s = view.scale;
    if (violation.cell) {
      c.strokeStyle = COLORS.bad; c.lineWidth = Math.max(2, 0.12 * s);
      c.strokeRect(view.ox + violation.cell[0] * s, view.oy + violation.cell[1] * s, s, s);
    }
    for (const i of violation.agents) {
      if (i < 0 || i >= N || Number.isNaN(PX[i])) continue;
      ring(c, view.ox + PX[i] * s, view.oy + PY[i] * s, violationRing(), COLORS.bad, Math.max(2, 0.12 * s));
    }
  }

  const violationRing = () => Math.max(6, 0.7 * view.scale);

  const stats = { flush: false, frames: 0, renderMs: 0, maxRenderMs: 0, intervals: 0, intervalMs: 0, maxIntervalMs: 0 };
  let shownStep = -1;

  function render() {
    const start = performance.now();
    if (state.layerDirty) composeLayer();
    ctx.setTransform(1, 0, 0, 1, 0, 0);
    ctx.drawImage(layer, 0, 0);
    ctx.setTransform(dpr, 0, 0, dpr, 0, 0);
    const t = computePoses(state.tau);
    if (LL && state.showGoals) {
      for (let i = 0; i < N; ++i) drawGoal(ctx, i, false, taskAt(t, i));
    }
    if (state.showSwept) drawSwept(ctx, t);
    drawAgents(ctx, t);
    drawSelection(ctx, t);
    if (state.hover >= 0 && state.hover !== state.selected && !Number.isNaN(PX[state.hover])) {
      const s = view.scale;
      ring(ctx, view.ox + PX[state.hover] * s, view.oy + PY[state.hover] * s, Math.max(5, 0.58 * s), COLORS.outline, 1.5);
    }
    drawViolation(ctx, state.tau);
    if (t !== shownStep) updateTimeDisplay(t);
    state.dirty = false;
    // Measuring only: reading a pixel makes the browser rasterize the frame
    // now, so that the time below includes the drawing, not just its recording.
    if (stats.flush) ctx.getImageData(0, 0, 1, 1);
    const ms = performance.now() - start;
    stats.frames += 1; stats.renderMs += ms; stats.maxRenderMs = Math.max(stats.maxRenderMs, ms);
  }

  // -------------------------------------------------------------- DOM
  const ICON_PLAY = '<svg viewBox="0 0 16 16" width="14" height="14" aria-hidden="true"><path d="M3 2v12l11-6z"/></svg>';
  const ICON_PAUSE = '<svg viewBox="0 0 16 16" width="14" height="14" aria-hidden="true"><path d="M3 2h4v12H3zM9 2h4v12H9z"/></svg>';
  const timeline = $('timeline'), timeLabel = $('time-label'), playButton = $('play');

  function updateTimeDisplay(t) {
    shownStep = t;
    timeLabel.textContent = `t = ${t} / ${LAST}` + (LL ? ` \u00b7 finished ${finishedBy[t]}` : '');
    timeLabel.dataset.step = String(t);
    if (LL) timeLabel.dataset.finished = String(finishedBy[t]);
    if (state.selected >= 0) showInfo(state.selected, t);
  }

  function costSoFar(i, t) {
    const c = data.costs[i];
    return c < 0 || t < c ? t : c;
  }

  function showInfo(i, t) {
    const info = $('info');
    const final = !data.has_plan ? 'no plan' : data.costs[i] < 0 ? 'never settles at its goal' : `final ${data.costs[i]}`;
    const rows = [
      ['state', `${fmtState(stateAt(t, i))} at t=${t}`],
      ['next', t < LAST ? fmtState(stateAt(t + 1, i)) : '(plan ends)'],
      ['start', fmtState(starts[i])],
    ];
    if (LL) {
      const task = taskAt(t, i), done = taskIndex(t, i);
      rows.push(['task', task ? `(${task.x},${task.y})` : 'none (idle)'], ['finished', `${done} by t=${t}`]);
    } else {
      rows.push(['goal', fmtState(goals[i])], ['cost so far', `${costSoFar(i, t)} (${final})`]);
    }
    info.innerHTML = '';
    const h = document.createElement('h3');
    const sw = document.createElement('span');
    sw.className = 'swatch'; sw.style.background = FILL[i];
    h.append(sw, `agent ${i}`);
    const table = document.createElement('table');
    for (const [k, v] of rows) {
      const tr = table.insertRow();
      tr.insertCell().textContent = k;
      tr.insertCell().textContent = v;
    }
    info.append(h, table);
    info.hidden = false;
  }

  function setupHeader() {
    $('title').textContent = data.title || 'mawpf plan';
    document.title = `${data.title || 'plan'} - mawpf viewer`;
    const parts = [`${N} agents`, `${W}x${H} map`, `solver ${data.solver}`];
    if (data.lifelong) {
      parts.push(`lifelong: ${data.lifelong.tasks_finished} tasks finished in ${LAST} steps ` +
        `(throughput ${data.lifelong.throughput})`);
    } else if (data.has_plan) {
      parts.push(`SoC ${data.soc} (LB ${data.soc_lb})`, `makespan ${data.makespan}`);
    }
    parts.push(`Vmax ${VMAX}, Trot ${TROT}, follower ${data.follower}`);
    $('summary').textContent = parts.join(' \u00b7 ');
    const verdict = $('verdict');
    verdict.textContent = violation ? `invalid: ${violation.rule}` : data.has_plan ? 'valid plan' : 'no plan';
    verdict.className = violation ? 'invalid' : 'valid';
    if (!data.has_plan) {
      const notice = $('notice');
      notice.textContent = `Not solved (solved=${data.solved ? 1 : 0}${data.status ? ', status=' + data.status : ''}): ` +
        'the result has no plan. Shown: the start configuration and the goals.';
      notice.hidden = false;
    }
    if (violation) {
      $('violation-text').textContent = violation.message;
      $('violation').hidden = false;
      $('violation').dataset.step = String(violation.step);
      if (violation.step >= 0) {
        const mark = document.createElement('div');
        mark.className = 'mark';
        mark.style.left = `calc(${LAST > 0 ? (100 * Math.min(violation.step, LAST)) / LAST : 0}% - 1px)`;
        $('timeline-marks').append(mark);
      }
    }
    timeline.max = String(LAST);
  }

  // ---------------------------------------------------------- control
  function seek(t) {
    state.tau = Math.max(0, Math.min(LAST, t));
    timeline.value = String(state.tau);
    state.dirty = true;
    render();
  }
  function setPlaying(on) {
    state.playing = on && LAST > 0;
    if (state.playing && state.tau >= LAST) state.tau = 0;
    state.last = null;
    playButton.innerHTML = state.playing ? ICON_PAUSE : ICON_PLAY;
  }
  function stepBy(d) {
    setPlaying(false);
    seek(d > 0 ? Math.floor(state.tau + 1e-9) + 1 : Math.ceil(state.tau - 1e-9) - 1);
  }

  function fit() {
    const s = Math.max(0.05, Math.min(cssW / Math.max(W, 1), cssH / Math.max(H, 1)) * 0.96);
    view.scale = s;
    view.ox = (cssW - W * s) / 2;
    view.oy = (cssH - H * s) / 2;
    invalidate();
  }
  function invalidate() { state.layerDirty = true; state.dirty = true; }

  function resize() {
    const r = stage.getBoundingClientRect();
    const oldW = cssW, oldH = cssH;
    dpr = window.devicePixelRatio || 1;
    cssW = Math.max(1, r.width); cssH = Math.max(1, r.height);
    for (const c of [canvas, layer]) {
      c.width = Math.round(cssW * dpr); c.height = Math.round(cssH * dpr);
    }
    view.ox += (cssW - oldW) / 2; view.oy += (cssH - oldH) / 2;  // keep the centre
    invalidate();
    render();
  }

  function zoomAt(mx, my, factor) {
    const s = Math.max(0.05, Math.min(200, view.scale * factor));
    const f = s / view.scale;
    view.ox = mx - (mx - view.ox) * f;
    view.oy = my - (my - view.oy) * f;
    view.scale = s;
    invalidate();
  }

  // Agent under a point (CSS px), or -1: the nearest centre within 0.55 cells.
  function agentAt(mx, my) {
    const u = (mx - view.ox) / view.scale, v = (my - view.oy) / view.scale;
    let best = -1, bestD = 0.55 * 0.55;
    for (let i = 0; i < N; ++i) {
      const dx = PX[i] - u, dy = PY[i] - v, d = dx * dx + dy * dy;
      if (d < bestD) { bestD = d; best = i; }
    }
    return best;
  }

  function showTooltip(i, mx, my) {
    const tip = $('tooltip');
    if (i < 0) { tip.hidden = true; return; }
    const t = shownStep;
    if (LL) {
      const task = taskAt(t, i);
      tip.textContent = `agent ${i} \u00b7 ${fmtState(stateAt(t, i))} \u00b7 task ` +
        (task ? `(${task.x},${task.y})` : 'none') + ` \u00b7 finished ${taskIndex(t, i)}`;
    } else {
      tip.textContent = `agent ${i} \u00b7 ${fmtState(stateAt(t, i))} \u00b7 goal ${fmtState(goals[i])}` +
        ` \u00b7 cost so far ${costSoFar(i, t)}`;
    }
    tip.style.left = `${mx + 14}px`; tip.style.top = `${my + 12}px`;
    tip.hidden = false;
  }

  function setupPointer() {
    let drag = null;
    canvas.addEventListener('wheel', (e) => {
      e.preventDefault();
      zoomAt(e.offsetX, e.offsetY, Math.exp(-e.deltaY * (e.deltaMode === 1 ? 0.05 : 0.0015)));
    }, { passive: false });
    canvas.addEventListener('pointerdown', (e) => {
      drag = { x: e.clientX, y: e.clientY, ox: view.ox, oy: view.oy, moved: false };
      canvas.setPointerCapture(e.pointerId);
    });
    canvas.addEventListener('pointermove', (e) => {
      if (drag) {
        const dx = e.clientX - drag.x, dy = e.clientY - drag.y;
        if (Math.abs(dx) + Math.abs(dy) > 3) drag.moved = true;
        if (drag.moved) {
          canvas.classList.add('dragging');
          view.ox = drag.ox + dx; view.oy = drag.oy + dy;
          invalidate();
          return;
        }
      }
      const i = agentAt(e.offsetX, e.offsetY);
      if (i !== state.hover) state.dirty = true;
      state.hover = i;
      showTooltip(i, e.offsetX, e.offsetY);
    });
    canvas.addEventListener('pointerup', (e) => {
      if (drag && !drag.moved) select(agentAt(e.offsetX, e.offsetY));
      drag = null;
      canvas.classList.remove('dragging');
    });
    canvas.addEventListener('pointerleave', () => { $('tooltip').hidden = true; state.hover = -1; state.dirty = true; });
  }

  function select(i) {
    state.selected = i === state.selected ? -1 : i;
    if (state.selected < 0) $('info').hidden = true; else showInfo(state.selected, Math.max(0, shownStep));
    state.dirty = true;
  }

  function setupControls() {
    playButton.addEventListener('click', () => setPlaying(!state.playing));
    $('step-back').addEventListener('click', () => stepBy(-1));
    $('step-forward').addEventListener('click', () => stepBy(+1));
    $('fit').addEventListener('click', fit);
    $('help-toggle').addEventListener('click', () => { $('help').hidden = !$('help').hidden; });
    const speed = $('speed');
    // Default: the whole plan in about 15 s, between 1 and 8 steps per second.
    const want = Math.max(1, Math.min(8, LAST / 15));
    let best = speed.options[0];
    for (const o of speed.options) if (Math.abs(Math.log(o.value / want)) < Math.abs(Math.log(best.value / want))) best = o;
    speed.value = best.value; state.speed = Number(best.value);
    speed.addEventListener('change', () => { state.speed = Number(speed.value); });
    timeline.addEventListener('input', () => { setPlaying(false); seek(Number(timeline.value)); });
    $('show-goals').addEventListener('change', (e) => { state.showGoals = e.target.checked; invalidate(); });
    $('show-swept').addEventListener('change', (e) => { state.showSwept = e.target.checked; state.dirty = true; });
    $('loop').addEventListener('change', (e) => { state.loop = e.target.checked; });
    $('violation-go').addEventListener('click', () => { setPlaying(false); seek(Math.max(0, violation.step)); });
    window.addEventListener('keydown', (e) => {
      if (e.target instanceof HTMLSelectElement) return;  // arrows change the speed there
      if (e.key === ' ') { e.preventDefault(); setPlaying(!state.playing); }
      else if (e.key === 'ArrowRight') { e.preventDefault(); stepBy(+1); }
      else if (e.key === 'ArrowLeft') { e.preventDefault(); stepBy(-1); }
      else if (e.key === 'Home') seek(0);
      else if (e.key === 'End') seek(LAST);
      else if (e.key === 'f') fit();
      else if (e.key === '?') $('help').hidden = !$('help').hidden;
    });
  }

  // One requestAnimationFrame loop; it only draws when something changed.
  function frame(ts) {
    if (state.playing) {
      if (state.last !== null) {
        const dt = Math.min(ts - state.last, 250);  // no leap after the tab was hidden
        stats.intervals += 1; stats.intervalMs += dt; stats.maxIntervalMs = Math.max(stats.maxIntervalMs, dt);
        state.tau += (dt / 1000) * state.speed;
        if (state.tau >= LAST) {
          if (state.loop) state.tau = 0; else { state.tau = LAST; setPlaying(false); }
        }
        timeline.value = String(state.tau);
      }
      state.last = ts;
      state.dirty = true;
    }
    if (state.dirty || state.layerDirty) render();
    requestAnimationFrame(frame);
  }

  // ------------------------------------------------------------- start
  drawMap();
  setupHeader();
  setupPointer();
  setupControls();
  setPlaying(false);
  new ResizeObserver(resize).observe(stage);
  resize();
  fit();
  seek(violation && violation.step >= 0 ? Math.min(violation.step, LAST) : 0);
  requestAnimationFrame(frame);

  // A small hook for tests and scripts (tests/viewer/viewer_test.mjs).
  window.mawpfViewer = {
    steps: STEPS, agents: N, violation,
    seek, play: () => setPlaying(true), pause: () => setPlaying(false), time: () => state.tau,
    fit, select: (i) => { state.selected = -1; select(i); render(); },
    // Centre of cell (x, y) in CSS pixels relative to the canvas.
    cellCenter: (x, y) => ({ x: view.ox + (x + 0.5) * view.scale, y: view.oy + (y + 0.5) * view.scale }),
    // The canvas pixel [r, g, b, a] under a point in CSS pixels.
    pixel: (x, y) => Array.from(ctx.getImageData(Math.floor(x * dpr), Math.floor(y * dpr), 1, 1).data),
    agentColor: (i) => RGB[i].slice(),
    ringRadius: () => violationRing(),  // radius of the red ring around a violation's agents
    goalRadius: () => 0.3 * view.scale,  // radius of a goal (or lifelong task) ring
    lifelong: !!LL,
    zoom: (factor) => { zoomAt(cssW / 2, cssH / 2, factor); render(); },
    centerOn: (x, y) => {
      view.ox = cssW / 2 - (x + 0.5) * view.scale; view.oy = cssH / 2 - (y + 0.5) * view.scale;
      invalidate(); render();
    },
    frameStats: () => ({
      frames: stats.frames, meanRenderMs: stats.renderMs / Math.max(1, stats.frames), maxRenderMs: stats.maxRenderMs,
      meanIntervalMs: stats.intervalMs / Math.max(1, stats.intervals), maxIntervalMs: stats.maxIntervalMs,
    }),
    resetStats: (flush = false) => { for (const k of Object.keys(stats)) stats[k] = 0; stats.flush = flush; },
  };
}());
