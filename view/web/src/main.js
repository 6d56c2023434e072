// jb view's page: the run read from the page itself, the arm drawn, replayed in real time.
// window.jbView is what a test (or a user's console) reads and drives.
import * as THREE from 'three';
import { OrbitControls } from 'three/examples/jsm/controls/OrbitControls.js';
import { readRun, frameAt } from './data.js';
import { buildArm, buildPaths, reach } from './scene.js';
import { buildPage } from './panel.js';

function start() {
  const loadStart = performance.now();
  const run = readRun(document);
  const times = new Float64Array(run.frames);
  for (let k = 0; k < run.frames; k++) times[k] = run.has('t') ? run.value(k, 't') : k;
  const page = buildPage(run, times);

  const renderer = new THREE.WebGLRenderer({ canvas: page.canvas, antialias: false, preserveDrawingBuffer: true });
  renderer.setPixelRatio(window.devicePixelRatio || 1);
  const scene = new THREE.Scene();
  scene.background = new THREE.Color(0xeef1f5);
  scene.add(new THREE.HemisphereLight(0xffffff, 0x8090a0, 2.2));
  const sun = new THREE.DirectionalLight(0xffffff, 1.6);
  sun.position.set(2, -3, 4);
  scene.add(sun);
  const size = reach(run);
  const grid = new THREE.GridHelper(size * 3, 30, 0xaab3bf, 0xd0d6de);
  grid.rotation.x = Math.PI / 2;  // the floor is z = 0: the robot's frames are z-up
  scene.add(grid);
  const arm = buildArm(run, size);
  scene.add(arm.bodies, arm.links, buildPaths(run, size));

  const camera = new THREE.PerspectiveCamera(40, 1, size * 0.01, size * 50);
  camera.up.set(0, 0, 1);
  camera.position.set(size * 1.6, -size * 2.2, size * 1.5);
  const controls = new OrbitControls(camera, page.canvas);
  controls.target.set(0, 0, size * 0.3);
  controls.update();

  function resize() {
    const w = page.canvas.clientWidth;
    const h = page.canvas.clientHeight;
    renderer.setSize(w, h, false);
    camera.aspect = w / Math.max(1, h);
    camera.updateProjectionMatrix();
  }
  window.addEventListener('resize', resize);
  resize();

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
