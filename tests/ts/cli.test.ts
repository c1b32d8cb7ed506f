/** The rlanimate CLI: bad input exits with 2 and one line naming the problem. */
import { copyFileSync, mkdtempSync, readdirSync, readFileSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { describe, expect, it } from 'vitest';
import { FOREARM_RADIUS_M, TORSO_RADIUS_M } from '../../src/metrics/penetration.ts';
import { binary, cli } from '../support/cliRun.ts';
import { loadFixture, repoRoot } from '../support/helpers.ts';

const dir = mkdtempSync(join(tmpdir(), 'rlanimate-cli-'));
const file = (name: string, content: unknown) => {
  const p = join(dir, name);
  writeFileSync(p, typeof content === 'string' ? content : JSON.stringify(content));
  return p;
};
/** The tiny fixture agent, copied with its manifest claiming another rig. */
function otherRig(): string {
  const out = mkdtempSync(join(tmpdir(), 'rlanimate-other-rig-'));
  const from = join(repoRoot, 'tests/fixtures/agent-tiny');
  for (const f of readdirSync(from)) copyFileSync(join(from, f), join(out, f));
  const manifest = JSON.parse(readFileSync(join(out, 'agent.json'), 'utf8'));
  writeFileSync(
    join(out, 'agent.json'),
    JSON.stringify({ ...manifest, rigSha256: '0'.repeat(64) }),
  );
  return out;
}

/** The median, written here rather than imported so the eval's summary is checked against it. */
const median = (xs: number[]) => {
  const s = [...xs].sort((a, b) => a - b);
  return (s[Math.floor((s.length - 1) / 2)] + s[Math.ceil((s.length - 1) / 2)]) / 2;
};
const seq = (frames: number, v = 0.5) =>
  Array.from({ length: frames }, (_, t) =>
    Array.from({ length: 10 }, (_, j) => [v + 0.01 * t, j * 0.1, 0.2]),
  );

describe('rlanimate metrics', () => {
  it('prints one JSON object', async () => {
    const r = await cli(
      'metrics',
      '--gen',
      file('g.json', seq(20)),
      '--ref',
      file('r.json', seq(20)),
    );
    expect(r.status).toBe(0);
    const out = JSON.parse(r.stdout);
    expect(Object.keys(out).sort()).toEqual([
      'jerk',
      'maxJointStepAt',
      'maxJointStepM',
      'meanJointErrorCm',
      'score',
      'scoreWithoutPenalty',
      'smoothness',
      'torsoPenetrationAt',
      'torsoPenetrationM',
    ]);
    expect([out.score, out.smoothness, out.scoreWithoutPenalty, out.meanJointErrorCm]).toEqual([
      100, 100, 100, 0,
    ]);
    expect(out.jerk).toBeCloseTo(0, 6); // a linear trajectory has no jerk
    expect(out.maxJointStepM).toBeCloseTo(0.01, 9); // every joint moves 1 cm a frame
    expect(out.maxJointStepAt.frame).toBeGreaterThanOrEqual(1);
    expect(out.maxJointStepAt.joint).toMatch(
      /^(Left|Right)(Shoulder|Arm|ForeArm|Hand|HandIndex1)$/,
    );
    // The joints lie on one line, and the torso's top (the collars' midpoint, y = 0.25) on the
    // left forearm (y 0.2 to 0.3): the capsules overlap by the sum of their radii.
    expect(out.torsoPenetrationM).toBeCloseTo(TORSO_RADIUS_M + FOREARM_RADIUS_M, 9);
    expect(out.torsoPenetrationAt).toMatchObject({ arm: 'left', limb: 'forearm' });
  });
  const fx = loadFixture('metrics.json');
  const finger = (fx.finger as any[]).find((c) => c.hold !== undefined);
  it("adds both sequences' wave swings with --arm", async () => {
    const wave = (fx.swings as any[]).find((c) => c.name === 'three swings of 40 degrees');
    const still = wave.positions.map(() => wave.positions[0]); // the arm hanging throughout
    const r = await cli(
      'metrics',
      '--gen',
      file('wave.json', wave.positions),
      '--ref',
      file('still.json', still),
      '--arm',
      wave.arm,
    );
    expect(r.status).toBe(0);
    const { gen, ref } = JSON.parse(r.stdout).waveSwings;
    expect([gen.reversals, gen.raisedFrames]).toEqual([6, 61]);
    expect(gen.amplitudeDeg).toBeCloseTo(40, 9);
    expect(ref).toEqual({ reversals: 0, amplitudeDeg: 0, raisedFrames: 0 });
  });
  it('adds the finger error with --target and --tips', async () => {
    const x = file('point.json', finger.positions);
    const target = `--target=${finger.target.join(',')}`;
    const tips = file('tips.json', finger.tips);
    const r = await cli(
      'metrics',
      '--gen',
      x,
      '--ref',
      x,
      '--arm',
      'right',
      target,
      '--tips',
      tips,
    );
    expect(r.status).toBe(0);
    const out = JSON.parse(r.stdout);
    expect(out.fingerErrorDeg).toBeCloseTo(finger.known, 9); // 5 degrees off the finger
  });
  it.each([
    [
      'tips without a target',
      () => ['--tips', file('tips.json', finger.tips)],
      /--tips needs --target/,
    ],
    ['a target without tips', () => ['--target=1,0,1'], /--target needs --tips/],
    [
      'tips of the wrong shape',
      () => ['--target=1,0,1', '--tips', file('bad-tips.json', finger.positions)],
      /tips: frame 0 must hold 2 fingertips/,
    ],
    [
      'tips of another length',
      () => ['--target=1,0,1', '--tips', file('short-tips.json', finger.tips.slice(0, 3))],
      /positions have 48 frames but tips has 3/,
    ],
  ])('%s: exit 2 and one line', async (_name, args, message) => {
    const x = file('point.json', finger.positions);
    const r = await cli('metrics', '--gen', x, '--ref', x, '--arm', 'right', ...args());
    expect(r.status).toBe(2);
    expect(r.stdout).toBe('');
    expect(r.stderr.trim().split('\n')).toHaveLength(1);
    expect(r.stderr).toMatch(message);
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
  ])('%s: exit 2 and one line', async (_name, gen, message) => {
    const r = await cli('metrics', '--gen', gen(), '--ref', file('r.json', seq(20)));
    expect(r.status).toBe(2);
    expect(r.stdout).toBe('');
    expect(r.stderr.trim().split('\n')).toHaveLength(1);
    expect(r.stderr).toMatch(message);
  });
  it('a bad --target or --arm is named', async () => {
    const tips = seq(20).map((frame) => [frame[4], frame[9]].map(([x, y, z]) => [x, y - 0.09, z]));
    const base = [
      ...['metrics', '--gen', file('g.json', seq(20)), '--ref', file('r.json', seq(20))],
      ...['--tips', file('tips20.json', tips)],
    ];
    expect((await cli(...base, '--target=1,2', '--arm', 'left')).stderr).toMatch(
      /--target: expected three numbers/,
    );
    expect((await cli(...base, '--target=1,2,3', '--arm', 'middle')).stderr).toMatch(
      /--arm must be left or right/,
    );
    expect((await cli(...base, '--target=1,2,3')).stderr).toMatch(/--target needs --arm/);
  });
});

describe('rlanimate fk', () => {
  it('prints the 42-number description', async () => {
    const r = await cli('fk', '--pose', file('pose.json', Array(45).fill(0.5)));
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
  ])('%s: exit 2', async (_n, pose, message) => {
    const r = await cli('fk', '--pose', file('p.json', pose));
    expect(r.status).toBe(2);
    expect(r.stderr).toMatch(message);
  });
  it('the binary exits 2 on an unknown command or option, and 0 with its usage on --help', () => {
    expect(binary('fly').status).toBe(2);
    expect(binary('fk', '--bogus').status).toBe(2);
    const help = binary('--help');
    expect(help.status).toBe(0);
    expect(help.stdout).toMatch(/^usage:\n {2}rlanimate metrics /);
  });
});

describe('rlanimate dataset, eval and bench', () => {
  const data = join(dir, 'ds');
  const tiny = join(repoRoot, 'tests/fixtures/agent-tiny');
  it('dataset writes the protocol and refuses to overwrite without --force', async () => {
    const r = await cli('dataset', '--source', 'procedural', '--out', data, '--seed', '3');
    expect(r.status).toBe(0);
    expect(JSON.parse(r.stdout).counts['test.point.left']).toBe(3);
    const again = await cli('dataset', '--source', 'procedural', '--out', data);
    expect(again.status).toBe(2);
    expect(again.stderr).toMatch(/already exists; pass --force/);
    expect((await cli('dataset', '--source', 'elsewhere', '--out', data)).stderr).toMatch(
      /--source elsewhere: no such folder \(or use 'procedural'\)/,
    );
    // And the contact sheets of both splits, drawn through Python: PNGs of a dozen clips each.
    const sheets = JSON.parse(r.stdout).contactSheet;
    expect(sheets).toEqual([join(data, 'contact-sheet.png'), join(data, 'contact-sheet-test.png')]);
    for (const sheet of sheets) {
      const png = readFileSync(sheet);
      expect(png.subarray(1, 4).toString('latin1'), sheet).toBe('PNG');
      // Width and height from the IHDR chunk: four views across, a row per clip.
      expect([png.readUInt32BE(16), png.readUInt32BE(20) > 1000], sheet).toEqual([720, true]);
    }
  }, 180_000);
  it('eval --baselines --json portrays every clip of the split, with means per portrayal and behaviour', async () => {
    const r = await cli('eval', '--models', tiny, '--clips', data, '--baselines', '--json');
    expect(r.status, r.stderr).toBe(0);
    const out = JSON.parse(r.stdout);
    expect(out.split).toBe('test');
    expect(out.command).toBe(
      `npx rlanimate eval --models ${tiny} --clips ${data} --baselines --json`,
    );
    expect([out.models, out.clips]).toEqual([tiny, [data]]);
    // Procedural clips are of no style of the tiny agent: each is also portrayed in a fitted style.
    expect(out.portrayals).toEqual([
      'agent',
      'agent, style fitted to the clip',
      'nearest training clip',
      'nearest clip re-aimed',
      'procedural generator',
      'first frame held',
      'best training clip',
    ]);
    expect(out.perClip).toHaveLength(10);
    expect(out.perClip.map((c: any) => c.name).slice(0, 2)).toEqual([
      'point-left-100',
      'point-right-101',
    ]);
    for (const c of out.perClip) {
      expect(Object.keys(c.results)).toEqual(out.portrayals);
      const r = c.results;
      expect(r['best training clip'].score).toBeGreaterThanOrEqual(
        r['nearest training clip'].score,
      );
      // A point's finger error is an angle; a wave has swings instead, and its clip does swing.
      if (c.type === 'point') {
        expect(r.agent.fingerErrorDeg).toBeGreaterThan(0);
        expect(r.agent.fingerErrorDeg).toBeLessThanOrEqual(180);
        expect(r.agent.swings).toBeUndefined();
      } else {
        expect(r.agent.fingerErrorDeg).toBeUndefined();
        expect(r.agent.swings.reference.reversals).toBeGreaterThan(0);
      }
    }
    // The means agree with the clips' own numbers.
    const agentOf = (type: string) =>
      out.perClip.filter((c: any) => c.type === type).map((c: any) => c.results.agent);
    expect(out.means.agent.point.fingerErrorDegMedian).toBeCloseTo(
      median(agentOf('point').map((a: any) => a.fingerErrorDeg)),
      9,
    );
    expect(out.means.agent.wave.swingReversalsMin).toBe(
      Math.min(...agentOf('wave').map((a: any) => a.swings.reversals)),
    );
    expect([out.means.agent.point.clips, out.means.agent.wave.clips]).toEqual([6, 4]);
    for (const p of out.portrayals)
      expect(Object.keys(out.means[p])).toEqual(['wave', 'point', 'both']);
    const point = out.means['nearest training clip'].point;
    expect(point.clips).toBe(6);
    expect(point.fingerErrorDegMedian).toBeGreaterThan(0);
    expect(point.swingReversalsMin).toBeUndefined();
    expect(out.means['first frame held'].wave.swingReversalsMin).toBe(0); // a held frame never swings
  }, 120_000);
  it('eval prints a table per behaviour, then a block per clip', async () => {
    const r = await cli('eval', '--models', tiny, '--clips', data, '--split', 'seen');
    expect(r.status, r.stderr).toBe(0);
    const lines = r.stdout.trim().split('\n');
    expect(lines.filter((l) => ['wave', 'point', 'both'].includes(l))).toEqual([
      'wave',
      'point',
      'both',
    ]);
    expect(lines[1]).toMatch(/^portrayal\s+clips\s+score\s+no penalty\s+joint cm/);
    expect(lines.filter((l) => /^(point|wave)-(left|right)-\d{3} {2}/.test(l))).toHaveLength(10);
    expect(r.stdout).toMatch(/^ {2}agent\s+score\s+-?\d+\.\d\d/m);
  }, 120_000);
  it.each([
    [
      'a missing dataset',
      () => ['--clips', join(dir, 'nowhere')],
      /--clips: .*nowhere does not exist/,
    ],
    [
      'a malformed clip file',
      () => [
        '--clips',
        data,
        '--clips',
        file('bad-clip.json', { format: 'rlanimate-clip', version: 1 }),
      ],
      /bad-clip\.json: made for another rig/,
    ],
    [
      'a clip file that is not JSON',
      () => ['--clips', file('broken.json', '{"format": ')],
      /broken\.json is not valid JSON/,
    ],
    [
      'an unknown split',
      () => ['--clips', data, '--split', 'held'],
      /--split must be test, seen, train or all, not 'held'/,
    ],
    [
      'baselines without training clips',
      () => ['--clips', join(data, 'clips', 'point-left-100.json'), '--baselines'],
      /--baselines needs the training clips/,
    ],
    [
      'models of another rig',
      () => ['--clips', data, '--models', otherRig()],
      /agent\.json: trained for rig 000000000000/,
    ],
  ])('eval with %s exits 2 and names it', async (_name, args, message) => {
    const r = await cli('eval', '--models', tiny, ...args());
    expect(r.status).toBe(2);
    expect(r.stdout).toBe('');
    expect(r.stderr.trim().split('\n')).toHaveLength(1);
    expect(r.stderr).toMatch(message);
  });
  it('eval with a model folder that is not one exits 2', async () => {
    const r = await cli('eval', '--models', dir, '--clips', data);
    expect(r.status).toBe(2);
    expect(r.stderr).toMatch(/agent.json/);
  });
  it('bench prints medians and p99s for 1, 8 and 64 agents, the binding, the mixer baseline and a crowd', async () => {
    const r = await cli('bench', '--models', tiny, '--runs', '10', '--json');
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
