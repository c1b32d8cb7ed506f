/**
 * A batch of rows, one per agent, each holding named parts side by side: the fused step model's
 * packed `state` input and `next` output (agent.json gives their layouts). Views into the rows
 * are made once, so stepping reads and writes them without allocating.
 */

export interface RowPart {
  name: string;
  size: number;
}

export class BatchRows {
  readonly data: Float32Array;
  readonly width: number;
  private readonly views = new Map<string, Float32Array[]>();

  constructor(
    readonly rows: number,
    readonly layout: readonly RowPart[],
    data?: Float32Array,
  ) {
    this.width = layout.reduce((w, p) => w + p.size, 0);
    this.data = data ?? new Float32Array(rows * this.width);
    if (this.data.length !== rows * this.width)
      throw new Error(
        `a batch of ${rows} rows of ${this.width} numbers needs ${rows * this.width}, not ${this.data.length}`,
      );
    let at = 0;
    for (const p of layout) {
      const start = at;
      this.views.set(
        p.name,
        Array.from({ length: rows }, (_, i) =>
          this.data.subarray(i * this.width + start, i * this.width + start + p.size),
        ),
      );
      at += p.size;
    }
  }

  has(name: string): boolean {
    return this.views.has(name);
  }

  /** Agent i's part `name` (a view: writing it writes the row). */
  row(name: string, i: number): Float32Array {
    return this.part(name)[i];
  }

  /** Every row's part `name`, by row (the views themselves: look them up once, not per step). */
  part(name: string): readonly Float32Array[] {
    const v = this.views.get(name);
    if (!v) throw new Error(`no part '${name}' in rows of [${this.layout.map((p) => p.name)}]`);
    return v;
  }
}
