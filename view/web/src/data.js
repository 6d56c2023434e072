// The run as jb view embedded it: the meta (bodies, columns, events) and the frames (float32:
// every body's pose per frame, then the trace's columns per frame). No kinematics here: the
// poses are the robot core's.

export function readRun(doc) {
  const meta = JSON.parse(doc.getElementById('jb-meta').textContent);
  const text = doc.getElementById('jb-frames').textContent.trim();
  const binary = atob(text);
  const bytes = new Uint8Array(binary.length);
  for (let i = 0; i < binary.length; i++) bytes[i] = binary.charCodeAt(i);
  const values = new Float32Array(bytes.buffer);
  const bodies = meta.bodies.length;
  const frames = meta.frames;
  const columns = meta.columns.length;
  if (values.length !== frames * (bodies * 7 + columns)) {
    throw new Error(`jb view: the page's frames hold ${values.length} numbers, its meta says ` +
                    `${frames} frames of ${bodies} bodies and ${columns} columns`);
  }
  const poses = values.subarray(0, frames * bodies * 7);
  const table = values.subarray(frames * bodies * 7);
  const index = new Map(meta.columns.map((name, i) => [name, i]));
  return {
    meta,
    frames,
    bodies,
    /** Body b's pose at frame k: [x, y, z, qx, qy, qz, qw] (a view into the frames). */
    pose(k, b) {
      const at = (k * bodies + b) * 7;
      return poses.subarray(at, at + 7);
    },
    /** The live page's one frame becomes `pose` (bodies x 7 numbers) and the columns of
     *  `named` (name: number, null for not recorded). */
    setFrame0(pose, named) {
      poses.set(pose, 0);
      for (const [name, v] of Object.entries(named)) {
        const c = index.get(name);
        if (c !== undefined) table[c] = v == null ? NaN : v;
      }
    },
    has(name) {
      return index.has(name);
    },
    /** The trace's column `name` at frame k (undefined if the trace has no such column). */
    value(k, name) {
      const c = index.get(name);
      return c === undefined ? undefined : table[k * columns + c];
    },
  };
}

/** The frame whose time is the last at or before `t` (times ascending). */
export function frameAt(times, t) {
  let lo = 0;
  let hi = times.length - 1;
  if (t <= times[0]) return 0;
  if (t >= times[hi]) return hi;
  while (hi - lo > 1) {
    const mid = (lo + hi) >> 1;
    if (times[mid] <= t) lo = mid;
    else hi = mid;
  }
  return lo;
}
