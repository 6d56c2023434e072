// Writes a run of tests/data/view/planar2 into DIR (trace.csv, summary.json) with every
// number from the arm's formulas, not from jb: q1 = 0.8 sin t, q2 = 1.2 - 0.6 t over 3 s at
// 100 Hz; the flange at x = 0.5 cos q1 + 0.3 cos(q1 + q2), y = 0.5 sin q1 + 0.3 sin(q1 + q2),
// z = 0.1; the elbow at (0.5 cos q1, 0.5 sin q1, 0.1).
//   node planar_run.cjs DIR
'use strict';
const fs = require('fs');
const path = require('path');

const dir = process.argv[2];
const urdf = path.resolve(__dirname, '../data/view/planar2/urdf/planar2.urdf');
const rows = ['t,q1,q2,x,y,z,deviation,damped'];
for (let k = 0; k <= 300; k++) {
  const t = k / 100;
  const q1 = 0.8 * Math.sin(t);
  const q2 = 1.2 - 0.6 * t;
  const x = 0.5 * Math.cos(q1) + 0.3 * Math.cos(q1 + q2);
  const y = 0.5 * Math.sin(q1) + 0.3 * Math.sin(q1 + q2);
  rows.push([t, q1, q2, x, y, 0.1, 0, t > 1 && t < 1.5 ? 1 : 0].map((v) => String(v)).join(','));
}
fs.mkdirSync(dir, { recursive: true });
fs.writeFileSync(path.join(dir, 'trace.csv'), rows.join('\n') + '\n');
fs.writeFileSync(path.join(dir, 'summary.json'), JSON.stringify({ robot: 'planar2', sim_model: urdf }, null, 2) + '\n');
