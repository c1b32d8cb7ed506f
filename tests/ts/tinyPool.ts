/**
 * The tiny fixture agent's pool as the agent tests load it, plainly or from an edited manifest;
 * and the comparisons of poses they share.
 */
import { AgentPool } from '../../src/agent/index.ts';
import { canonicalRig as rig } from '../../src/rig/index.ts';
import { editedReader, loadTiny } from './tinyAgent.ts';

export const load = (options = {}) => loadTiny(options);
export const loadEdited = (edit: (m: any) => void, options = {}) =>
  AgentPool.load(editedReader(edit), rig, options);
export const clamp01 = (xs: ArrayLike<number>) =>
  Array.from(xs, (v) => Math.min(1, Math.max(0, v)));
export const maxDiff = (a: ArrayLike<number>, b: ArrayLike<number>) =>
  Math.max(...Array.from(a, (v, k) => Math.abs(v - b[k])));
