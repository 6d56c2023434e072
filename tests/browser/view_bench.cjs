// The 3D view's benchmark (docs/performance.md, scripts/bench_view.sh): a page jb wrote, opened
// in Debian's Chromium headless (WebGL through SwiftShader) REPEAT times; each time, how long it
// took to load (navigation start to the page ready, the scene drawn once) and, over 10 s of play
// at 1x, the median and 99th percentile interval between animation frames; and the cost of one
// frame drawn: jbView.setFrame (the arm placed, the panel, the scene rendered) with a one-pixel
// read-back that waits for the renderer, over 20 frames, the least of three. Prints one JSON line.
//   node view_bench.cjs VIEW_HTML [REPEAT]
'use strict';
const path = require('path');
const { launch } = require('./chromium.cjs');

const quantile = (v, p) => {
  const s = [...v].sort((a, b) => a - b);
  return s[Math.min(s.length - 1, Math.round(p * (s.length - 1)))];
};

async function once(browser, file) {
  const page = await browser.newPage();
  const errors = [];
  page.on('pageerror', (e) => errors.push(String(e)));
  page.on('console', (m) => { if (m.type() === 'error') errors.push(m.text()); });
  await page.goto('file://' + path.resolve(file), { waitUntil: 'load', timeout: 60000 });
  await page.waitForFunction('window.jbView && window.jbView.ready', { timeout: 60000 });
  const r = await page.evaluate(async () => {
    const ready = performance.now();  // since navigation start
    const v = window.jbView;
    const gl = document.getElementById('jb-canvas').getContext('webgl2');
    const pixel = new Uint8Array(4);
    const twenty = () => {
      const t0 = performance.now();
      for (let i = 0; i < 20; i++) {
        v.setFrame((i * 97) % v.frames);
        gl.readPixels(0, 0, 1, 1, gl.RGBA, gl.UNSIGNED_BYTE, pixel);
      }
      return (performance.now() - t0) / 20;
    };
    const render = Math.min(twenty(), twenty(), twenty());
    v.setFrame(0);
    v.setSpeed(1);
    v.resetIntervals();
    v.play();
    await new Promise((res) => setTimeout(res, 10000));
    v.pause();
    return { load_ms: ready, script_ms: v.loadMs, render_ms: render, intervals: v.intervals(), frames: v.frames, bodies: v.bodyCount() };
  });
  await page.close();
  if (errors.length) throw new Error(`console errors: ${errors.join(' | ')}`);
  return {
    load_ms: r.load_ms,
    script_ms: r.script_ms,
    render_ms: r.render_ms,
    frame_interval_median_ms: quantile(r.intervals, 0.5),
    frame_interval_p99_ms: quantile(r.intervals, 0.99),
    animation_frames: r.intervals.length,
    page_frames: r.frames,
    bodies: r.bodies,
  };
}

async function main() {
  const [file, repeat = '3'] = process.argv.slice(2);
  const browser = await launch();
  try {
    const runs = [];
    for (let i = 0; i < Number(repeat); i++) runs.push(await once(browser, file));
    console.log(JSON.stringify({
      page: file,
      load_ms_median: quantile(runs.map((r) => r.load_ms), 0.5),
      frame_interval_median_ms_median: quantile(runs.map((r) => r.frame_interval_median_ms), 0.5),
      render_ms_median: quantile(runs.map((r) => r.render_ms), 0.5),
      runs,
    }));
  } finally {
    await browser.close();
  }
}

main().catch((e) => { console.error(e.stack || String(e)); process.exitCode = 1; });
