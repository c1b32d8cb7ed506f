/**
 * `rlanimate bench --compare REF`: the agent step of this runtime against REF's (a git commit of
 * this repository, or a folder holding another tree of it), in one run. Each runtime runs in a
 * child process of its own (bench/compareChild.ts) on its own models (REF's public/models: the
 * models change with the runtime), and the two take turns, block by block and size by size,
 * first one then the other, so that a machine's drift over the run falls on both alike. Prints
 * each runtime's medians (and p99s), for the whole step and for the onnxruntime call alone, and
 * their ratios.
 */
import { spawn, spawnSync, type ChildProcessWithoutNullStreams } from 'node:child_process';
import { existsSync, mkdtempSync, rmSync, statSync, symlinkSync } from 'node:fs';
import { cpus, tmpdir } from 'node:os';
import { dirname, join, resolve } from 'node:path';
import { createInterface, type Interface } from 'node:readline';
import { fileURLToPath } from 'node:url';
import type { BlockRequest } from './compareChild.ts';
import { summarize, type Timing } from './timing.ts';

/** This package's root: src/bench/ is two folders down. */
const PACKAGE_ROOT = fileURLToPath(new URL(/* @vite-ignore */ '../..', import.meta.url));
const CHILD = join(PACKAGE_ROOT, 'src/bench/compareChild.ts');

export interface CompareOptions {
  ref: string;
  /** This runtime's models. */
  models: string;
  runs: number;
  agents: number[];
  /** Milliseconds each child steps a throwaway pool before it is timed. */
  warmMs?: number;
}

export interface Compared {
  current: Timing;
  ref: Timing;
  /** current median / ref median. */
  ratio: number;
}

export interface CompareResult {
  machine: string;
  node: string;
  ref: { name: string; commit: string | null; models: string };
  runs: number;
  /** By pool size: the whole step, and the onnxruntime call alone. */
  agents: Record<string, { step: Compared; modelCall: Compared }>;
}

/** A tree to run: its root (holding src/) and its models; `cleanup` removes what was made for it. */
interface Tree {
  root: string;
  models: string;
  commit: string | null;
  cleanup: () => void;
}

const git = (args: string[]) =>
  spawnSync('git', ['-C', PACKAGE_ROOT, ...args], { encoding: 'buffer', maxBuffer: 1 << 30 });

/** The folder of node_modules this package resolves its dependencies from. */
function nodeModules(): string {
  for (let d = PACKAGE_ROOT; d !== dirname(d); d = dirname(d))
    if (existsSync(join(d, 'node_modules', 'onnxruntime-web'))) return join(d, 'node_modules');
  throw new Error('bench --compare: onnxruntime-web is not installed beside this package');
}

/** REF as a tree to run: a folder as it is, or a commit's files extracted into a temporary one. */
function treeOf(ref: string): Tree {
  if (existsSync(ref) && statSync(ref).isDirectory()) {
    const root = resolve(ref);
    if (!existsSync(join(root, 'src/agent/pool.ts')))
      throw new Error(
        `bench --compare: the folder '${ref}' has no src/agent/pool.ts: give a tree of this repository or a git ref`,
      );
    return { root, models: join(root, 'public/models'), commit: null, cleanup: () => {} };
  }
  const parsed = git(['rev-parse', '--verify', '--quiet', `${ref}^{commit}`]);
  if (parsed.status !== 0)
    throw new Error(
      `bench --compare: '${ref}' is neither a folder nor a commit of the repository at ${PACKAGE_ROOT}`,
    );
  const commit = parsed.stdout.toString().trim();
  const listed = git(['ls-tree', '--name-only', commit]).stdout.toString().split('\n');
  for (const path of ['src', 'public'])
    if (!listed.includes(path))
      throw new Error(`bench --compare: commit ${commit.slice(0, 12)} ('${ref}') has no ${path}/`);
  const paths = ['src', 'public/models', 'package.json', 'rig'].filter((p) =>
    listed.includes(p.split('/')[0]),
  );
  const root = mkdtempSync(join(tmpdir(), 'rlanimate-compare-'));
  const cleanup = () => rmSync(root, { recursive: true, force: true });
  try {
    const archive = git(['archive', '--format=tar', commit, ...paths]);
    if (archive.status !== 0) throw new Error(archive.stderr.toString().trim());
    const tar = spawnSync('tar', ['-x', '-C', root], { input: archive.stdout });
    if (tar.status !== 0) throw new Error(tar.stderr.toString().trim());
    // REF's sources import three and onnxruntime-web: this package's.
    symlinkSync(nodeModules(), join(root, 'node_modules'), 'dir');
  } catch (e) {
    cleanup();
    throw new Error(
      `bench --compare: cannot extract commit ${commit.slice(0, 12)} ('${ref}'): ${(e as Error).message}`,
    );
  }
  return { root, models: join(root, 'public/models'), commit, cleanup };
}

/** The tsx loader's URL, which the children run the TypeScript sources through. */
function tsxLoader(): string {
  try {
    return import.meta.resolve('tsx');
  } catch {
    throw new Error(
      "bench --compare runs both runtimes' TypeScript sources through tsx, which is not installed here: run it in a checkout of the repository after npm install",
    );
  }
}

/** A runtime's child process, asked for blocks of timed steps one JSON line at a time. */
class Runner {
  private readonly child: ChildProcessWithoutNullStreams;
  private readonly lines: AsyncIterator<string>;
  private readonly reader: Interface;
  private stderr = '';

  constructor(
    readonly label: string,
    tree: Tree,
    models: string,
    sizes: number[],
    warmMs: number,
  ) {
    this.child = spawn(
      process.execPath,
      ['--import', tsxLoader(), CHILD, tree.root, models, sizes.join(','), String(warmMs)],
      { cwd: tree.root },
    );
    this.child.stderr.on('data', (d: Buffer) => (this.stderr += d.toString()));
    this.reader = createInterface({ input: this.child.stdout });
    this.lines = this.reader[Symbol.asyncIterator]();
  }

  private async answer(): Promise<{ ready?: boolean; samples?: number[]; error?: string }> {
    for (;;) {
      const next = await this.lines.next();
      if (next.done) {
        const why = this.stderr.trim().split('\n').slice(-3).join(' ');
        throw new Error(`bench --compare: ${this.label}'s runtime exited (${why || 'no output'})`);
      }
      // A runtime may print lines of its own: the answers are the JSON objects.
      if (!next.value.startsWith('{')) continue;
      const m = JSON.parse(next.value);
      if (m.error) throw new Error(`bench --compare: ${this.label}'s runtime: ${m.error}`);
      return m;
    }
  }

  async ready(): Promise<void> {
    await this.answer();
  }

  async block(request: BlockRequest): Promise<number[]> {
    this.child.stdin.write(JSON.stringify(request) + '\n');
    return (await this.answer()).samples!;
  }

  close(): void {
    this.reader.close();
    this.child.stdin.end();
    this.child.kill();
  }
}

const ROUNDS = 10;

export async function runCompare(options: CompareOptions): Promise<CompareResult> {
  const { ref, runs, agents } = options;
  if (!existsSync(CHILD))
    throw new Error(
      `bench --compare runs the runtimes' TypeScript sources, and this package has none (${CHILD}): run it in a checkout of the repository`,
    );
  const warmMs = options.warmMs ?? Math.min(3000, runs * 10);
  const tree = treeOf(ref);
  const current = { root: PACKAGE_ROOT, models: options.models, commit: null, cleanup: () => {} };
  const runners: Runner[] = [];
  try {
    runners.push(new Runner('this', current, options.models, agents, warmMs));
    runners.push(new Runner(ref, tree, tree.models, agents, warmMs));
    // One at a time: a child warming up would take the machine from the other.
    for (const r of runners) await r.ready();
    const samples = runners.map(() => ({
      step: new Map<number, number[]>(agents.map((n) => [n, []])),
      model: new Map<number, number[]>(agents.map((n) => [n, []])),
    }));
    const block = Math.max(1, Math.ceil(runs / ROUNDS));
    for (let round = 0; round < ROUNDS; round++)
      for (const size of agents)
        for (const what of ['step', 'model'] as const)
          // Each pair in turn: this first in even rounds, REF first in odd ones.
          for (const k of round % 2 === 0 ? [0, 1] : [1, 0]) {
            const steps = Math.min(block, runs - round * block);
            if (steps <= 0) continue;
            const got = await runners[k].block({ size, steps, what });
            samples[k][what].get(size)!.push(...got);
          }
    const compared = (what: 'step' | 'model', size: number): Compared => {
      const [c, r] = samples.map((s) => summarize(s[what].get(size)!));
      return { current: c, ref: r, ratio: c.median / r.median };
    };
    const cpu = cpus();
    return {
      machine: `${cpu[0]?.model ?? 'unknown CPU'} x${cpu.length}`,
      node: process.version,
      ref: { name: ref, commit: tree.commit, models: tree.models },
      runs,
      agents: Object.fromEntries(
        agents.map((n) => [
          String(n),
          { step: compared('step', n), modelCall: compared('model', n) },
        ]),
      ),
    };
  } finally {
    for (const r of runners) r.close();
    tree.cleanup();
  }
}

export function formatCompare(r: CompareResult): string {
  const name = r.ref.commit ? `${r.ref.name} (${r.ref.commit.slice(0, 12)})` : r.ref.name;
  const ms = (t: Timing) => `${t.median.toFixed(3)} ms`;
  const row = (n: string, c: Compared) =>
    `${n.padStart(6)}  ${ms(c.current).padStart(10)} (p99 ${c.current.p99.toFixed(3)})  ${ms(c.ref).padStart(10)} (p99 ${c.ref.p99.toFixed(3)})  ${c.ratio.toFixed(2)}x`;
  const table = (title: string, pick: (a: CompareResult['agents'][string]) => Compared) => [
    title,
    `agents  ${'this'.padStart(10)}              ${r.ref.name.slice(0, 10).padStart(10)}              this / ref`,
    ...Object.entries(r.agents).map(([n, a]) => row(n, pick(a))),
  ];
  return [
    `bench --compare ${name}: medians of ${r.runs} runs each, the two runtimes taking turns; machine: ${r.machine}, node ${r.node}`,
    ...table('agent step (pool.step)', (a) => a.step),
    ...table('of which the onnxruntime call (each runtime its own models)', (a) => a.modelCall),
  ].join('\n');
}
