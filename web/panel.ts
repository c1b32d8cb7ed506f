/**
 * The metrics panel: step latency (median, p99), the finger error on screen, jitter, the replay's
 * score, an imported style's fit with its progress, the idle playing, and a live chart.
 */
const el = (id: string) => document.getElementById(id)!;

export class MetricsPanel {
  private latencies: number[] = [];
  private series: number[] = [];
  private readonly chart = el('chart') as HTMLCanvasElement;

  recordStep(ms: number, wristSpeed: number): void {
    this.latencies.push(ms);
    if (this.latencies.length > 600) this.latencies.shift();
    this.series.push(wristSpeed);
    if (this.series.length > 130) this.series.shift();
  }

  latency(): { median: number; p99: number } {
    const s = [...this.latencies].sort((a, b) => a - b);
    const at = (q: number) => s[Math.min(s.length - 1, Math.floor(q * s.length))] ?? 0;
    return { median: at(0.5), p99: at(0.99) };
  }

  render(): void {
    if (this.latencies.length) {
      const { median, p99 } = this.latency();
      el('m-latency').textContent = `${median.toFixed(2)} / ${p99.toFixed(2)} ms`;
    }
    const ctx = this.chart.getContext('2d');
    if (!ctx) return;
    const { width: w, height: h } = this.chart;
    ctx.clearRect(0, 0, w, h);
    const max = Math.max(1e-6, ...this.series);
    ctx.strokeStyle = '#5ad17a';
    ctx.beginPath();
    this.series.forEach((v, i) => {
      const x = (i / 129) * w,
        y = h - 4 - (v / max) * (h - 8);
      if (i === 0) ctx.moveTo(x, y);
      else ctx.lineTo(x, y);
    });
    ctx.stroke();
    ctx.fillStyle = '#9fb0c4';
    ctx.fillText('wrist speed', 4, 11);
  }

  /** The visible finger's error at the hold, on screen; null clears it (a gesture under way). */
  setPointing(deg: number | null): void {
    el('m-pointing').textContent = deg === null ? '–' : `${deg.toFixed(1)}°`;
  }

  setFit(score: number | null): void {
    el('m-fit').textContent = score === null ? '–' : score.toFixed(2);
  }

  /** The fit's progress, 0 to 1; null hides the bar. */
  setProgress(fraction: number | null): void {
    const bar = el('fit-progress') as HTMLProgressElement;
    bar.hidden = fraction === null;
    if (fraction !== null) bar.value = fraction;
  }

  setIdle(name: string): void {
    el('idle-name').textContent = name;
  }

  setJitter(mm: number | null): void {
    el('m-jitter').textContent = mm === null ? '–' : `${mm.toFixed(2)} mm`;
  }

  setReplay(score: number | null, smoothness: number | null): void {
    el('m-replay').textContent =
      score === null
        ? '–'
        : `${score.toFixed(2)} / ${smoothness === null ? '…' : smoothness.toFixed(2)}`;
  }
}

/** The status line; `busy` shows that something is still loading. */
export function status(text: string, error = false, busy = false): void {
  const s = el('status');
  s.textContent = text;
  s.classList.toggle('error', error);
  s.classList.toggle('loading', busy);
}
