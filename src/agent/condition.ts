/**
 * A gesture's condition row c = [style, start, cues] (docs/contract.md, "Condition"), constant
 * over the gesture and fed with the objective at every step, in the order of agent.json's
 * `condition.layout`.
 */
import { ACTION_SIZE } from '../rig/codec.ts';
import { CUE_SIZE } from '../rig/cues.ts';
import type { AgentManifest } from './manifest.ts';

export class ConditionLayout {
  readonly size: number;
  readonly styleSize: number;
  private readonly at: Record<'style' | 'start' | 'cues', number>;

  constructor(manifest: AgentManifest) {
    this.size = manifest.sizes.condition;
    const at = { style: 0, start: 0, cues: 0 };
    let offset = 0;
    for (const p of manifest.condition.layout) {
      at[p.name] = offset;
      offset += p.size;
    }
    this.at = at;
    this.styleSize = manifest.sizes.style;
  }

  /** Writes c from a style vector, a start action [ACTION_SIZE] (clamped here to [0, 1]) and the cues [2]. */
  write(
    out: Float32Array,
    style: ArrayLike<number>,
    start: ArrayLike<number>,
    cues: ArrayLike<number>,
  ): void {
    for (let k = 0; k < this.styleSize; k++) out[this.at.style + k] = style[k];
    for (let k = 0; k < ACTION_SIZE; k++)
      out[this.at.start + k] = Math.min(1, Math.max(0, start[k]));
    for (let k = 0; k < CUE_SIZE; k++) out[this.at.cues + k] = cues[k];
  }

  /** Where the start action begins inside a condition row. */
  get startOffset(): number {
    return this.at.start;
  }

  /** The start action inside a condition row (a view). */
  start(condition: Float32Array): Float32Array {
    return condition.subarray(this.at.start, this.at.start + ACTION_SIZE);
  }

  /** The style vector inside a condition row (a view). */
  style(condition: Float32Array): Float32Array {
    return condition.subarray(this.at.style, this.at.style + this.styleSize);
  }
}
