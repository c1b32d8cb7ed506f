/** The rlanimate CLI: bad input exits with 2 and one line naming the problem. */
import { spawnSync } from 'node:child_process';
import { mkdtempSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { describe, expect, it } from 'vitest';
import { repoRoot } from './helpers.ts';

const dir = mkdtempSync(join(tmpdir(), 'rlanimate-cli-'));
const file = (name: string, content: unknown) => {
  const p = join(dir, name);
  writeFileSync(p, typeof content === 'string' ? content : JSON.stringify(content));
  return p;
};
const cli = (...args: string[]) =>
  spawnSync('node', [join(repoRoot, 'bin/rlanimate.mjs'), ...args], { encoding: 'utf8' });

const seq = (frames: number, v = 0.5) =>
  Array.from({ length: frames }, (_, t) =>
    Array.from({ length: 10 }, (_, j) => [v + 0.01 * t, j * 0.1, 0.2]),
  );

describe('rlanimate metrics', () => {
  it('prints one JSON object', () => {
    const r = cli('metrics', '--gen', file('g.json', seq(20)), '--ref', file('r.json', seq(20)));
    expect(r.status).toBe(0);
    const out = JSON.parse(r.stdout);
    expect(Object.keys(out).sort()).toEqual(['jerk', 'score', 'smoothness']);
    expect([out.score, out.smoothness]).toEqual([100, 100]);
    expect(out.jerk).toBeCloseTo(0, 6); // a linear trajectory has no jerk
  });
  it('adds the pointing error with --target and --arm', () => {
    const r = cli(
      'metrics',
      '--gen',
      file('g.json', seq(20)),
      '--ref',
      file('r.json', seq(20)),
      '--target=1,0.4,2',
      '--arm',
      'left',
    );
    expect(r.status).toBe(0);
    expect(JSON.parse(r.stdout).pointingErrorDeg).toBeGreaterThan(0);
  });
  const nan = seq(20);
  nan[4][2][1] = Number.NaN;
  it.each([
    ['wrong shape', () => file('bad.json', [[[1, 2]]]), /frame 0 must hold 10 joints/],
    ['NaN', () => file('nan.json', JSON.stringify(nan).replace('null', 'NaN')), /not valid JSON/],
    ['null', () => file('null.json', nan), /frame 4 holds NaN, Infinity or a non-number/],
    [
      'Infinity',
      () => file('inf.json', JSON.stringify(seq(20)).replace('0.5', '1e999')),
      /NaN, Infinity/,
    ],
    ['empty file', () => file('empty.json', ''), /is empty/],
    ['empty sequence', () => file('zero.json', []), /at least 1 frames, got 0/],
    ['different lengths', () => file('short.json', seq(15)), /15 frames but ref has 20/],
    ['unreadable file', () => join(dir, 'missing.json'), /cannot read .*ENOENT/],
  ])('%s: exit 2 and one line', (_name, gen, message) => {
    const r = cli('metrics', '--gen', gen(), '--ref', file('r.json', seq(20)));
    expect(r.status).toBe(2);
    expect(r.stdout).toBe('');
    expect(r.stderr.trim().split('\n')).toHaveLength(1);
    expect(r.stderr).toMatch(message);
  });
  it('a bad --target or --arm is named', () => {
    const base = ['metrics', '--gen', file('g.json', seq(20)), '--ref', file('r.json', seq(20))];
    expect(cli(...base, '--target=1,2', '--arm', 'left').stderr).toMatch(
      /--target: expected three numbers/,
    );
    expect(cli(...base, '--target=1,2,3', '--arm', 'middle').stderr).toMatch(
      /--arm must be left or right/,
    );
    expect(cli(...base, '--target=1,2,3').status).toBe(2);
  });
});

describe('rlanimate fk', () => {
  it('prints the 42-number description', () => {
    const r = cli('fk', '--pose', file('pose.json', Array(45).fill(0.5)));
    expect(r.status).toBe(0);
    const d = JSON.parse(r.stdout) as number[];
    expect(d).toHaveLength(42);
    for (let e = 0; e < 4; e++)
      expect(Math.hypot(d[e * 3], d[e * 3 + 1], d[e * 3 + 2])).toBeCloseTo(1, 9);
  });
  it.each([
    ['short', Array(44).fill(0.5), /45 numbers, got 44/],
    ['outside [0, 1]', [...Array(44).fill(0.5), 1.5], /element 44 is 1.5, outside/],
    ['not numbers', [...Array(44).fill(0.5), 'a'], /element 44 is NaN, Infinity or not a number/],
  ])('%s: exit 2', (_n, pose, message) => {
    const r = cli('fk', '--pose', file('p.json', pose));
    expect(r.status).toBe(2);
    expect(r.stderr).toMatch(message);
  });
  it('an unknown command or option exits 2', () => {
    expect(cli('fly').status).toBe(2);
    expect(cli('fk', '--bogus').status).toBe(2);
  });
});

describe('rlanimate dataset, eval and bench', () => {
  const data = join(dir, 'ds');
  const tiny = join(repoRoot, 'tests/fixtures/agent-tiny');
  it('dataset writes the protocol and refuses to overwrite without --force', () => {
    const r = cli('dataset', '--source', 'procedural', '--out', data, '--seed', '3');
    expect(r.status).toBe(0);
    expect(JSON.parse(r.stdout).counts['test.point.left']).toBe(3);
    const again = cli('dataset', '--source', 'procedural', '--out', data);
    expect(again.status).toBe(2);
    expect(again.stderr).toMatch(/already exists; pass --force/);
    expect(cli('dataset', '--source', 'elsewhere', '--out', data).stderr).toMatch(
      /--source elsewhere: no such folder \(or use 'procedural'\)/,
    );
    // It also draws two contact sheets through Python: seconds alone, far more on a busy machine.
  }, 180_000);
  it('eval scores every clip, gives means per behaviour, and names the clips it cannot evaluate', () => {
    const bad = file('bad-clip.json', { format: 'rlanimate-clip', version: 1 });
    const r = cli('eval', '--models', tiny, '--clips', data, '--clips', bad, '--json');
    expect(r.status).toBe(0);
    const out = JSON.parse(r.stdout);
    expect(out.clips).toHaveLength(10);
    expect(Object.keys(out.means).sort()).toEqual(['both', 'point', 'wave']);
    expect(
      out.clips.every((c: any) => Number.isFinite(c.score) && Number.isFinite(c.smoothness)),
    ).toBe(true);
    expect(out.skipped).toHaveLength(1);
    expect(out.skipped[0].file).toBe(bad);
  });
  it('eval with a model folder that is not one exits 2', () => {
    const r = cli('eval', '--models', dir, '--clips', data);
    expect(r.status).toBe(2);
    expect(r.stderr).toMatch(/agent.json/);
  });
  it('bench prints medians and p99s for 1, 8 and 64 agents, the binding, the mixer baseline and a crowd', () => {
    const r = cli('bench', '--models', tiny, '--runs', '10', '--json');
    expect(r.status).toBe(0);
    const out = JSON.parse(r.stdout);
    expect(Object.keys(out.agentStep)).toEqual(['1', '8', '64']);
    expect(Object.keys(out.modelCall)).toEqual(['1', '8', '64']);
    for (const t of [
      ...Object.values(out.agentStep),
      ...Object.values(out.modelCall),
      out.binding,
      out.mixerFrame,
      out.learnedFrame,
      out.crowd.learnedFrame,
      out.crowd.mixerFrame,
    ] as any[]) {
      expect(t.median).toBeGreaterThan(0);
      expect(t.p99).toBeGreaterThanOrEqual(t.median);
    }
    expect(out.machine).toMatch(/x\d+/);
    // 64 mixers cost more per frame than one; the crowd ratio is its own two medians.
    expect(out.crowd.characters).toBe(64);
    expect(out.crowd.mixerFrame.median).toBeGreaterThan(out.mixerFrame.median);
    expect(out.crowd.ratioLearnedToMixer).toBeCloseTo(
      out.crowd.learnedFrame.median / out.crowd.mixerFrame.median,
      9,
    );
  }, 60_000);
});
