/**
 * The npm package as an application gets it: `npm pack` (of dist/lib, which scripts/test.sh
 * builds first), installed offline into an empty Vite project (vite, three, onnxruntime-web and
 * @types/three linked from this repository's node_modules; no tsx), built with Vite, and run in
 * Node from there, outside the repository: the default agent points, the built command line
 * finds it, and an embedding type-checks against the installed declarations with TypeScript 5.0
 * and the repository's own. Then the built modules' imports.
 */
import { spawnSync, type SpawnSyncReturns } from 'node:child_process';
import {
  cpSync,
  existsSync,
  mkdtempSync,
  readFileSync,
  readdirSync,
  rmSync,
  writeFileSync,
} from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import { preview } from 'vite';
import { chromiumMissing, closePreview, launchChromium } from '../support/chromium.ts';
import { repoRoot } from '../support/helpers.ts';
import { itNeeding } from '../support/skips.ts';
import { clickAndMeasure, openGuidePage, stageGuidePage } from '../support/completePage.ts';
import { fileMissing, mixamo } from '../support/mixamoData.ts';

const lib = join(repoRoot, 'dist/lib');
const missingChromium = chromiumMissing();
const work = mkdtempSync(join(tmpdir(), 'rlanimate-package-'));
const app = join(work, 'app');
/** The guide's page's character: Mixamo's X Bot, read from the shared data by path. */
const XBOT = join(mixamo, 'characters/xbot-002f8d26.glb');
const COLD_LOADS = 5;
/** Where the guide's page is clicked: points on its click plane, 1.5 m in front of the character. */
const GUIDE_CLICKS: [number, number, number][] = [
  [0.6, 1.4, 1.5],
  [-0.6, 1.2, 1.5],
  [0.3, 0.8, 1.5],
  [-0.3, 1.7, 1.5],
];
/** What the application installs beside the package, from this repository. */
const LINKED = ['vite', 'three', 'onnxruntime-web', '@types/three'];
/** The packed package's most, gzipped: the default agent is 0.71 MB of it. */
const MAX_PACKED_BYTES = 1e6;
/**
 * The files that do something on import (sideEffects): the worker's two modules, built and
 * (for the repository's own demo build) their sources.
 */
const SIDE_EFFECTS = [
  './dist/lib/modelsWorker.js',
  './dist/lib/worker.js',
  './src/worker.ts',
  './src/agent/inferenceWorker.ts',
];
/** The oldest TypeScript the declarations are for, and this repository's own. */
const TYPESCRIPTS = ['typescript-5.0', 'typescript'];

interface Packed {
  filename: string;
  size: number;
  unpackedSize: number;
  entryCount: number;
  files: { path: string }[];
}

const run = (command: string, args: string[], cwd = app) =>
  spawnSync(command, args, { cwd, encoding: 'utf8' });
const expectOk = (r: SpawnSyncReturns<string>) => expect(r.status, r.stderr + r.stdout).toBe(0);
const cli = (...args: string[]) =>
  run('node', ['node_modules/rlanimate/bin/rlanimate.mjs', ...args]);

describe('the packed package, installed into an empty Vite project', () => {
  let packed: Packed;
  beforeAll(() => {
    expect(existsSync(join(lib, 'rlanimate.js')), `${lib} (run npm run build:lib)`).toBe(true);
    const pack = run('npm', ['pack', '--json', '--pack-destination', work], repoRoot);
    expectOk(pack);
    packed = (JSON.parse(pack.stdout) as Packed[])[0];
    cpSync(join(repoRoot, 'tests/package/app'), app, { recursive: true });
    writeFileSync(
      join(app, 'package.json'),
      JSON.stringify({ name: 'rlanimate-app', private: true, type: 'module' }),
    );
    // --ignore-scripts: a linked folder's own build scripts are not the application's to run.
    expectOk(
      run('npm', [
        'install',
        '--offline',
        '--ignore-scripts',
        '--no-audit',
        '--no-fund',
        join(work, packed.filename),
        ...LINKED.map((p) => join(repoRoot, 'node_modules', p)),
      ]),
    );
    expectOk(run('node', ['node_modules/vite/bin/vite.js', 'build', '--logLevel', 'warn']));
    expectOk(
      run('node', ['node_modules/vite/bin/vite.js', 'build', 'plain', '--logLevel', 'warn']),
    );
  }, 240_000);
  afterAll(() => rmSync(work, { recursive: true, force: true }));

  it('holds the library, the built command line and the default agent (agent.json, step.onnx): no sources, source maps or demo build, at most 1 MB', () => {
    const files = packed.files.map((f) => f.path);
    console.log(
      `npm pack: ${(packed.size / 1e6).toFixed(2)} MB packed, ${(packed.unpackedSize / 1e6).toFixed(2)} MB unpacked, ${packed.entryCount} files`,
    );
    for (const f of [
      'dist/lib/rlanimate.js',
      'dist/lib/tools.js',
      'dist/lib/node.js',
      'dist/lib/modelsWorker.js',
      'dist/lib/worker.js',
      'dist/lib/cli.js',
      'bin/rlanimate.mjs',
    ])
      expect(files).toContain(f);
    expect(files.filter((f) => f.startsWith('public/'))).toEqual([
      'public/models/agent.json',
      'public/models/step.onnx',
    ]);
    expect(files.filter((f) => /^(src|web|dist\/web)\/|\.(ts|map|wasm)$/.test(f))).toEqual(
      files.filter((f) => f.endsWith('.d.ts')),
    );
    expect(packed.size).toBeLessThanOrEqual(MAX_PACKED_BYTES);
    // What the build bundles (fflate's inflate) ships with its licence.
    const licences = readFileSync(
      join(app, 'node_modules/rlanimate/dist/lib/THIRD-PARTY-LICENSES.txt'),
      'utf8',
    );
    expect(licences).toMatch(/^fflate [\d.]+ \(MIT\)\n\nMIT License\n/);
  });

  it("its package.json: the two peers and no dependency, sideEffects on the worker's modules alone, and every export with types, import and default", () => {
    const meta = JSON.parse(readFileSync(join(app, 'node_modules/rlanimate/package.json'), 'utf8'));
    expect(meta.dependencies ?? {}).toEqual({});
    expect(Object.keys(meta.peerDependencies).sort()).toEqual(['onnxruntime-web', 'three']);
    expect(meta.sideEffects).toEqual(SIDE_EFFECTS);
    for (const f of SIDE_EFFECTS.filter((f) => f.startsWith('./dist/')))
      expect(packed.files.map((p) => `./${p.path}`)).toContain(f);
    const entries = Object.entries(meta.exports as Record<string, unknown>);
    expect(entries.map(([k]) => k)).toEqual([
      '.',
      './node',
      './tools',
      './worker',
      './rig/canonical-rig.json',
      './package.json',
    ]);
    for (const [entry, target] of entries.filter(([, t]) => typeof t !== 'string')) {
      const conditions = target as Record<string, string>;
      expect(Object.keys(conditions), entry).toEqual(['types', 'import', 'default']);
      for (const file of Object.values(conditions))
        expect(existsSync(join(app, 'node_modules/rlanimate', file)), `${entry}: ${file}`).toBe(
          true,
        );
    }
  });

  it("an application that never imports 'rlanimate/worker' has no worker in its build; one that does has the package's", () => {
    const workers = (dir: string) =>
      readdirSync(join(app, dir, 'assets')).filter((f) => /^worker-[\w-]+\.js$/.test(f));
    expect(workers('plain/dist')).toEqual([]);
    expect(workers('dist')).toHaveLength(1);
  });

  it("the embedding type-checks against the installed declarations with TypeScript 5.0 and the repository's own, skipLibCheck off", () => {
    for (const typescript of TYPESCRIPTS) {
      const tsc = join(repoRoot, 'node_modules', typescript, 'bin/tsc');
      const version = run('node', [tsc, '--version']);
      const r = run('node', [tsc, '-p', 'tsconfig.json']);
      expect(r.stdout + r.stderr, version.stdout).toBe('');
      expect(r.status).toBe(0);
    }
    expect(
      run('node', [join(repoRoot, 'node_modules/typescript-5.0/bin/tsc'), '-v']).stdout,
    ).toMatch(/^Version 5\.0\./);
  }, 120_000);

  it("the application's Vite build carries agent.json, step.onnx and the plain wasm runtime", () => {
    const assets = readdirSync(join(app, 'dist/assets'));
    const named = (pattern: RegExp) => assets.filter((f) => pattern.test(f));
    expect(named(/^agent-[\w-]+\.json$/)).toHaveLength(1);
    expect(named(/\.onnx$/)).toEqual(named(/^step-[\w-]+\.onnx$/));
    expect(named(/\.onnx$/)).toHaveLength(1);
    expect(named(/\.wasm$/)).toEqual(named(/^ort-wasm-simd-threaded-[\w-]+\.wasm$/)); // no .jsep
    expect(named(/\.wasm$/)).toHaveLength(1);
  }, 120_000);

  itNeeding(
    missingChromium && `the built page runs in Chromium: ${missingChromium}`,
    "the application's build points in Chromium, with the default agent fetched beside it",
    async () => {
      const server = await preview({
        root: app,
        configFile: false,
        preview: { port: 0, host: '127.0.0.1' },
        logLevel: 'error',
      });
      const browser = await launchChromium();
      try {
        const page = await browser.newPage();
        const fetched: string[] = [];
        page.on('request', (r) => fetched.push(new URL(r.url()).pathname.split('/').pop()!));
        await page.goto(server.resolvedUrls!.local[0]);
        await page.waitForFunction(() => (globalThis as any).rlanimateApp, null, {
          timeout: 60_000,
        });
        const got = await page.evaluate(() => (globalThis as any).rlanimateApp);
        expect(got).toMatchObject({ worker: false, fused: true, steps: 20 });
        expect(got.moved).toBeGreaterThan(0.05);
        // Vite's names, less their 8-character hashes: the default agent and the plain wasm alone.
        const unhashed = fetched
          .filter((f) => /\.(json|onnx|wasm)$/.test(f))
          .map((f) => f.replace(/-[\w-]{8}(\.\w+)$/, '$1'));
        expect(unhashed.sort()).toEqual(['agent.json', 'ort-wasm-simd-threaded.wasm', 'step.onnx']);
        // The same with the models in the package's worker, which the application's build bundled.
        const inWorker = await browser.newPage();
        await inWorker.goto(`${server.resolvedUrls!.local[0]}?worker=1`);
        await inWorker.waitForFunction(() => (globalThis as any).rlanimateApp, null, {
          timeout: 60_000,
        });
        const there = await inWorker.evaluate(() => (globalThis as any).rlanimateApp);
        expect(there).toMatchObject({ worker: true, fused: true, steps: 20, moved: got.moved });
      } finally {
        await browser.close();
        await closePreview(server);
      }
    },
    120_000,
  );

  itNeeding(
    (missingChromium && `the guide's page runs in Chromium: ${missingChromium}`) ||
      fileMissing(XBOT),
    "the guide's complete page, built as written with X Bot as its character: no console error in 5 cold loads, and X Bot's own finger within 1 degree at the hold",
    async () => {
      const dir = stageGuidePage(app, XBOT);
      expectOk(
        run('node', ['node_modules/vite/bin/vite.js', 'build', 'page', '--logLevel', 'warn']),
      );
      const server = await preview({
        root: dir,
        configFile: false,
        preview: { port: 0, host: '127.0.0.1' },
        logLevel: 'error',
      });
      const browser = await launchChromium();
      const errors: string[] = [];
      const began = Date.now();
      try {
        for (let load = 0; load < COLD_LOADS; load++) {
          // A fresh context each time: nothing cached, as a first visit.
          const context = await browser.newContext({
            viewport: { width: 400, height: 300 }, // few pixels: software WebGL draws them
          });
          const page = await context.newPage();
          page.on('pageerror', (e) => errors.push(`load ${load + 1}: ${e}`));
          page.on(
            'console',
            (m) =>
              m.type() === 'error' &&
              errors.push(`load ${load + 1}: ${m.text()} (${m.location().url})`),
          );
          await openGuidePage(page, server.resolvedUrls!.local[0]).catch((e: Error) => {
            throw new Error(`load ${load + 1}: ${e.message}; the page said: ${errors.join('; ')}`);
          });
          // The first load is clicked and measured; the others load, draw and take a click.
          if (load > 0) await clickAndMeasure(page, GUIDE_CLICKS[0], 1, 5);
          else
            for (const world of GUIDE_CLICKS) {
              const m = await clickAndMeasure(page, world, 3.5);
              console.log(
                `guide's page, X Bot, click at (${world.join(', ')}): ${m.arm} finger ${m.holdDeg.toFixed(2)} deg off at worst over the hold (${m.holdFrames} frames), ${m.closestDeg.toFixed(2)} at its closest (${m.frames} frames in ${m.seconds.toFixed(1)} s)`,
              );
              expect(
                m.holdDeg,
                `click at ${world.join(', ')}: ${m.series.join(', ')}`,
              ).toBeLessThan(1);
            }
          await context.close();
          console.log(
            `guide's page: load ${load + 1} done at ${((Date.now() - began) / 1000).toFixed(0)} s`,
          );
        }
        console.log(`guide's page: ${errors.length} console errors in ${COLD_LOADS} cold loads`);
        expect(errors).toEqual([]);
      } finally {
        await browser.close();
        await closePreview(server);
      }
    },
    420_000,
  );

  it('in Node, loads the default agent from the installed package and points with it', () => {
    const r = run('node', ['point.mjs']);
    expectOk(r);
    const got = JSON.parse(r.stdout);
    console.log(
      `default agent from the package: ${got.arm} arm, the finger ${got.restDeg.toFixed(1)} deg off the target at rest, ${got.closestDeg.toFixed(1)} deg at its closest (${got.steps} steps, no aim correction)`,
    );
    expect(got.fused).toBe(true);
    expect(got.steps).toBeGreaterThan(10);
    expect(got.moved).toBeGreaterThan(0.1); // the pose changes
    expect(got.restDeg - got.closestDeg).toBeGreaterThan(45); // the finger turns to the target
    expect(got.closestDeg).toBeLessThan(30);
  }, 60_000);

  it('resolves each entry of its exports map in Node: rlanimate, rlanimate/tools, rlanimate/node, rlanimate/package.json, and the root by require', () => {
    const r = run('node', [
      '--input-type=module',
      '-e',
      `const [root, tools, node] = await Promise.all(['rlanimate', 'rlanimate/tools', 'rlanimate/node'].map((m) => import(m)));
      console.log(JSON.stringify([typeof root.importFile, typeof tools.importBatch, typeof tools.score, typeof node.directoryReader, 'score' in root]));`,
    ]);
    expectOk(r);
    expect(JSON.parse(r.stdout)).toEqual(['function', 'function', 'function', 'function', false]);
    // A tool that reads the package's own package.json, and a require() of it.
    const meta = run('node', [
      '--input-type=module',
      '-e',
      `import { createRequire } from 'node:module';
      const require = createRequire(process.cwd() + '/');
      console.log(JSON.stringify([require('rlanimate/package.json').name, typeof require('rlanimate').AgentPool]));`,
    ]);
    expectOk(meta);
    expect(JSON.parse(meta.stdout)).toEqual(['rlanimate', 'function']);
  }, 60_000);

  it('its command line runs from the build, without tsx', () => {
    expect(existsSync(join(app, 'node_modules/tsx'))).toBe(false);
    const help = run('npx', ['--no-install', 'rlanimate', '--help']);
    expectOk(help);
    expect(help.stdout).toMatch(/^usage:\n {2}rlanimate metrics /);
  }, 60_000);

  it("runs generate and bench outside the repository, on the package's default agent", () => {
    const g = cli(
      'generate',
      '--type',
      'point',
      '--target=0.8,0.4,1.5',
      '--frames',
      '20',
      '--out',
      'p.json',
    );
    expectOk(g);
    expect(JSON.parse(readFileSync(join(app, 'p.json'), 'utf8')).rotations).toHaveLength(20);
    const b = cli('bench', '--runs', '10', '--json');
    expectOk(b);
    const bench = JSON.parse(b.stdout);
    expect(Object.keys(bench.agentStep)).toEqual(['1', '8', '64']);
    expect(bench.agentStepThreeFiles).toBeNull(); // the package ships step.onnx alone
  }, 120_000);
});

/** A built entry and the chunks it imports (the entries share theirs), as one text. */
function withChunks(file: string, seen = new Set<string>()): string {
  if (seen.has(file)) return '';
  seen.add(file);
  const code = readFileSync(join(lib, file), 'utf8');
  const chunks = [...code.matchAll(/from "\.\/([^"]+\.js)"/g)].map((m) => m[1]);
  return [code, ...chunks.map((c) => withChunks(c, seen))].join('\n');
}

describe('the built modules (dist/lib)', () => {
  it('leave three and onnxruntime-web (its wasm-only build) to the application, and Node modules out of the browser entries', () => {
    const code = withChunks('rlanimate.js');
    expect(code).toMatch(/from "three"/);
    expect(code).toMatch(/from "onnxruntime-web\/wasm"/);
    expect(code).not.toMatch(/from "onnxruntime-web"/);
    expect(code).not.toMatch(/["']node:/);
    expect(code).not.toMatch(/class Matrix4|InferenceSession\s*=/); // not bundled
    expect(code).not.toMatch(/@vite-ignore/); // the application's bundler copies the default agent
    expect(code).not.toMatch(/new Worker\(/); // the worker is rlanimate/worker's alone
    const tools = withChunks('tools.js');
    expect(tools).toMatch(/from "three\/addons\/loaders\/FBXLoader\.js"/); // the importer's
    expect(tools).not.toMatch(/["']node:/);
    expect(tools).not.toMatch(/class Matrix4|InferenceSession\s*=/);
    expect(withChunks('modelsWorker.js')).toMatch(
      /new Worker\(new URL\("\.\/worker\.js", import\.meta\.url\)/,
    );
  });
  it("import three's public addons only, never its examples/jsm paths or its internal libs", () => {
    const all = readdirSync(lib)
      .filter((f) => f.endsWith('.js'))
      .map((f) => readFileSync(join(lib, f), 'utf8'))
      .join('\n');
    const threeImports = [...all.matchAll(/from "(three\/[^"]+)"/g)].map((m) => m[1]);
    expect(threeImports.length).toBeGreaterThan(0);
    for (const path of threeImports) expect(path).toMatch(/^three\/addons\/(?!libs\/)/);
    expect(all).not.toMatch(/examples\/jsm|libs\/fflate/);
  });
  it('declare no typed array with type arguments, which TypeScript before 5.7 does not take', () => {
    const generic =
      /\b(?:Float32|Float64|Int8|Int16|Int32|Uint8|Uint8Clamped|Uint16|Uint32|BigInt64|BigUint64)Array</;
    const declarations = (dir: string): string[] =>
      readdirSync(dir, { withFileTypes: true }).flatMap((e) =>
        e.isDirectory() ? declarations(join(dir, e.name)) : [join(dir, e.name)],
      );
    const offending = declarations(join(lib, 'types')).filter((f) =>
      generic.test(readFileSync(f, 'utf8')),
    );
    expect(offending).toEqual([]);
  });
});
