/**
 * Hostile but realistic input to the CLI and the library: each gets one clear line or error
 * that names the problem, never a stack trace, a TypeError from inside, or a silent default.
 */
import {
  mkdtempSync,
  readFileSync,
  writeFileSync,
  chmodSync,
  mkdirSync,
  readdirSync,
} from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { describe, expect, it } from 'vitest';
import { ManifestError } from '../../src/agent/manifest.ts';
import { AgentPool } from '../../src/agent/pool.ts';
import { joinNegativeNumbers } from '../../src/cli/main.ts';
import { canonicalRig as rig } from '../../src/rig/index.ts';
import { cli } from '../support/cliRun.ts';
import { clipsMissing, mixamo } from '../support/mixamoData.ts';
import { itNeeding } from '../support/skips.ts';
import { editedReader, loadTiny, tinyDir } from './tinyAgent.ts';

const commands = [
  'metrics',
  'fk',
  'dataset',
  'eval',
  'probe',
  'bench',
  'generate',
  'import',
  'fuzz',
];
const noStack = (text: string) => expect(text).not.toMatch(/\n\s+at |TypeError|Cannot read/);

describe('the CLI', () => {
  it.each(commands)('%s --help and -h print the usage and exit 0', async (name) => {
    for (const flag of ['--help', '-h']) {
      const r = await cli(name, flag);
      expect(r.status, `${name} ${flag}`).toBe(0);
      expect(r.stdout).toMatch(new RegExp(`^usage: rlanimate ${name}`));
      expect(r.stderr).toBe('');
    }
  });

  it('takes a negative number after a space as the option value', () => {
    expect(joinNegativeNumbers(['--exaggeration', '-1', '--type', 'wave'])).toEqual([
      '--exaggeration=-1',
      '--type',
      'wave',
    ]);
    expect(joinNegativeNumbers(['--json', '--seed', '3'])).toEqual(['--json', '--seed', '3']);
  });

  it('refuses an empty number instead of reading it as 0', async () => {
    const out = join(mkdtempSync(join(tmpdir(), 'rlanimate-empty-')), 'x.json');
    const r = await cli(
      'generate',
      '--models',
      tinyDir,
      '--type',
      'wave',
      '--exaggeration=',
      '--out',
      out,
    );
    expect(r.status).toBe(2);
    expect(r.stderr).toMatch(/exaggeration/);
    noStack(r.stderr);
    const negative = await cli(
      'generate',
      '--models',
      tinyDir,
      '--type',
      'wave',
      '--exaggeration',
      '-1',
      '--out',
      out,
    );
    expect(negative.status).toBe(2);
    expect(negative.stderr).toMatch(/exaggeration must be a number in \[0, 1\], not -1/);
  });

  it('bounds probe --targets and says the bound', async () => {
    const r = await cli('probe', '--models', tinyDir, '--targets', '100000000');
    expect(r.status).toBe(2);
    expect(r.stderr).toContain('--targets must be an integer from 1 to 100000');
  });

  it('reports an agent.json without training, fps or a sha256 by field, with no stack', async () => {
    const broken = (edit: (m: any) => void) => {
      const dir = mkdtempSync(join(tmpdir(), 'rlanimate-manifest-'));
      for (const f of readdirSync(tinyDir))
        writeFileSync(join(dir, f), readFileSync(join(tinyDir, f)));
      const m = JSON.parse(readFileSync(join(dir, 'agent.json'), 'utf8'));
      edit(m);
      writeFileSync(join(dir, 'agent.json'), JSON.stringify(m));
      return dir;
    };
    const cases: [(m: any) => void, RegExp][] = [
      [(m) => delete m.training, /training is missing/],
      [(m) => delete m.models.step.sha256, /models\.step\.sha256/],
      [(m) => (m.formatVersion = '2'), /formatVersion must be a number/],
      [(m) => (m.fps = 60), /fps is 60, but the models were trained at the rig's 30/],
    ];
    for (const [edit, want] of cases)
      for (const command of [['probe'], ['bench']]) {
        const r = await cli(...command, '--models', broken(edit), '--json');
        expect(r.status, `${command} ${want}`).toBe(2);
        expect(r.stderr).toMatch(want);
        noStack(r.stderr);
      }
  });

  it('names a read-only or blocked output folder in words, with no stack', async () => {
    const root = mkdtempSync(join(tmpdir(), 'rlanimate-ro-'));
    const file = join(root, 'a-file');
    writeFileSync(file, 'x');
    const r = await cli('dataset', '--source', 'procedural', '--out', join(file, 'ds'));
    expect(r.status).toBe(2);
    expect(r.stderr).toMatch(/not a folder|does not exist/);
    noStack(r.stderr);
    const ro = join(root, 'ro');
    mkdirSync(ro);
    chmodSync(ro, 0o500);
    if (process.getuid?.() !== 0) {
      const denied = await cli('dataset', '--source', 'procedural', '--out', join(ro, 'ds'));
      expect(denied.status).toBe(2);
      expect(denied.stderr).toMatch(/no permission|read-only/);
    }
  });
});

describe('the importer on what is not one gesture', () => {
  itNeeding(
    clipsMissing,
    'refuses a character file of several animations, naming them; imports the one named',
    async () => {
      const out = mkdtempSync(join(tmpdir(), 'rlanimate-character-'));
      const xbot = join(mixamo, 'characters', 'xbot-002f8d26.glb');
      const r = await cli('import', xbot, '--out', out, '--json');
      expect(r.status).toBe(1);
      const report = JSON.parse(r.stdout);
      expect(report.imported).toEqual([]);
      expect(report.rejected[0].reason).toContain(
        'the file holds 5 animations (agree, headShake, idle, run, walk): choose one with --animation NAME',
      );
      const named = await cli('import', xbot, '--animation', 'agree', '--out', out, '--json');
      const agree = JSON.parse(named.stdout).imported[0];
      // A nod moves no hand: not a gesture, whatever the motion's label.
      expect(agree.flags.map((f: { code: string }) => f.code)).toEqual(['not-a-gesture']);
      const missing = await cli('import', xbot, '--animation', 'wave', '--out', out, '--json');
      expect(JSON.parse(missing.stdout).rejected[0].reason).toContain("no animation named 'wave'");
    },
    60_000,
  );

  itNeeding(
    clipsMissing,
    'flags an idle not-a-gesture, with or without --type point',
    async () => {
      const idle = join(mixamo, 'idle', 'breathing-idle-431fc725.fbx');
      for (const args of [[], ['--type', 'point']]) {
        const out = mkdtempSync(join(tmpdir(), 'rlanimate-idle-'));
        const r = await cli('import', idle, ...args, '--out', out, '--json');
        const report = JSON.parse(r.stdout);
        const codes = report.imported[0].flags.map((f: { code: string }) => f.code);
        expect(codes, args.join(' ')).toContain('not-a-gesture');
        expect(report.imported[0].flags[0].reason).toMatch(/no hand leaves its starting pose/);
      }
    },
    60_000,
  );
});

describe('the manifest, checked as a whole at load', () => {
  const fields: [string, (m: any) => void, RegExp][] = [
    ['fps', (m) => delete m.fps, /fps must be a number/],
    ['fps 60', (m) => (m.fps = 60), /fps is 60/],
    [
      'formatVersion "2"',
      (m) => (m.formatVersion = '2'),
      /formatVersion must be a number \(2\), not string "2"/,
    ],
    ['training', (m) => delete m.training, /training is missing/],
    [
      'training.meanFrames.point',
      (m) => (m.training.meanFrames = { point: 'x' }),
      /training\.meanFrames\.point/,
    ],
    ['models', (m) => delete m.models, /models is missing/],
    ['models.step.sha256', (m) => delete m.models.step.sha256, /models\.step\.sha256 must be/],
    [
      'models.portrayal.sha256',
      (m) => (m.models.portrayal.sha256 = 'abc'),
      /models\.portrayal\.sha256/,
    ],
    [
      'models.step.inputs',
      (m) => delete m.models.step.inputs,
      /models\.step\.inputs must be a list/,
    ],
    ['sizes', (m) => delete m.sizes, /sizes must be/],
    ['codec', (m) => delete m.codec, /codec must list/],
    ['condition', (m) => delete m.condition, /condition\.layout is missing/],
    ['restPose', (m) => delete m.restPose, /restPose must hold/],
    ['styles', (m) => delete m.styles, /styles is missing/],
    ['defaultStyles', (m) => delete m.defaultStyles, /defaultStyles is missing/],
    ['posteriorInput', (m) => delete m.posteriorInput, /posteriorInput/],
    ['rigSha256', (m) => delete m.rigSha256, /trained for rig/],
  ];
  it.each(fields)(
    'without %s: a ManifestError naming agent.json and the field',
    async (_, edit, want) => {
      const load = AgentPool.load(editedReader(edit), rig);
      await expect(load).rejects.toThrow(ManifestError);
      await expect(AgentPool.load(editedReader(edit), rig)).rejects.toThrow(/^agent\.json: /);
      await expect(AgentPool.load(editedReader(edit), rig)).rejects.toThrow(want);
    },
  );
});

describe('the library', () => {
  it('point() and wave() without options, or with the wrong type, name the parameter', async () => {
    const pool = await loadTiny();
    const agent = pool.agents[0];
    for (const bad of [undefined, null, 3, 'x', [1, 2, 3]]) {
      expect(() => agent.point(bad as any)).toThrow(
        /^point: options must be an object such as \{ target: \[x, y, z\] \}/,
      );
      expect(() => agent.wave(bad as any)).toThrow(/^wave: options must be an object/);
    }
    expect(() => agent.point({} as any)).toThrow(
      'point: target must be three finite numbers, not undefined',
    );
  });

  it('prints non-finite numbers as NaN and Infinity, not null', async () => {
    const pool = await loadTiny();
    const agent = pool.agents[0];
    expect(() => agent.point({ target: [NaN, 0, 1] })).toThrow('not [NaN, 0, 1]');
    expect(() => agent.point({ target: [Infinity, 0, 1] })).toThrow('not [Infinity, 0, 1]');
    expect(() => agent.point({ target: ['1', 0, 1] as any })).toThrow('not ["1", 0, 1]');
  });
});
