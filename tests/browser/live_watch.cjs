// Watches a live view to its end, as a user's browser would (Debian's Chromium, headless): for
// scripts/bench_live_view.sh. Starts the jb command it is given (which must have --view 0
// --view-first), opens the URL jb prints, and prints how many states the page showed and how
// fast they came, once the run has ended.
//   node live_watch.cjs -- JB ARGS...
'use strict';
const { spawn } = require('child_process');
const { launch } = require('./chromium.cjs');

async function main() {
  const command = process.argv.slice(process.argv.indexOf('--') + 1);
  const child = spawn(command[0], command.slice(1), { stdio: ['ignore', 'pipe', 'inherit'] });
  let out = '';
  let url = null;
  child.stdout.on('data', (d) => {
    out += d;
    const m = out.match(/live view at (http:\/\/127\.0\.0\.1:\d+\/)/);
    if (m) url = m[1];
  });
  const exited = new Promise((r) => child.on('exit', r));
  const browser = await launch();
  try {
    while (!url) await new Promise((r) => setTimeout(r, 20));
    const page = await browser.newPage();
    await page.goto(url, { waitUntil: 'load' });
    await page.waitForFunction('window.jbView && window.jbView.ready', { timeout: 20000 });
    const t0 = Date.now();
    await page.waitForFunction('window.jbView.ended()', { timeout: 600000, polling: 100 });
    const states = await page.evaluate(() => window.jbView.states());
    const seconds = (Date.now() - t0) / 1000;
    console.log(`live_watch: ${states} states shown in ${seconds.toFixed(1)} s (${(states / seconds).toFixed(1)} a second)`);
  } finally {
    await browser.close();
  }
  await exited;
  process.stdout.write(out.split('\n').filter((l) => !/live view at|view-first/.test(l)).join('\n'));
}

main().catch((e) => { console.error(`live_watch: ${e.stack || e}`); process.exitCode = 1; });
