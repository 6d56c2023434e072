// Writes the 64-joint chain of the scale tests (tests/support/snake_chain.hpp, the same rows) as
// a DH table: the 3D view's benchmark runs it (scripts/bench_view.sh).
//   node snake_model.cjs FILE [N]
'use strict';
const fs = require('fs');

const [file, count = '64'] = process.argv.slice(2);
const n = Number(count);
const length = 0.9 / n;
const mass = 2 / n;
const r = 0.02;
const axial = (mass * r * r) / 2;
const across = (mass * (3 * r * r + length * length)) / 12;
let out = `# a generated chain of ${n} revolute joints (tests/browser/snake_model.cjs)\n` +
  'joint,type,theta,d,a,alpha,mass,com_x,com_y,com_z,ixx,ixy,ixz,iyy,iyz,izz,lower,upper,velocity,effort\n';
for (let i = 0; i < n; i++) {
  out += [`j${i + 1}`, 'revolute', 0, i === 0 ? 0.3 : 0, length, i % 2 === 0 ? Math.PI / 2 : -Math.PI / 2,
    mass, -length / 2, 0, 0, axial, 0, 0, across, 0, across, -3, 3, 10, 100].join(',') + '\n';
}
fs.writeFileSync(file, out);
