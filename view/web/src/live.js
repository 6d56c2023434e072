// The live page (jb deploy --view PORT, jb demo --distributed --view PORT): the arm as its
// simulator's joint-state feed says it is, each device's state and the simulator's cycle-time
// histogram, streamed by jb as Server-Sent Events (/stream). The poses come computed, as in a
// replay: the page does no kinematics. When the run ends, the page keeps what it shows.
import * as THREE from 'three';
import { buildStage } from './stage.js';
import { style, el, fixed, jointTable } from './panel.js';

const liveStyle = `
body { grid-template-rows: auto 1fr 44px; }
#jb-devices td.state { font-weight: 600; text-align: left; }
.jb-starting { color: #868e96; } .jb-running { color: #2b8a3e; } .jb-held { color: #e67700; }
.jb-failed { color: #c92a2a; } .jb-stopped { color: #1971c2; }
#jb-histogram { width: 100%; height: 120px; display: block; margin-top: 4px; }
#jb-live-foot { grid-column: 1 / 3; grid-row: 3; background: #fff; padding: 12px; border-top: 1px solid #d8dde4; }
`;

/** The median of a histogram (the upper edge of the bin that holds it), null when empty. */
export function histogramMedian(counts, edges) {
  const total = counts.reduce((a, b) => a + b, 0);
  if (total === 0) return null;
  let seen = 0;
  for (let i = 0; i < counts.length; i++) {
    seen += counts[i];
    if (2 * seen >= total) return edges[i + 1];
  }
  return edges[edges.length - 1];
}

/** Microseconds as a reader wants them: 412 µs, 1.26 ms. */
const duration = (us) => (us == null ? '–' : us >= 1000 ? `${(us / 1000).toFixed(2)} ms` : `${us.toFixed(0)} µs`);

function drawHistogram(canvas, counts, edges) {
  const w = (canvas.width = canvas.clientWidth || 280);
  const h = (canvas.height = canvas.clientHeight || 120);
  const g = canvas.getContext('2d');
  g.fillStyle = '#f1f3f5';
  g.fillRect(0, 0, w, h);
  if (!counts) return;
  const top = Math.max(1, ...counts);
  const bar = w / counts.length;
  g.fillStyle = '#1971c2';
  counts.forEach((c, i) => {
    const bh = c > 0 ? Math.max(1, ((h - 14) * c) / top) : 0;
    g.fillRect(i * bar + 0.5, h - 14 - bh, Math.max(1, bar - 1), bh);
  });
  g.fillStyle = '#495057';
  g.font = '10px system-ui, sans-serif';
  for (const us of [10, 100, 1000, 10000, 100000]) {
    const i = Math.round(10 * Math.log10(us / 10));
    const label = us >= 1000 ? `${us / 1000} ms` : `${us} µs`;
    const width = g.measureText(label).width;
    g.fillText(label, Math.max(0, Math.min(w - width, i * bar - width / 2)), h - 2);
  }
}

export function startLive(run, loadStart) {
  document.head.append(el('style', {}, style + liveStyle));
  const m = run.meta;
  const canvas = el('canvas', { id: 'jb-canvas' });
  const head = el('div', { id: 'jb-head' });
  head.append(el('h1', {}, `${m.title}: ${m.dof} joints, live`));
  const link = el('div', { id: 'jb-link' }, 'connecting…');
  head.append(link);
  for (const n of m.notes) head.append(el('div', {}, `note: ${n}`));

  const panel = el('div', { id: 'jb-panel' });
  const { table, cells } = jointTable(m);
  const clock = el('div', {}, 'no joint state yet');
  const devices = el('table', { id: 'jb-devices' });
  const cycleLine = el('div', {}, 'cycle times: not recorded yet');
  const histogram = el('canvas', { id: 'jb-histogram' });
  panel.append(clock, table, el('h3', {}, 'devices'), devices, el('h3', {}, 'lockstep cycle times'), cycleLine, histogram);
  const foot = el('div', { id: 'jb-live-foot' }, `live from ${location.host}`);
  document.body.append(head, canvas, panel, foot);

  const stage = buildStage(run, canvas);
  const trailMax = 4096;
  const trailPoints = new Float32Array(trailMax * 3);
  const trailGeometry = new THREE.BufferGeometry();
  trailGeometry.setAttribute('position', new THREE.BufferAttribute(trailPoints, 3));
  trailGeometry.setDrawRange(0, 0);
  const trail = new THREE.Line(trailGeometry, new THREE.LineBasicMaterial({ color: 0x2b8a3e }));
  trail.frustumCulled = false;
  trail.name = 'jb-trail';
  stage.scene.add(trail);
  let trailCount = 0;

  const live = { states: 0, lastState: null, devices: [], ended: null, connected: false, opened: 0 };
  let dirty = true;
  stage.arm.show(0);

  function showState(s) {
    const named = { t: s.t };
    s.q.forEach((v, j) => { named[`q${j + 1}`] = v; });
    s.qd.forEach((v, j) => { named[`qd${j + 1}`] = v; });
    s.tau.forEach((v, j) => { named[`tau${j + 1}`] = v; });
    run.setFrame0(s.poses, named);
    stage.arm.show(0);
    const f = stage.flange();
    // The view left another deployment's feed for its own: the trail starts again.
    if (live.lastState && s.feed !== live.lastState.feed) trailCount = 0;
    if (trailCount === trailMax) {
      trailPoints.copyWithin(0, 3);
      trailCount -= 1;
    }
    trailPoints.set(f, trailCount * 3);
    trailCount += 1;
    trailGeometry.setDrawRange(0, trailCount);
    trailGeometry.attributes.position.needsUpdate = true;
    live.states += 1;
    live.lastState = s;
    dirty = true;
  }

  function showPanel() {
    const s = live.lastState;
    if (s) {
      for (let j = 0; j < m.dof; j++) {
        cells[j][0].textContent = fixed(s.q[j], 4);
        cells[j][1].textContent = fixed(s.qd[j], 3);
        cells[j][2].textContent = fixed(s.tau[j], 2);
      }
      clock.textContent = `t ${fixed(s.t, 3)} s since the first state · ${s.count} states taken`;
    }
  }

  function showDevices(status) {
    live.devices = status.devices;
    devices.replaceChildren();
    devices.appendChild(el('tr')).append(el('th', {}, 'device'), el('th', {}, 'state'), el('th', {}, 'cycles'));
    let timed = null;
    for (const d of status.devices) {
      const tr = devices.appendChild(el('tr'));
      tr.append(el('td', {}, d.name), el('td', { class: `state jb-${d.state}`, title: d.why || '' }, d.state + (d.why ? ` (${d.why})` : '')),
        el('td', {}, d.cycles == null ? '–' : String(d.cycles)));
      if (!timed && d.histogram) timed = d;
    }
    if (timed) {
      const median = histogramMedian(timed.histogram, m.histogram_edges_us);
      cycleLine.textContent = `${timed.name}: ${timed.cycles} cycles, last ${duration(timed.last_cycle_us)}` +
        (median == null ? '' : `, median under ${duration(median)}`);
      drawHistogram(histogram, timed.histogram, m.histogram_edges_us);
    } else {
      drawHistogram(histogram, null, m.histogram_edges_us);
    }
    if (status.note) foot.textContent = status.note;
  }

  const source = new EventSource('/stream');
  source.addEventListener('open', () => { live.connected = true; live.opened += 1; link.textContent = 'live'; });
  source.addEventListener('state', (e) => showState(JSON.parse(e.data)));
  source.addEventListener('status', (e) => showDevices(JSON.parse(e.data)));
  source.addEventListener('end', (e) => {
    live.ended = JSON.parse(e.data).outcome;
    link.textContent = live.ended;
    source.close();  // the page keeps what it shows
    live.connected = false;
    showPanel();
  });
  source.addEventListener('error', () => {
    if (live.ended) return;
    live.connected = false;
    link.textContent = 'the stream is gone (reconnecting…)';
  });

  function resize() {
    const w = canvas.clientWidth;
    const h = canvas.clientHeight;
    stage.renderer.setSize(w, h, false);
    stage.camera.aspect = w / Math.max(1, h);
    stage.camera.updateProjectionMatrix();
    dirty = true;
  }
  window.addEventListener('resize', resize);
  resize();
  // Drawn when something changed (a state, the camera moved): a live page left open draws
  // nothing while the arm stands still. The panel follows ten times a second.
  let panelAt = 0;
  function tick(now) {
    if (now - panelAt >= 100) { showPanel(); panelAt = now; }
    if (dirty) { stage.render(); dirty = false; }
    requestAnimationFrame(tick);
  }
  stage.renderer.domElement.addEventListener('pointermove', () => { dirty = true; });
  stage.renderer.domElement.addEventListener('wheel', () => { dirty = true; });
  requestAnimationFrame(tick);

  window.jbView = {
    meta: m,
    live: true,
    loadMs: performance.now() - loadStart,
    bodyCount: () => stage.arm.bodies.children.length,
    flange: () => stage.flange(),
    states: () => live.states,
    lastState: () => live.lastState,
    devices: () => live.devices,
    ended: () => live.ended,
    connected: () => live.connected,
    trailPoints: () => trailCount,
    note: () => foot.textContent,
    ready: true,
  };
}
