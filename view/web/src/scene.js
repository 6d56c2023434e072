// The arm's scene: a group per body (named after its link) holding the URDF's visuals, or a
// joint housing and a capsule to the next body where the model has none; the desired line, the
// flange's path coloured by its deviation, the damped spans.
import * as THREE from 'three';
import { STLLoader } from 'three/examples/jsm/loaders/STLLoader.js';
import { OBJLoader } from 'three/examples/jsm/loaders/OBJLoader.js';

const jointColour = new THREE.Color(0x2f5d8a);
const linkColour = new THREE.Color(0xb8c0cc);

function bytesOf(base64) {
  const binary = atob(base64);
  const out = new Uint8Array(binary.length);
  for (let i = 0; i < binary.length; i++) out[i] = binary.charCodeAt(i);
  return out;
}

function placed(object, origin) {
  object.position.set(origin[0], origin[1], origin[2]);
  object.quaternion.set(origin[3], origin[4], origin[5], origin[6]);
  return object;
}

function material(rgba) {
  return new THREE.MeshLambertMaterial({
    color: new THREE.Color(rgba[0], rgba[1], rgba[2]),
    opacity: rgba[3],
    transparent: rgba[3] < 1,
  });
}

function visualObject(v) {
  const m = material(v.rgba);
  if (v.kind === 'box') return new THREE.Mesh(new THREE.BoxGeometry(v.size[0], v.size[1], v.size[2]), m);
  if (v.kind === 'sphere') return new THREE.Mesh(new THREE.SphereGeometry(v.size[0], 24, 16), m);
  if (v.kind === 'cylinder') {
    // three's cylinder stands on y, URDF's on z.
    const c = new THREE.Mesh(new THREE.CylinderGeometry(v.size[0], v.size[0], v.size[1], 24), m);
    c.rotation.x = Math.PI / 2;
    return new THREE.Group().add(c);
  }
  let object;
  if (v.format === 'stl') {
    object = new THREE.Mesh(new STLLoader().parse(bytesOf(v.data).buffer), m);
  } else {
    object = new OBJLoader().parse(new TextDecoder().decode(bytesOf(v.data)));
    object.traverse((o) => { if (o.isMesh) o.material = m; });
  }
  object.scale.set(v.scale[0], v.scale[1], v.scale[2]);
  return object;
}

const up = new THREE.Vector3(0, 1, 0);
const one = new THREE.Vector3(1, 1, 1);
const a = new THREE.Vector3();
const b = new THREE.Vector3();
const d = new THREE.Vector3();
const turn = new THREE.Quaternion();
const stretch = new THREE.Vector3();
const m = new THREE.Matrix4();
const body = new THREE.Matrix4();

/** The matrix that takes a unit capsule along +y from `p` to `q`, `girth` times as thick (a zero
 *  scale when they meet). */
function spanMatrix(out, p, q, girth = 1) {
  d.subVectors(q, p);
  const length = d.length();
  if (length < 1e-6) return out.makeScale(0, 0, 0);
  turn.setFromUnitVectors(up, d.divideScalar(length));
  return out.compose(p, turn, stretch.set(girth, length, girth));
}

/** Per body, how thick its capsule and housing are drawn (1: the arm's radius): a quarter of
 *  its longer neighbouring link at most, so a 64-joint arm's short links are not buried under
 *  housings larger than they are (overdraw a software renderer pays for, pixel by pixel). */
function girths(run, radius) {
  const out = [];
  const at = (i) => run.pose(0, i);
  const seg = (i) => (i < 0 || i + 1 >= run.bodies ? 0
    : Math.hypot(at(i + 1)[0] - at(i)[0], at(i + 1)[1] - at(i)[1], at(i + 1)[2] - at(i)[2]));
  for (let i = 0; i < run.bodies; i++) {
    const near = Math.max(seg(i - 1), seg(i));
    out.push(near > 0 ? Math.min(1, Math.max(0.15, (0.25 * near) / radius)) : 1);
  }
  return out;
}

/** A capsule of radius r along +y from 0 to 1 (stretched onto a segment by its matrix). */
function unitCapsuleGeometry(r) {
  const g = new THREE.CylinderGeometry(r, r, 1, 16, 1, false);
  g.translate(0, 0.5, 0);
  return g;
}

/** The scale of the arm: the longest distance of a body's origin from the base over the run. */
export function reach(run) {
  let r = 0;
  for (let k = 0; k < run.frames; k += Math.max(1, Math.floor(run.frames / 50))) {
    for (let i = 0; i < run.bodies; i++) {
      const p = run.pose(k, i);
      r = Math.max(r, Math.hypot(p[0], p[1], p[2]));
    }
  }
  return r > 0 ? r : 1;
}

/** Instances of one geometry, each placed per frame: one draw call for all of them. */
function instances(geometry, material, count, name) {
  const mesh = new THREE.InstancedMesh(geometry, material, Math.max(1, count));
  mesh.count = count;
  mesh.name = name;
  mesh.frustumCulled = false;  // its bounds are one instance's, not the arm's
  mesh.instanceMatrix.setUsage(THREE.DynamicDrawUsage);
  return mesh;
}

export function buildArm(run, size) {
  const bodies = new THREE.Group();
  bodies.name = 'jb-bodies';
  const links = new THREE.Group();
  links.name = 'jb-links';
  const radius = Math.max(0.004, size * 0.025);
  const linkMaterial = new THREE.MeshLambertMaterial({ color: linkColour });
  const jointMaterial = new THREE.MeshLambertMaterial({ color: jointColour });
  const capsules = [];  // [body i]: a capsule from body i to body i + 1
  const housings = { revolute: [], prismatic: [] };  // [body i, matrix in its frame]
  const girth = girths(run, radius);
  run.meta.bodies.forEach((info, i) => {
    const g = new THREE.Group();
    g.name = info.name;
    g.userData.body = i;
    for (const v of info.visuals) g.add(placed(visualObject(v), v.origin));
    const drawn = info.visuals.length > 0;
    if (info.joint && !drawn) {
      // The joint's housing on its axis, in this body's frame.
      const j = info.joint;
      turn.setFromUnitVectors(up, new THREE.Vector3(j.axis[0], j.axis[1], j.axis[2]));
      const scale = new THREE.Vector3(girth[i], girth[i], girth[i]);
      housings[j.type].push([i, new THREE.Matrix4().compose(new THREE.Vector3(...j.point), turn.clone(), scale)]);
    }
    if (i === 0 && !drawn) {
      const pedestal = new THREE.Mesh(new THREE.CylinderGeometry(radius * 3, radius * 3.6, radius * 1.5, 28), jointMaterial);
      pedestal.rotation.x = Math.PI / 2;
      pedestal.position.z = radius * 0.75;
      g.add(pedestal);
    }
    if (!drawn && i + 1 < run.bodies) capsules.push(i);
    if (!drawn && i + 1 === run.bodies && run.meta.tip_capsule_end) {
      const c = new THREE.Mesh(unitCapsuleGeometry(radius * 0.7), linkMaterial);
      c.applyMatrix4(spanMatrix(m, new THREE.Vector3(), new THREE.Vector3(...run.meta.tip_capsule_end)));
      g.add(c);
    }
    bodies.add(g);
  });
  const capsuleMesh = instances(unitCapsuleGeometry(radius), linkMaterial, capsules.length, 'capsules');
  const revolute = instances(new THREE.CylinderGeometry(radius * 1.6, radius * 1.6, radius * 4, 20), jointMaterial,
    housings.revolute.length, 'revolute housings');
  const prismatic = instances(new THREE.BoxGeometry(radius * 2.4, radius * 5, radius * 2.4), jointMaterial,
    housings.prismatic.length, 'prismatic housings');
  links.add(capsuleMesh, revolute, prismatic);
  const flange = new THREE.Mesh(new THREE.SphereGeometry(radius * 0.9, 16, 12),
    new THREE.MeshLambertMaterial({ color: 0xd9480f }));
  flange.name = 'jb-flange';
  bodies.children[bodies.children.length - 1].add(flange);

  return {
    bodies,
    links,
    flange,
    /** Every body at frame k, the capsules between them and the joints' housings. */
    show(k) {
      bodies.children.forEach((g, i) => {
        const p = run.pose(k, i);
        g.position.set(p[0], p[1], p[2]);
        g.quaternion.set(p[3], p[4], p[5], p[6]);
      });
      capsules.forEach((i, n) => {
        const p = run.pose(k, i);
        const q = run.pose(k, i + 1);
        capsuleMesh.setMatrixAt(n, spanMatrix(m, a.set(p[0], p[1], p[2]), b.set(q[0], q[1], q[2]), girth[i]));
      });
      for (const [mesh, list] of [[revolute, housings.revolute], [prismatic, housings.prismatic]]) {
        list.forEach(([i, local], n) => {
          const p = run.pose(k, i);
          body.compose(a.set(p[0], p[1], p[2]), turn.set(p[3], p[4], p[5], p[6]), one);
          mesh.setMatrixAt(n, m.multiplyMatrices(body, local));
        });
        mesh.instanceMatrix.needsUpdate = true;
      }
      capsuleMesh.instanceMatrix.needsUpdate = true;
    },
  };
}

/** The desired line, the flange's path coloured by deviation (green to red), the damped spans. */
export function buildPaths(run, size) {
  const lift = size * 0.006;  // the damped spans just above the path, so both show
  const group = new THREE.Group();
  group.name = 'jb-paths';
  const n = run.frames;
  if (run.has('x_des')) {
    const pts = new Float32Array(n * 3);
    for (let k = 0; k < n; k++) pts.set([run.value(k, 'x_des'), run.value(k, 'y_des'), run.value(k, 'z_des')], k * 3);
    const g = new THREE.BufferGeometry().setAttribute('position', new THREE.BufferAttribute(pts, 3));
    const line = new THREE.Line(g, new THREE.LineDashedMaterial({ color: 0x555555, dashSize: 0.01, gapSize: 0.006 }));
    line.computeLineDistances();
    line.name = 'desired line';
    group.add(line);
  }
  if (run.has('x')) {
    const pts = new Float32Array(n * 3);
    const colours = new Float32Array(n * 3);
    let worst = 0;
    for (let k = 0; k < n; k++) worst = Math.max(worst, Math.abs(run.value(k, 'deviation') ?? 0));
    const c = new THREE.Color();
    const damped = [];
    for (let k = 0; k < n; k++) {
      pts.set([run.value(k, 'x'), run.value(k, 'y'), run.value(k, 'z')], k * 3);
      const s = worst > 0 ? Math.abs(run.value(k, 'deviation') ?? 0) / worst : 0;
      c.setHSL((1 - s) * 0.33, 0.85, 0.45);
      colours.set([c.r, c.g, c.b], k * 3);
      if (k > 0 && run.value(k, 'damped') > 0.5)
        damped.push(pts[k * 3 - 3], pts[k * 3 - 2], pts[k * 3 - 1] + lift, pts[k * 3], pts[k * 3 + 1], pts[k * 3 + 2] + lift);
    }
    const g = new THREE.BufferGeometry()
      .setAttribute('position', new THREE.BufferAttribute(pts, 3))
      .setAttribute('color', new THREE.BufferAttribute(colours, 3));
    const path = new THREE.Line(g, new THREE.LineBasicMaterial({ vertexColors: true }));
    path.name = 'flange path';
    group.add(path);
    if (damped.length) {
      const dg = new THREE.BufferGeometry().setAttribute('position', new THREE.Float32BufferAttribute(damped, 3));
      const spans = new THREE.LineSegments(dg, new THREE.LineBasicMaterial({ color: 0xf08c00 }));
      spans.name = 'damped spans';
      group.add(spans);
    }
    group.userData.worstDeviation = worst;
  }
  return group;
}
