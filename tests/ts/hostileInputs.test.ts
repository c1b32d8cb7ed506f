/**
 * Hostile but realistic input to the CLI and the library: each gets one clear line or error
 * that names the problem, never a stack trace, a TypeError from inside, or a silent default.
 */
import {
  chmodSync,
  existsSync,
  mkdirSync,
  mkdtempSync,
  readdirSync,
  readFileSync,
  statSync,
  writeFileSync,
} from 'node:fs';
import { tmpdir } from 'node:os';
import { join, relative } from 'node:path';
import { beforeAll, describe, expect, it } from 'vitest';
import { ManifestError } from '../../src/agent/manifest.ts';
import { AgentPool } from '../../src/agent/pool.ts';
import { fileProblem } from '../../src/cli/errors.ts';
import { joinNegativeNumbers } from '../../src/cli/main.ts';
import { MAX_FRAMES, clipPoses } from '../../src/data/clip.ts';
import { proceduralPoint, proceduralWave } from '../../src/data/procedural/generate.ts';
import { gestureToGlb } from '../../src/export/gltf.ts';
import { canonicalRig as rig } from '../../src/rig/index.ts';
import { binary, cli } from '../support/cliRun.ts';
import { clipsMissing, mixamo } from '../support/mixamoData.ts';
import { itNeeding, itPossible, permissionsIgnored } from '../support/skips.ts';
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
});

/** Every file and folder under `dir`, with each file's text: what a failed write must not change. */
function snapshot(dir: string): Record<string, string> {
  const out: Record<string, string> = {};
  for (const name of readdirSync(dir, { recursive: true }) as string[]) {
    const path = join(dir, name);
    out[name] = statSync(path).isDirectory() ? '(folder)' : readFileSync(path, 'utf8');
  }
  return out;
}
const leftovers = (dir: string) =>
  (readdirSync(dir, { recursive: true }) as string[]).filter((n) => /\.(tmp|old)-?\d*/.test(n));

describe('every output whole or not at all, and a failure named in words', () => {
  /** A folder of GLB files the importer reads as point clips a, b and c. */
  let points: string;
  beforeAll(async () => {
    points = join(mkdtempSync(join(tmpdir(), 'rlanimate-glb-')), 'point');
    mkdirSync(points);
    for (const [k, name] of ['a', 'b', 'c'].entries()) {
      const clip = proceduralPoint(rig, 11, k, k % 2 ? 'left' : 'right', [0.3 - 0.3 * k, 1.2, 1.8]);
      const glb = await gestureToGlb(rig, clipPoses(rig, clip), name);
      writeFileSync(join(points, `${name}.glb`), new Uint8Array(glb));
    }
  });
  const fileIn = (root: string) => {
    const file = join(root, 'a-file');
    writeFileSync(file, 'x');
    return file;
  };

  it('import --out under a file: names the file in the way, exit 2, writes nothing', async () => {
    const root = mkdtempSync(join(tmpdir(), 'rlanimate-import-blocked-'));
    const file = fileIn(root);
    const before = snapshot(root);
    const r = await cli('import', join(points, 'a.glb'), '--out', join(file, 'clips'));
    expect(r.status).toBe(2);
    expect(r.stderr).toBe(
      `rlanimate import: --out ${join(file, 'clips')}: ${file} is a file, not a folder; nothing was written\n`,
    );
    expect(snapshot(root)).toEqual(before);
  });

  it('import into a folder where one clip is to go but a folder is: DD as it was, no temporary files', async () => {
    const out = mkdtempSync(join(tmpdir(), 'rlanimate-import-dd-'));
    writeFileSync(join(out, 'import-report.json'), '{"earlier": "import"}\n');
    writeFileSync(join(out, 'a.json'), 'an earlier a');
    mkdirSync(join(out, 'b.json'));
    const before = snapshot(out);
    const r = await cli('import', points, '--out', out);
    expect(r.status).toBe(2);
    expect(r.stderr).toBe(
      `rlanimate import: --out ${out}: ${join(out, 'b.json')} is a folder, where a file was to be written or read; nothing was written\n`,
    );
    noStack(r.stderr);
    // a.json was replaced before b.json failed: the earlier a is back, and c never arrived.
    expect(snapshot(out)).toEqual(before);
    expect(leftovers(out)).toEqual([]);
  });

  it('import into a new folder, when a clip cannot be written, removes the folders it made', async () => {
    const root = mkdtempSync(join(tmpdir(), 'rlanimate-import-new-'));
    const out = join(root, 'new', 'clips');
    // A folder where the report is to go: found after every clip has been placed.
    mkdirSync(join(out, 'import-report.json'), { recursive: true });
    const r = await cli('import', points, '--out', out, '--json');
    expect(r.status).toBe(2);
    expect(r.stderr).toMatch(/import-report\.json is a folder, where a file was to be written/);
    expect(snapshot(root)).toEqual({
      new: '(folder)',
      [join('new', 'clips')]: '(folder)',
      [join('new', 'clips', 'import-report.json')]: '(folder)',
    });
    const elsewhere = join(root, 'made', 'for', 'it');
    writeFileSync(join(root, 'blocker'), 'x');
    const blocked = await cli('import', points, '--out', join(root, 'blocker', 'x'));
    expect(blocked.status).toBe(2);
    expect(existsSync(join(root, 'made'))).toBe(false);
    // And where it succeeds, the clips and the report, and nothing else.
    const ok = await cli('import', points, '--out', elsewhere, '--json');
    expect(ok.status, ok.stderr).toBe(0);
    expect(readdirSync(elsewhere).sort()).toEqual([
      'a.json',
      'b.json',
      'c.json',
      'import-report.json',
    ]);
    expect(JSON.parse(readFileSync(join(elsewhere, 'import-report.json'), 'utf8')).format).toBe(
      'rlanimate-import-report',
    );
  });

  itPossible(
    permissionsIgnored,
    'import into a read-only folder or one without permission: exit 2 in words, folder as it was',
    async () => {
      for (const mode of [0o500, 0o000]) {
        const root = mkdtempSync(join(tmpdir(), 'rlanimate-import-ro-'));
        const out = join(root, 'ro');
        mkdirSync(out);
        chmodSync(out, mode);
        const r = await cli('import', join(points, 'a.glb'), '--out', out);
        chmodSync(out, 0o700);
        expect(r.status, mode.toString(8)).toBe(2);
        expect(r.stderr).toMatch(/no permission; nothing was written/);
        noStack(r.stderr);
        expect(readdirSync(out)).toEqual([]);
      }
    },
  );

  it("dataset --out under a file names the user's path and the file, never a temporary one", async () => {
    const root = mkdtempSync(join(tmpdir(), 'rlanimate-ds-blocked-'));
    const file = fileIn(root);
    // As typed, relative to where the command runs.
    const out = join(relative(process.cwd(), file), 'ds');
    const r = await cli('dataset', '--source', 'procedural', '--out', out, '--no-contact-sheet');
    expect(r.status).toBe(2);
    expect(r.stderr).toBe(
      `rlanimate dataset: --out ${out}: ${relative(process.cwd(), file)} is a file, not a folder\n`,
    );
    expect(readdirSync(root)).toEqual(['a-file']);
    const deeper = join(file, 'more', 'ds');
    const d = await cli('dataset', '--source', 'procedural', '--out', deeper, '--no-contact-sheet');
    expect(d.stderr).toMatch(`--out ${deeper}: ${file} is a file, not a folder`);
    expect(readdirSync(root)).toEqual(['a-file']);
  });

  itPossible(
    permissionsIgnored,
    'dataset --out in a read-only folder names the path given, not the temporary folder',
    async () => {
      const root = mkdtempSync(join(tmpdir(), 'rlanimate-ds-ro-'));
      const ro = join(root, 'ro');
      mkdirSync(ro);
      chmodSync(ro, 0o500);
      const r = await cli('dataset', '--source', 'procedural', '--out', join(ro, 'ds'));
      chmodSync(ro, 0o700);
      expect(r.status).toBe(2);
      expect(r.stderr).toBe(
        `rlanimate dataset: --out ${join(ro, 'ds')}: ${join(ro, 'ds')} is not writable or readable by you (no permission)\n`,
      );
      expect(readdirSync(ro)).toEqual([]);
    },
  );

  it("names a writer's temporary sibling as the path it stands for", () => {
    const error = (code: string, syscall: string, path: string) =>
      Object.assign(new Error(code), { code, syscall, path });
    expect(fileProblem(error('EACCES', 'mkdir', '/x/ds.tmp-1234/clips'))).toBe(
      '/x/ds is not writable or readable by you (no permission)',
    );
    expect(fileProblem(error('ENOSPC', 'write', '/x/d.json.tmp-77'))).toBe(
      '/x/d.json cannot be written: the disk is full',
    );
    expect(fileProblem(error('EISDIR', 'rename', '/x/agent.json.old-9'))).toMatch(
      /^\/x\/agent\.json is a folder/,
    );
  });

  it('generate --out onto a folder: one line in words, exit 2, and no temporary file', () => {
    const gen = mkdtempSync(join(tmpdir(), 'rlanimate-gen-'));
    const out = join(gen, 'd.json');
    mkdirSync(out);
    const r = binary('generate', '--models', tinyDir, '--type', 'wave', '--out', out);
    expect(r.status).toBe(2);
    expect(r.stderr).toBe(
      `rlanimate generate: --out ${out}: ${out} is a folder, where a file was to be written or read\n`,
    );
    expect(readdirSync(gen)).toEqual(['d.json']);
    expect(readdirSync(out)).toEqual([]);
  }, 60_000);
});

describe('eval on what the project writes', () => {
  let dir: string;
  const clip = proceduralWave(rig, 13, 0, 'right', 0.5);
  const write = (name: string, data: unknown) => {
    const path = join(dir, name);
    writeFileSync(path, JSON.stringify(data));
    return path;
  };
  beforeAll(() => {
    dir = mkdtempSync(join(tmpdir(), 'rlanimate-eval-in-'));
  });

  it('reads an import folder, skipping its report with a note on stderr', async () => {
    const points = join(dir, 'point');
    mkdirSync(points);
    const point = proceduralPoint(rig, 13, 1, 'left', [0.6, 1.3, 1.8]);
    const glb = await gestureToGlb(rig, clipPoses(rig, point), 'p');
    writeFileSync(join(points, 'p.glb'), new Uint8Array(glb));
    const imported = join(dir, 'imported');
    expect((await cli('import', points, '--out', imported)).status).toBe(0);
    const r = await cli('eval', '--models', tinyDir, '--clips', imported, '--json');
    expect(r.status, r.stderr).toBe(0);
    expect(r.stderr).toBe(
      `rlanimate eval: --clips: skipped ${join(imported, 'import-report.json')} (rlanimate-import-report, not a clip)\n`,
    );
    expect(JSON.parse(r.stdout).perClip.map((c: { name: string }) => c.name)).toEqual(['p']);
  }, 120_000);

  it('refuses a clip longer than the runtime portrays, naming the file and the limit', async () => {
    const frames = Array.from({ length: MAX_FRAMES + 1 }, (_, t) => clip.rotations[t % 90]);
    const long = write('long.json', { ...clip, rotations: frames });
    const r = await cli('eval', '--models', tinyDir, '--clips', long);
    expect(r.status).toBe(2);
    expect(r.stderr).toBe(
      `rlanimate eval: ${long}: 3001 frames is more than the 3000 a gesture may have\n`,
    );
  });

  it.each([
    ['a zero', [0, 0, 0, 0], 'norm is 0'],
    ['a scaled', [2, 0, 0, 0], 'norm is 2'],
  ])(
    'refuses %s rotation at a later frame, naming the file, the joint and the frame',
    async (kind, q, norm) => {
      const j = rig.index('RightForeArm');
      const rotations = clip.rotations.map((f, t) =>
        t === 40 ? f.map((r, k) => (k === j ? q : r)) : f,
      );
      const bad = write(`${kind.replace(' ', '-')}.json`, { ...clip, rotations });
      const r = await cli('eval', '--models', tinyDir, '--clips', bad);
      expect(r.status).toBe(2);
      expect(r.stderr).toBe(
        `rlanimate eval: ${bad}: frame 40 joint ${j} (RightForeArm) is not a unit quaternion [w, x, y, z] (its ${norm})\n`,
      );
    },
  );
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

describe('a target on the body: one rule for the library and the CLI, turning or not', () => {
  // In front of the chest, 2 cm off it: inside the torso's capsule and its margin.
  const chest: [number, number, number] = [0, 0.35, 0.1];

  it('point() refuses it, naming the torso, with and without turn', async () => {
    const pool = await loadTiny();
    expect(() => pool.agents[0].point({ target: chest })).toThrow(/own torso \(within 5 cm/);
    // Turning, the turn's own rule (no direction to turn in) speaks first.
    expect(() => pool.agents[0].point({ target: chest, turn: true })).toThrow(/own (body|torso)/);
    // Just off the margin it points.
    expect(() => pool.agents[0].point({ target: [0, 0.35, 0.4] })).not.toThrow();
  });

  it('generate refuses it in one line, exit 2', async () => {
    const r = await cli(
      'generate',
      '--type',
      'point',
      `--target=${chest.join(',')}`,
      '--out',
      join(mkdtempSync(join(tmpdir(), 'rlanimate-body-')), 'p.json'),
    );
    expect(r.status).toBe(2);
    expect(r.stderr.trim().split('\n')).toHaveLength(1);
    expect(r.stderr).toMatch(/own torso \(within 5 cm of it\)/);
  });
});
