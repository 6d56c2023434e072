// The page around the scene: the run's header, the panel of q, rates and torques for the frame
// shown, and the player (play/pause, speed, the scrubber over a timeline of the damped spans
// and the fault and hold moments).

// Nothing lies over the scene: the header, the panel and the player sit beside it (with them
// over the canvas, hiding all three took a 64-joint replay under SwiftShader from 33 to 17 ms a
// frame; docs/performance.md, "The 3D view").
export const style = `
html, body { margin: 0; height: 100%; overflow: hidden; font: 13px/1.35 system-ui, sans-serif; color: #1d2430; background: #eef1f5; }
body { display: grid; grid-template-columns: 1fr 300px; grid-template-rows: auto 1fr 64px; height: 100vh; }
#jb-head { grid-column: 1 / 3; grid-row: 1; background: #fff; padding: 6px 12px; border-bottom: 1px solid #d8dde4; }
#jb-head h1 { font-size: 15px; margin: 0 0 2px; display: inline; }
#jb-head div { display: inline; margin-left: 12px; }
#jb-canvas { grid-column: 1; grid-row: 2; width: 100%; height: 100%; display: block; min-height: 0; min-width: 0; }
#jb-panel { grid-column: 2; grid-row: 2; background: #fff; padding: 8px 10px; overflow: auto; border-left: 1px solid #d8dde4; min-height: 0; }
#jb-panel table { border-collapse: collapse; font-variant-numeric: tabular-nums; }
#jb-panel td, #jb-panel th { padding: 1px 6px; text-align: right; }
#jb-player { grid-column: 1 / 3; grid-row: 3; background: #fff; display: grid; grid-template-columns: auto auto auto 1fr; gap: 10px; align-items: center; padding: 0 12px; border-top: 1px solid #d8dde4; }
#jb-track { position: relative; height: 40px; }
#jb-timeline { position: absolute; left: 0; right: 0; top: 24px; height: 12px; width: 100%; }
#jb-scrub { position: absolute; left: 0; right: 0; top: 2px; width: 100%; margin: 0; }
.jb-event-fault { color: #c92a2a; } .jb-event-hold { color: #1971c2; }
`;

export function el(tag, attrs = {}, text = '') {
  const e = document.createElement(tag);
  for (const [k, v] of Object.entries(attrs)) e.setAttribute(k, v);
  if (text) e.textContent = text;
  return e;
}

export const fixed = (v, digits) => (v === undefined || v === null || Number.isNaN(v) ? '–' : v.toFixed(digits));

/** The table of each joint's q, q̇ and τ: its cells per joint, to be filled. */
export function jointTable(m) {
  const table = el('table');
  table.appendChild(el('tr')).append(el('th', {}, 'joint'), el('th', {}, 'q'), el('th', {}, 'q̇'), el('th', {}, 'τ'));
  const cells = [];
  for (let j = 1; j <= m.dof; j++) {
    const tr = table.appendChild(el('tr'));
    tr.append(el('td', {}, m.bodies[j].joint ? m.bodies[j].joint.name : `q${j}`));
    const row = [el('td'), el('td'), el('td')];
    tr.append(...row);
    cells.push(row);
  }
  return { table, cells };
}

export function buildPage(run, times) {
  document.head.append(el('style', {}, style));
  const canvas = el('canvas', { id: 'jb-canvas' });
  const head = el('div', { id: 'jb-head' });
  const m = run.meta;
  head.append(el('h1', {}, `${m.robot}: ${m.dof} joints, ${m.trace_rows} cycles`));
  const s = m.summary;
  head.append(el('div', {}, `max path deviation ${s.max_path_deviation_mm == null ? 'not recorded' : s.max_path_deviation_mm.toFixed(3) + ' mm'}` +
    `, final error ${s.final_error_mm == null ? 'not recorded' : s.final_error_mm.toFixed(3) + ' mm'}`));
  head.append(el('div', {}, `shown: ${m.frames} frames (one every ${m.stride} cycles); path green to red by deviation, orange where damped`));
  for (const e of m.events) {
    head.append(el('div', { class: `jb-event-${e.kind}` },
      `${e.kind} ${e.t == null ? '(time not recorded)' : 'at ' + e.t.toFixed(3) + ' s'}: ${e.text}`));
  }
  for (const n of m.notes) head.append(el('div', {}, `note: ${n}`));

  const panel = el('div', { id: 'jb-panel' });
  const { table, cells } = jointTable(m);
  const status = el('div');
  panel.append(status, table);

  const player = el('div', { id: 'jb-player' });
  const play = el('button', { id: 'jb-play', type: 'button' }, 'play');
  const speed = el('select', { id: 'jb-speed' });
  for (const v of [0.1, 0.25, 0.5, 1, 2, 4]) {
    const o = el('option', { value: String(v) }, `${v}×`);
    if (v === 1) o.selected = true;
    speed.append(o);
  }
  const clock = el('span', { id: 'jb-time' });
  const track = el('div', { id: 'jb-track' });
  const scrub = el('input', { id: 'jb-scrub', type: 'range', min: '0', max: String(run.frames - 1), value: '0', step: '1' });
  const timeline = el('canvas', { id: 'jb-timeline' });
  track.append(scrub, timeline);
  player.append(play, speed, clock, track);
  document.body.append(head, canvas, panel, player);

  function drawTimeline() {
    const w = (timeline.width = timeline.clientWidth || 600);
    const h = (timeline.height = 12);
    const g = timeline.getContext('2d');
    g.fillStyle = '#e3e7ed';
    g.fillRect(0, 0, w, h);
    const t0 = times[0];
    const span = Math.max(1e-9, times[times.length - 1] - t0);
    g.fillStyle = '#f08c00';
    for (let k = 0; k < run.frames; k++) {
      if (run.value(k, 'damped') > 0.5) {
        const x0 = ((times[k] - t0) / span) * w;
        const x1 = ((times[Math.min(k + 1, run.frames - 1)] - t0) / span) * w;
        g.fillRect(x0, 0, Math.max(1, x1 - x0), h / 2);
      }
    }
    for (const e of m.events) {
      if (e.t == null) continue;
      g.fillStyle = e.kind === 'fault' ? '#c92a2a' : '#1971c2';
      g.fillRect(((e.t - t0) / span) * w - 1, 0, 3, h);
    }
  }
  drawTimeline();
  window.addEventListener('resize', drawTimeline);

  return {
    canvas,
    play,
    speed,
    scrub,
    /** The panel and the player for frame k. */
    show(k) {
      for (let j = 1; j <= m.dof; j++) {
        cells[j - 1][0].textContent = fixed(run.value(k, `q${j}`), 4);
        cells[j - 1][1].textContent = fixed(run.value(k, `qd${j}`), 3);
        cells[j - 1][2].textContent = fixed(run.value(k, `tau${j}`), 2);
      }
      const dev = run.value(k, 'deviation');
      status.textContent = `t ${fixed(times[k], 3)} s · deviation ${dev === undefined ? 'not recorded' : (dev * 1e3).toFixed(3) + ' mm'}` +
        (run.value(k, 'damped') > 0.5 ? ' · damped' : '');
      clock.textContent = `${fixed(times[k], 3)} / ${fixed(times[times.length - 1], 3)} s`;
      scrub.value = String(k);
    },
  };
}
