// The 3D view in a real browser: Debian's Chromium, headless, WebGL through SwiftShader, driven
// by puppeteer-core (view/web's lockfile). Checks a page jb wrote against the run's trace.csv,
// read here: it loads with no console error, draws one body per link of the model, and the drawn
// flange is where the simulator's flange was (trace.csv's x y z, not the page's own numbers) at
// the last frame and at one in the middle; playing at 1x goes at the trace's time; a screenshot.
// With --planar2 (tests/data/view/planar2, a run from planar_run.cjs): the URDF's visuals, each
// on its body, the forearm's sphere at the elbow (0.5 cos q1, 0.5 sin q1, 0.1).
//   node view_check.cjs VIEW_HTML TRACE_CSV SCREENSHOT_PNG [--planar2]
'use strict';
const fs = require('fs');
const path = require('path');
const { launch } = require('./chromium.cjs');

function fail(message) {
  console.error(`view_check: FAILED: ${message}`);
  process.exitCode = 1;
}

function readTrace(file) {
  const lines = fs.readFileSync(file, 'utf8').trim().split('\n');
  const columns = lines[0].split(',');
  const rows = lines.slice(1).map((l) => l.split(',').map(Number));
  return { columns, rows, col: (name) => columns.indexOf(name) };
}

async function main() {
  const [page_file, trace_file, shot, planar] = process.argv.slice(2);
  const trace = readTrace(trace_file);
  const joints = trace.columns.filter((c) => /^q\d+$/.test(c)).length;
  const browser = await launch();
  try {
    const page = await browser.newPage();
    const errors = [];
    page.on('console', (m) => { if (m.type() === 'error') errors.push(m.text()); });
    page.on('pageerror', (e) => errors.push(String(e)));
    page.on('console', (m) => { if (process.env.JB_VIEW_DEBUG) console.log('page: ' + m.text()); });
    const t0 = Date.now();
    await page.goto('file://' + path.resolve(page_file), { waitUntil: 'load' });
    await page.waitForFunction('window.jbView && window.jbView.ready', { timeout: 20000 }).catch((e) => {
      throw new Error(`the page did not get ready (${e.message}); its errors: ${errors.join(' | ') || 'none'}`);
    });
    console.log(`view_check: loaded in ${Date.now() - t0} ms`);
    const info = await page.evaluate(() => ({
      bodies: window.jbView.bodyCount(),
      frames: window.jbView.frames,
      stride: window.jbView.meta.stride,
      webgl: !!document.getElementById('jb-canvas').getContext('webgl2'),
    }));
    if (!info.webgl) fail('the page has no WebGL 2 context');
    // The scene fills the window but for the panel, the header and the player, drawn at its
    // size, and the arm is in it: the share of the
    // canvas's pixels that are not its background colour (0xeef1f5).
    const drawn = await page.evaluate(() => {
      const c = document.getElementById('jb-canvas');
      const copy = document.createElement('canvas');
      copy.width = c.width;
      copy.height = c.height;
      const g = copy.getContext('2d');
      g.drawImage(c, 0, 0);
      const px = g.getImageData(0, 0, c.width, c.height).data;
      let other = 0;
      for (let i = 0; i < px.length; i += 4)
        if (Math.abs(px[i] - 0xee) + Math.abs(px[i + 1] - 0xf1) + Math.abs(px[i + 2] - 0xf5) > 24) other++;
      return { share: c.clientWidth / window.innerWidth, height: c.clientHeight / window.innerHeight,
               sharp: c.width === Math.round(c.clientWidth * devicePixelRatio), other: other / (px.length / 4) };
    });
    console.log(`view_check: the canvas is ${(drawn.share * 100).toFixed(0)} % x ${(drawn.height * 100).toFixed(0)} % of the window; ${(drawn.other * 100).toFixed(1)} % of its pixels drawn`);
    // Beside it only the panel (300 px), above and below the header and the player.
    if (!(drawn.share > 0.7 && drawn.height > 0.8 && drawn.sharp)) fail('the scene does not fill its part of the window');
    if (!(drawn.other > 0.01)) fail('nothing but the background is drawn');
    if (info.bodies !== joints + 1)
      fail(`${info.bodies} bodies drawn; the trace has ${joints} joints, so ${joints + 1} bodies (the base and one per joint)`);
    // The drawn flange against the simulator's (trace.csv x y z; float32 poses: 10 um).
    const xyz = ['x', 'y', 'z'].map(trace.col);
    const checks = [[info.frames - 1, trace.rows.length - 1], [Math.floor(info.frames / 2), Math.floor(info.frames / 2) * info.stride]];
    for (const [frame, row] of checks) {
      const drawn = await page.evaluate((k) => { window.jbView.setFrame(k); return window.jbView.flange(); }, frame);
      const want = xyz.map((c) => trace.rows[row][c]);
      const off = Math.hypot(drawn[0] - want[0], drawn[1] - want[1], drawn[2] - want[2]);
      console.log(`view_check: frame ${frame} (trace row ${row + 2}): flange drawn at ${drawn.map((v) => v.toFixed(6))}, trace.csv ${want.map((v) => v.toFixed(6))}: ${(off * 1e6).toFixed(2)} um off`);
      if (!(off < 1e-5)) fail(`the drawn flange is ${off} m from trace.csv's at row ${row + 2}`);
    }
    if (planar === '--planar2') {
      // By hand from the URDF: the base's cylinder; the upper arm's box; on the tool (the tip,
      // through the fixed tool_mount) the forearm's sphere and cylinder, the tool's STL, and the
      // flange's marker.
      const frame = Math.floor(info.frames / 3);
      const meshes = await page.evaluate((k) => { window.jbView.setFrame(k); return window.jbView.meshPositions(); }, frame);
      const counts = Object.fromEntries(Object.entries(meshes).map(([k, v]) => [k, v.length]));
      console.log(`view_check: meshes per body ${JSON.stringify(counts)}`);
      const want = { base: 1, upper: 1, tool: 4 };
      for (const [body, n] of Object.entries(want))
        if (counts[body] !== n) fail(`body ${body} holds ${counts[body]} meshes, the URDF gives ${n}`);
      const q1 = trace.rows[frame * info.stride][trace.col('q1')];
      const elbow = [0.5 * Math.cos(q1), 0.5 * Math.sin(q1), 0.1];
      const nearest = Math.min(...(meshes.tool || []).map((p) => Math.hypot(p[0] - elbow[0], p[1] - elbow[1], p[2] - elbow[2])));
      console.log(`view_check: the forearm's sphere is ${(nearest * 1e6).toFixed(2)} um from the elbow`);
      if (!(nearest < 1e-5)) fail(`no mesh of the tool's body is at the elbow (nearest ${nearest} m)`);
    }
    // Real time: one second of play at 1x from the start shows the trace's t of about one second.
    const tcol = trace.col('t');
    const played = await page.evaluate(async () => {
      window.jbView.setFrame(0);
      window.jbView.setSpeed(1);
      window.jbView.play();
      const start = performance.now();
      await new Promise((r) => setTimeout(r, 1000));
      const k = window.jbView.frame();
      window.jbView.pause();
      return { k, wall: (performance.now() - start) / 1000 };
    });
    const shown = trace.rows[Math.min(played.k * info.stride, trace.rows.length - 1)][tcol] - trace.rows[0][tcol];
    const end = trace.rows[trace.rows.length - 1][tcol] - trace.rows[0][tcol];
    console.log(`view_check: after ${played.wall.toFixed(3)} s of play, frame ${played.k} (t = ${shown.toFixed(3)} s)`);
    if (!(Math.abs(shown - Math.min(played.wall, end)) < 0.25)) fail(`1x play showed t = ${shown} s after ${played.wall} s`);
    await page.evaluate((k) => window.jbView.setFrame(k), Math.floor(info.frames * 0.6));
    await page.screenshot({ path: shot });
    if (errors.length) fail(`console errors: ${errors.join(' | ')}`);
  } finally {
    await browser.close();
  }
}

main().catch((e) => fail(e.stack || String(e)));
