/**
 * Savitzky-Golay smoothing along time, matching scipy.signal.savgol_filter(x, window, order,
 * axis=0, mode='interp'): interior samples use the centre row of the least-squares projection;
 * the first and last window/2 samples use the polynomial fitted to the first or last window.
 */
export interface SavgolFilter {
  readonly window: number;
  readonly order: number;
  /** [window * window] row-major projection onto polynomials of `order` over one window. */
  readonly projection: Float64Array;
}

export function createSavgol(window: number, order: number): SavgolFilter {
  if (window % 2 !== 1 || order >= window)
    throw new Error('savgol: window must be odd and larger than order');
  const m = order + 1;
  const half = (window - 1) / 2;
  // Vandermonde A [window x m] over positions centred on the window, for conditioning.
  const a = new Float64Array(window * m);
  for (let i = 0; i < window; i++) for (let p = 0; p < m; p++) a[i * m + p] = (i - half) ** p;
  // (A^T A)^-1 by Gauss-Jordan on the small m x m normal matrix.
  const n = new Float64Array(m * 2 * m);
  for (let r = 0; r < m; r++) {
    for (let c = 0; c < m; c++) {
      let s = 0;
      for (let i = 0; i < window; i++) s += a[i * m + r] * a[i * m + c];
      n[r * 2 * m + c] = s;
    }
    n[r * 2 * m + m + r] = 1;
  }
  for (let c = 0; c < m; c++) {
    let pivot = c;
    for (let r = c + 1; r < m; r++)
      if (Math.abs(n[r * 2 * m + c]) > Math.abs(n[pivot * 2 * m + c])) pivot = r;
    for (let k = 0; k < 2 * m; k++)
      [n[c * 2 * m + k], n[pivot * 2 * m + k]] = [n[pivot * 2 * m + k], n[c * 2 * m + k]];
    const d = n[c * 2 * m + c];
    for (let k = 0; k < 2 * m; k++) n[c * 2 * m + k] /= d;
    for (let r = 0; r < m; r++) {
      if (r === c) continue;
      const f = n[r * 2 * m + c];
      for (let k = 0; k < 2 * m; k++) n[r * 2 * m + k] -= f * n[c * 2 * m + k];
    }
  }
  // projection = A (A^T A)^-1 A^T
  const projection = new Float64Array(window * window);
  for (let i = 0; i < window; i++) {
    for (let k = 0; k < window; k++) {
      let s = 0;
      for (let r = 0; r < m; r++)
        for (let c = 0; c < m; c++) s += a[i * m + r] * n[r * 2 * m + m + c] * a[k * m + c];
      projection[i * window + k] = s;
    }
  }
  return { window, order, projection };
}

/** The centre row: the convolution coefficients scipy's savgol_coeffs gives. */
export function savgolCoefficients(filter: SavgolFilter): Float64Array {
  const h = (filter.window - 1) / 2;
  return filter.projection.slice(h * filter.window, (h + 1) * filter.window);
}

/**
 * Smooths `channels` interleaved signals of `frames` samples each (x[t * channels + c]) into out.
 * Needs frames >= window.
 */
export function savgolFilter(
  filter: SavgolFilter,
  x: Float64Array,
  frames: number,
  channels: number,
  out: Float64Array = new Float64Array(x.length),
): Float64Array {
  const w = filter.window;
  const h = (w - 1) / 2;
  const p = filter.projection;
  if (frames < w) throw new Error(`savgol: needs at least ${w} frames, got ${frames}`);
  for (let t = 0; t < frames; t++) {
    let row: number, start: number;
    if (t < h) [row, start] = [t, 0];
    else if (t >= frames - h) [row, start] = [w - (frames - t), frames - w];
    else [row, start] = [h, t - h];
    for (let c = 0; c < channels; c++) {
      let s = 0;
      for (let k = 0; k < w; k++) s += p[row * w + k] * x[(start + k) * channels + c];
      out[t * channels + c] = s;
    }
  }
  return out;
}
