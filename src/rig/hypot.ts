/**
 * Math.hypot of two or three numbers, computed as V8 computes it (the largest magnitude factored
 * out, the squares summed with Kahan's compensation), so the results are the same to the bit in
 * Node and Chromium; without the arguments array V8's builtin allocates at every call, which the
 * per-step layers of a pool of agents would otherwise make by the thousand.
 */

/** The compensated sum of squares of a, b, c (each in [0, 1]) and its square root. */
function scaledNorm(a: number, b: number, c: number): number {
  let sum = 0,
    compensation = 0;
  let summand = a * a - compensation;
  let preliminary = sum + summand;
  compensation = preliminary - sum - summand;
  sum = preliminary;
  summand = b * b - compensation;
  preliminary = sum + summand;
  compensation = preliminary - sum - summand;
  sum = preliminary;
  summand = c * c - compensation;
  preliminary = sum + summand;
  sum = preliminary;
  return Math.sqrt(sum);
}

export function hypot3(x: number, y: number, z: number): number {
  const a = Math.abs(x),
    b = Math.abs(y),
    c = Math.abs(z);
  if (a === Infinity || b === Infinity || c === Infinity) return Infinity;
  if (a !== a || b !== b || c !== c) return NaN;
  const max = Math.max(a, b, c);
  if (max === 0) return 0;
  return scaledNorm(a / max, b / max, c / max) * max;
}

export function hypot2(x: number, y: number): number {
  const a = Math.abs(x),
    b = Math.abs(y);
  if (a === Infinity || b === Infinity) return Infinity;
  if (a !== a || b !== b) return NaN;
  const max = Math.max(a, b);
  if (max === 0) return 0;
  // Two terms: the compensation of the first is exactly zero.
  const n = a / max,
    m = b / max;
  return Math.sqrt(n * n + m * m) * max;
}
