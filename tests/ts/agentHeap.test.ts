/**
 * A pool's step allocates nothing per agent in the pool, its batch and the stepper: what those
 * modules make per step (V8's sampling heap profiler, in a child process:
 * tests/support/stepHeap.ts) is the same at 256 agents as at 1, while a control that makes one
 * typed-array view per agent per step is seen at its size. onnxruntime-web's own bytes (each
 * call's output tensor) and the display layers' are measured beside them and printed.
 */
import { spawnSync } from 'node:child_process';
import { join } from 'node:path';
import { describe, expect, it } from 'vitest';
import { repoRoot } from '../support/helpers.ts';
import { tinyDir } from './tinyAgent.ts';

interface Bytes {
  step: number;
  layers: number;
  probe: number;
  onnxruntime: number;
  other: number;
  makers: Record<string, number>;
}
type Sized = { pool: Bytes; control: Bytes };

describe('heap growth per step', () => {
  it('at 256 agents, the pool, batch and stepper make no more per step than at 1 agent; a control making one view per agent is seen', () => {
    const r = spawnSync(
      process.execPath,
      ['--import', 'tsx', join(repoRoot, 'tests/support/stepHeap.ts'), tinyDir, '1,256', '120'],
      { encoding: 'utf8', timeout: 120_000, cwd: repoRoot },
    );
    expect(r.status, r.stderr).toBe(0);
    const out = JSON.parse(r.stdout.trim().split('\n').pop()!) as Record<'1' | '256', Sized>;
    const perAgent = (f: (s: Sized) => number) => (f(out['256']) - f(out['1'])) / 255;
    const pool = perAgent((s) => s.pool.step);
    const control = perAgent((s) => s.control.step + s.control.probe - s.pool.probe);
    console.log(
      `bytes per agent per step: pool, batch and stepper ${pool.toFixed(1)}, with the control ${control.toFixed(1)}; ` +
        `per step at 256 agents: those modules ${out['256'].pool.step}, display layers ${out['256'].pool.layers}, onnxruntime-web ${out['256'].pool.onnxruntime}`,
    );
    // A view is a JSTypedArray of some 100 bytes: the control must show it, and the pool's
    // modules stay well under one per agent (what is left is V8 boxing a fraction passed to a
    // function, 16 bytes a time, not anything the code makes).
    expect(control).toBeGreaterThan(90);
    expect(pool, JSON.stringify(out['256'].pool.makers)).toBeLessThan(Math.min(64, control * 0.4));
  }, 150_000);
});
