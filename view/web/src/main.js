// jb view's page: the run read from the page itself, the arm drawn, replayed in real time.
// window.jbView is what a test (or a user's console) reads and drives.
import * as THREE from 'three';
import { readRun, frameAt } from './data.js';
import { buildStage } from './stage.js';
import { buildPage } from './panel.js';
import { startLive } from './live.js';

function start() {
  const loadStart = performance.now();
  const run = readRun(document);
  if (run.meta.live) {
    startLive(run, loadStart);
    return;
  }
  const times = new Float64Array(run.frames);
  for (let k = 0; k < run.frames; k++) times[k] = run.has('t') ? run.value(k, 't') : k;
  const page = buildPage(run, times);

  const { renderer, scene, camera, arm } = buildStage(run, page.canvas);

  const state = { frame: 0, playing: false, speed: 1, t: times[0], last: 0, intervals: [] };
  // While playing, the panel and the player follow ten times a second (each update is a repaint
  // of its own, which nobody reads at 60 Hz); paused or scrubbed, they show the frame.
  let shownAt = 0;
  function show(k, now = 0) {
    state.frame = Math.max(0, Math.min(run.frames - 1, k));
    arm.show(state.frame);
    if (!state.playing || now - shownAt >= 100 || state.frame === run.frames - 1) {
      page.show(state.frame);
      shownAt = now;
    }
  }
  function setPlaying(on) {
    state.playing = on;
    state.last = performance.now();  // the time until the next animation frame counts
    if (on && state.frame >= run.frames - 1) state.t = times[0];
    page.play.textContent = on ? 'pause' : 'play';
  }
  page.play.addEventListener('click', () => setPlaying(!state.playing));
  page.speed.addEventListener('change', () => { state.speed = Number(page.speed.value); });
  page.scrub.addEventListener('input', () => {
    setPlaying(false);
    show(Number(page.scrub.value));
    state.t = times[state.frame];
  });
  window.addEventListener('keydown', (e) => {
    if (e.code === 'Space') { setPlaying(!state.playing); e.preventDefault(); }
  });

  function tick(now) {
    if (state.playing) {
      const dt = Math.max(0, now - state.last);
      state.intervals.push(dt);
      state.t += (dt / 1000) * state.speed;
      state.last = now;
      const k = frameAt(times, state.t);
      if (k !== state.frame) show(k, now);
      if (k >= run.frames - 1) {
        setPlaying(false);
        page.show(state.frame);
      }
    }
    renderer.render(scene, camera);
    requestAnimationFrame(tick);
  }
  show(0);
  renderer.render(scene, camera);
  requestAnimationFrame(tick);

  const flangeAt = new THREE.Vector3();
  window.jbView = {
    meta: run.meta,
    frames: run.frames,
    loadMs: performance.now() - loadStart,
    bodyCount: () => arm.bodies.children.length,
    bodyNames: () => arm.bodies.children.map((g) => g.name),
    frame: () => state.frame,
    setFrame: (k) => { setPlaying(false); show(k); state.t = times[state.frame]; renderer.render(scene, camera); },
    /** Where the drawn flange is, in the scene (world) frame. */
    flange: () => { scene.updateMatrixWorld(true); arm.flange.getWorldPosition(flangeAt); return [flangeAt.x, flangeAt.y, flangeAt.z]; },
    /** Per body, where each of its meshes is in the scene (the visuals, housings, markers). */
    meshPositions: () => {
      scene.updateMatrixWorld(true);
      const out = {};
      for (const g of arm.bodies.children) {
        out[g.name] = [];
        g.traverse((o) => {
          if (o.isMesh) { o.getWorldPosition(flangeAt); out[g.name].push([flangeAt.x, flangeAt.y, flangeAt.z]); }
        });
      }
      return out;
    },
    play: () => setPlaying(true),
    pause: () => setPlaying(false),
    playing: () => state.playing,
    setSpeed: (s) => { state.speed = s; page.speed.value = String(s); },
    /** The intervals between animation frames while playing (ms), since the last reset. */
    intervals: () => state.intervals.slice(),
    resetIntervals: () => { state.intervals.length = 0; },
    ready: true,
  };
}

start();
