/** Timing helpers for the benchmark: repeated runs, medians and tails. */
export interface Timing {
  median: number;
  p99: number;
  runs: number;
}

export function summarize(samples: number[]): Timing {
  const s = [...samples].sort((a, b) => a - b);
  const at = (q: number) => s[Math.min(s.length - 1, Math.floor(q * s.length))];
  return { median: at(0.5), p99: at(0.99), runs: s.length };
}

export async function timeAsync(
  runs: number,
  warmup: number,
  body: () => Promise<void>,
): Promise<Timing> {
  for (let i = 0; i < warmup; i++) await body();
  const samples: number[] = [];
  for (let i = 0; i < runs; i++) {
    const t = performance.now();
    await body();
    samples.push(performance.now() - t);
  }
  return summarize(samples);
}

export function timeSync(runs: number, warmup: number, body: () => void): Timing {
  for (let i = 0; i < warmup; i++) body();
  const samples: number[] = [];
  for (let i = 0; i < runs; i++) {
    const t = performance.now();
    body();
    samples.push(performance.now() - t);
  }
  return summarize(samples);
}
