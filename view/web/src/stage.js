// The scene both pages draw in: the renderer, the lights and the floor, the arm (and the run's
// paths, where it has them), the camera and its orbit controls.
import * as THREE from 'three';
import { OrbitControls } from 'three/examples/jsm/controls/OrbitControls.js';
import { buildArm, buildPaths, reach } from './scene.js';

export function buildStage(run, canvas) {
  const renderer = new THREE.WebGLRenderer({ canvas: canvas, antialias: false, preserveDrawingBuffer: true });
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
  const controls = new OrbitControls(camera, canvas);
  controls.target.set(0, 0, size * 0.3);
  controls.update();

  function resize() {
    const w = canvas.clientWidth;
    const h = canvas.clientHeight;
    renderer.setSize(w, h, false);
    camera.aspect = w / Math.max(1, h);
    camera.updateProjectionMatrix();
  }
  window.addEventListener('resize', resize);
  resize();

  const flangeAt = new THREE.Vector3();
  return {
    renderer,
    scene,
    camera,
    arm,
    size,
    render: () => renderer.render(scene, camera),
    /** Where the drawn flange is, in the scene (world) frame. */
    flange: () => { scene.updateMatrixWorld(true); arm.flange.getWorldPosition(flangeAt); return [flangeAt.x, flangeAt.y, flangeAt.z]; },
  };
}
