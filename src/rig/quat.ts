/**
 * Quaternion basics over flat arrays: a quaternion is 4 numbers [w, x, y, z] at an offset,
 * a vector 3 numbers. The same names as training/rlanimate/quat.py; nothing allocates.
 */
export type Vec = Float64Array | Float32Array | number[];

/** out[o..o+4] = a[ai..] * b[bi..]; out may alias a or b. */
export function mul(out: Vec, o: number, a: Vec, ai: number, b: Vec, bi: number): void {
  const aw = a[ai],
    ax = a[ai + 1],
    ay = a[ai + 2],
    az = a[ai + 3];
  const bw = b[bi],
    bx = b[bi + 1],
    by = b[bi + 2],
    bz = b[bi + 3];
  out[o] = aw * bw - ax * bx - ay * by - az * bz;
  out[o + 1] = aw * bx + ax * bw + ay * bz - az * by;
  out[o + 2] = aw * by - ax * bz + ay * bw + az * bx;
  out[o + 3] = aw * bz + ax * by - ay * bx + az * bw;
}

/** Inverse of a unit quaternion (its conjugate). */
export function inv(out: Vec, o: number, q: Vec, qi: number): void {
  out[o] = q[qi];
  out[o + 1] = -q[qi + 1];
  out[o + 2] = -q[qi + 2];
  out[o + 3] = -q[qi + 3];
}

export function normalize(out: Vec, o: number, q: Vec, qi: number): void {
  const n = Math.hypot(q[qi], q[qi + 1], q[qi + 2], q[qi + 3]) || 1;
  for (let k = 0; k < 4; k++) out[o + k] = q[qi + k] / n;
}

/** out[o..o+3] = q * v (rotate v by unit quaternion q); out may alias v. */
export function mulVec(out: Vec, o: number, q: Vec, qi: number, v: Vec, vi: number): void {
  const w = q[qi],
    ux = q[qi + 1],
    uy = q[qi + 2],
    uz = q[qi + 3];
  const vx = v[vi],
    vy = v[vi + 1],
    vz = v[vi + 2];
  // t = 2 u x v; v' = v + w t + u x t
  const tx = 2 * (uy * vz - uz * vy);
  const ty = 2 * (uz * vx - ux * vz);
  const tz = 2 * (ux * vy - uy * vx);
  out[o] = vx + w * tx + (uy * tz - uz * ty);
  out[o + 1] = vy + w * ty + (uz * tx - ux * tz);
  out[o + 2] = vz + w * tz + (ux * ty - uy * tx);
}

export function fromAngleAxis(out: Vec, o: number, angle: number, axis: Vec, ai = 0): void {
  const s = Math.sin(angle / 2);
  out[o] = Math.cos(angle / 2);
  out[o + 1] = s * axis[ai];
  out[o + 2] = s * axis[ai + 1];
  out[o + 3] = s * axis[ai + 2];
}

/** Scaled axis-angle (axis * angle, radians) to a unit quaternion. */
export function exp(out: Vec, o: number, v: Vec, vi: number): void {
  const x = v[vi],
    y = v[vi + 1],
    z = v[vi + 2];
  const angleSq = x * x + y * y + z * z;
  let w: number, sinc: number;
  if (angleSq < 1e-12) {
    w = 1 - angleSq / 8;
    sinc = 0.5 - angleSq / 48;
  } else {
    const angle = Math.sqrt(angleSq);
    w = Math.cos(angle / 2);
    sinc = Math.sin(angle / 2) / angle;
  }
  out[o] = w;
  out[o + 1] = sinc * x;
  out[o + 2] = sinc * y;
  out[o + 3] = sinc * z;
}

/** Unit quaternion to scaled axis-angle with angle in [0, pi] (the shorter rotation). */
export function log(out: Vec, o: number, q: Vec, qi: number): void {
  const sign = q[qi] < 0 ? -1 : 1;
  const w = Math.min(1, Math.max(-1, sign * q[qi]));
  const x = sign * q[qi + 1],
    y = sign * q[qi + 2],
    z = sign * q[qi + 3];
  const sSq = x * x + y * y + z * z;
  let scale: number;
  if (sSq < 1e-12) {
    scale = 2 / Math.max(w, 1e-12);
  } else {
    const s = Math.sqrt(sSq);
    scale = (2 * Math.atan2(s, w)) / s;
  }
  out[o] = scale * x;
  out[o + 1] = scale * y;
  out[o + 2] = scale * z;
}

/** Rotation angle (radians) between unit quaternions, sign-insensitive. */
export function angleBetween(a: Vec, ai: number, b: Vec, bi: number): number {
  const d = Math.abs(
    a[ai] * b[bi] + a[ai + 1] * b[bi + 1] + a[ai + 2] * b[bi + 2] + a[ai + 3] * b[bi + 3],
  );
  return 2 * Math.acos(Math.min(1, d));
}
