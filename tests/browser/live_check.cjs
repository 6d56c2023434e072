// The live view in a real browser (Debian's Chromium, headless, SwiftShader): starts the jb
// command it is given (with --view 0 --view-first, so the run waits for the page), opens the URL
// jb prints, and follows the run to its end. It checks what a user watching would see:
//  - the page loads with no console error and draws one body per link;
//  - the arm moves: states arrive and the flange's trail grows;
//  - every device of the run is listed, each seen running, and all stopped at the end;
//  - the simulator's histogram counts every cycle it timed (CYCLES, given here by hand);
//  - with a trace (jb demo), the drawn flange at the last state is where the simulator's
//    flange was (trace.csv's x y z from Bullet, at the row whose q is the state's);
//  - with --kill DEVICE: that device is killed (SIGKILL) mid-run, and the page shows it failed,
//    the simulator held, and the run's end a failure;
//  - with --note TEXT: the page's note at the end holds TEXT (another deployment's feed, seen).
//   node live_check.cjs SCREENSHOT_PNG CYCLES DEVICES [--trace TRACE_CSV] [--kill DEVICE]
//        [--note TEXT] -- JB ARGS...
'use strict';
const fs = require('fs');
const { spawn } = require('child_process');
const { launch } = require('./chromium.cjs');

function fail(message) {
  console.error(`live_check: FAILED: ${message}`);
  process.exitCode = 1;
}

function parseArgs(argv) {
  const dash = argv.indexOf('--');
  const own = argv.slice(0, dash);
  const o = { shot: own[0], cycles: Number(own[1]), devices: own[2].split(','), command: argv.slice(dash + 1) };
  for (let i = 3; i < own.length; i += 2) {
    if (own[i] === '--trace') o.trace = own[i + 1];
    if (own[i] === '--kill') o.kill = own[i + 1];
    if (own[i] === '--note') o.note = own[i + 1];
  }
  return o;
}

function readTrace(file) {
  const lines = fs.readFileSync(file, 'utf8').trim().split('\n');
  const columns = lines[0].split(',');
  return { columns, rows: lines.slice(1).map((l) => l.split(',').map(Number)), col: (n) => columns.indexOf(n) };
}

/** jb's output, line by line, and the URL and the device pids it prints. */
function startJb(command) {
  const child = spawn(command[0], command.slice(1), { stdio: ['ignore', 'pipe', 'pipe'] });
  const seen = { url: null, pids: {}, out: '', exited: null };
  const onLine = (line) => {
    seen.out += line + '\n';
    if (process.env.JB_VIEW_DEBUG) console.log('jb: ' + line);
    const u = line.match(/live view at (http:\/\/127\.0\.0\.1:\d+\/)/);
    if (u) seen.url = u[1];
    for (const m of line.matchAll(/(\w+) pid (\d+)/g)) seen.pids[m[1]] = Number(m[2]);
  };
  let buffered = '';
  child.stdout.on('data', (d) => {
    buffered += d;
    const lines = buffered.split('\n');
    buffered = lines.pop();
    lines.forEach(onLine);
  });
  child.stderr.on('data', (d) => { seen.out += d; if (process.env.JB_VIEW_DEBUG) process.stderr.write(d); });
  child.on('exit', (code, signal) => { seen.exited = { code, signal }; });
  return { child, seen };
}

const sleep = (ms) => new Promise((r) => setTimeout(r, ms));

async function until(what, test, ms) {
  const end = Date.now() + ms;
  for (;;) {
    const v = await test();
    if (v) return v;
    if (Date.now() > end) throw new Error(`timed out after ${ms} ms waiting for ${what}`);
    await sleep(20);
  }
}

async function main() {
  const o = parseArgs(process.argv.slice(2));
  const jb = startJb(o.command);
  const browser = await launch();
  try {
    await until('jb to print the live view\'s URL', () => jb.seen.url || jb.seen.exited, 60000);
    if (!jb.seen.url) throw new Error(`jb ended before serving the view:\n${jb.seen.out}`);
    const page = await browser.newPage();
    const errors = [];
    page.on('console', (m) => { if (m.type() === 'error') errors.push(m.text()); });
    page.on('pageerror', (e) => errors.push(String(e)));
    await page.goto(jb.seen.url, { waitUntil: 'load' });
    await page.waitForFunction('window.jbView && window.jbView.ready', { timeout: 20000 });
    const bodies = await page.evaluate(() => window.jbView.bodyCount());
    const dof = await page.evaluate(() => window.jbView.meta.dof);
    if (bodies !== dof + 1) fail(`${bodies} bodies drawn for ${dof} joints (one per link: ${dof + 1})`);

    // Follow the run: what each device was seen as, and (with --kill) the kill.
    const everSeen = {};
    let killed = false;
    let shot = false;
    while (true) {
      const now = await page.evaluate(() => ({
        devices: window.jbView.devices(), ended: window.jbView.ended(), states: window.jbView.states(),
      }));
      for (const d of now.devices) (everSeen[d.name] ||= new Set()).add(d.state);
      const sim = now.devices.find((d) => d.cycles != null);
      if (!shot && sim && sim.cycles > o.cycles / (o.kill ? 10 : 3) && now.states > 3) {
        await page.screenshot({ path: o.shot });
        shot = true;
      }
      if (o.kill && !killed && sim && sim.cycles > o.cycles / 5) {
        const pid = jb.seen.pids[o.kill];
        if (!pid) throw new Error(`jb printed no pid for device ${o.kill}`);
        process.kill(pid, 'SIGKILL');
        killed = true;
        console.log(`live_check: killed device ${o.kill} (pid ${pid}) at the simulator's cycle ${sim.cycles}`);
      }
      if (now.ended) break;
      if (jb.seen.exited && Date.now() > (jb.seen.exitedAt ||= Date.now()) + 5000)
        throw new Error(`jb ended (${JSON.stringify(jb.seen.exited)}) and the page saw no end:\n${jb.seen.out}`);
      await sleep(25);
    }
    const last = await page.evaluate(() => ({
      devices: window.jbView.devices(), ended: window.jbView.ended(), states: window.jbView.states(),
      trail: window.jbView.trailPoints(), flange: window.jbView.flange(), state: window.jbView.lastState(),
      note: window.jbView.note(),
    }));
    console.log(`live_check: ${last.states} states shown, the end: "${last.ended}"`);
    for (const d of last.devices) console.log(`live_check:   ${d.name}: ${d.state}${d.why ? ' (' + d.why + ')' : ''}, seen ${[...everSeen[d.name]].join(' ')}`);
    if (last.note) console.log(`live_check: the page's note: "${last.note}"`);
    if (o.note && !last.note.includes(o.note)) fail(`the page's note "${last.note}" does not say "${o.note}"`);
    if (errors.length) fail(`console errors: ${errors.join(' | ')}`);
    if (!shot) fail('the run ended before a third of its cycles was seen (no screenshot)');
    if (last.states < 5) fail(`only ${last.states} joint states reached the page`);
    if (last.trail < 5) fail(`the flange's trail has ${last.trail} points: the arm did not move on the page`);
    const names = last.devices.map((d) => d.name).sort();
    if (JSON.stringify(names) !== JSON.stringify([...o.devices].sort()))
      fail(`the page lists ${names.join(',')}, the run has ${o.devices.join(',')}`);
    for (const d of o.devices) {
      if (!everSeen[d] || !everSeen[d].has('running')) fail(`device ${d} was never seen running`);
    }
    const sim = last.devices.find((d) => d.histogram);
    if (!sim) fail('no device reported cycle times');
    const counted = sim ? sim.histogram.reduce((a, b) => a + b, 0) : 0;
    if (o.kill) {
      const victim = last.devices.find((d) => d.name === o.kill);
      if (!victim || victim.state !== 'failed') fail(`the killed device ${o.kill} is shown ${victim && victim.state}, not failed`);
      if (!sim || !everSeen[sim.name].has('held')) fail(`the simulator was never shown held after the kill`);
      if (!/failed/.test(last.ended)) fail(`the end says "${last.ended}", not a failure`);
      if (sim && !(sim.cycles < o.cycles)) fail(`the simulator ran all ${o.cycles} cycles despite the kill`);
    } else {
      for (const d of last.devices) if (d.state !== 'stopped') fail(`device ${d.name} ended ${d.state}, not stopped`);
      if (sim && sim.cycles !== o.cycles) fail(`the simulator timed ${sim.cycles} cycles, the run has ${o.cycles}`);
      if (!/ended/.test(last.ended)) fail(`the end says "${last.ended}"`);
    }
    if (sim && counted !== sim.cycles) fail(`the histogram counts ${counted} cycles, the device says ${sim.cycles}`);
    await until('jb to exit', () => jb.seen.exited, 30000);
    // jb demo writes trace.csv after the run, once the view has had its end: read it now.
    if (o.trace) {
      // The trace row whose q is the last state's (the feed sends the arm's q exactly).
      const trace = readTrace(o.trace);
      const qc = Array.from({ length: dof }, (_, j) => trace.col(`q${j + 1}`));
      let best = -1;
      let bestD = Infinity;
      trace.rows.forEach((r, i) => {
        const d = Math.max(...qc.map((c, j) => Math.abs(r[c] - last.state.q[j])));
        if (d <= bestD) { bestD = d; best = i; }  // the last of equals: an arm at rest at the end
      });
      if (best < 0 || bestD > 1e-6) throw new Error(`no trace row of ${o.trace} has the last state's q (nearest ${bestD} rad off)`);
      const r = trace.rows[best];
      const want = [r[trace.col('x')], r[trace.col('y')], r[trace.col('z')]];
      const off = Math.hypot(...want.map((v, i) => v - last.flange[i]));
      console.log(`live_check: the last state is trace row ${best + 1} of ${trace.rows.length}; the drawn flange is ${(off * 1e6).toFixed(2)} µm from its x y z (q within ${bestD.toExponential(1)} rad)`);
      if (off > 10e-6) fail(`the drawn flange is ${(off * 1e6).toFixed(1)} µm from trace.csv's (bound 10 µm)`);
    }
    const expected = o.kill ? 5 : 0;
    if (jb.seen.exited.code !== expected) fail(`jb exited ${JSON.stringify(jb.seen.exited)}, not ${expected}`);
  } finally {
    await browser.close();
    if (!jb.seen.exited) jb.child.kill('SIGTERM');
  }
  if (process.exitCode) console.error(`live_check: jb's output:\n${jb.seen.out}`);
  else console.log('live_check: passed');
}

main().catch((e) => {
  console.error(`live_check: FAILED: ${e.stack || e}`);
  process.exitCode = 1;
});
