/**
 * `rlanimate bench --compare REF`: this runtime's step against another's in one run, REF a
 * folder holding a tree of the repository or a git commit of it (extracted with its own
 * models); a REF that is neither is refused by name.
 */
import { mkdtempSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { describe, expect, it } from 'vitest';
import { cli } from '../support/cliRun.ts';
import { repoRoot } from '../support/helpers.ts';
import { tinyDir } from './tinyAgent.ts';

const quick = ['--agents', '1,8', '--runs', '10', '--json'];

function checkResult(stdout: string) {
  const out = JSON.parse(stdout);
  expect(Object.keys(out.agents)).toEqual(['1', '8']);
  for (const size of Object.values(out.agents) as any[])
    for (const c of [size.step, size.modelCall]) {
      for (const t of [c.current, c.ref]) {
        expect(t.runs).toBe(10);
        expect(t.median).toBeGreaterThan(0);
        expect(t.p99).toBeGreaterThanOrEqual(t.median);
      }
      expect(c.ratio).toBeCloseTo(c.current.median / c.ref.median, 9);
    }
  expect(out.machine).toMatch(/x\d+/);
  return out;
}

describe('rlanimate bench --compare', () => {
  it('against a folder: both runtimes timed, with their ratio', async () => {
    const r = await cli('bench', '--compare', repoRoot, '--models', tinyDir, ...quick);
    expect(r.status, r.stderr).toBe(0);
    const out = checkResult(r.stdout);
    expect(out.ref).toEqual({
      name: repoRoot,
      commit: null,
      models: join(repoRoot, 'public/models'),
    });
  }, 120_000);

  it('against a git commit, extracted with its own models; the text form names it', async () => {
    const r = await cli('bench', '--compare', 'HEAD', '--models', tinyDir, ...quick);
    expect(r.status, r.stderr).toBe(0);
    expect(checkResult(r.stdout).ref.commit).toMatch(/^[0-9a-f]{40}$/);
    const text = await cli(
      'bench',
      '--compare',
      'HEAD',
      '--models',
      tinyDir,
      '--agents',
      '1',
      '--runs',
      '10',
    );
    expect(text.status, text.stderr).toBe(0);
    expect(text.stdout).toMatch(/^bench --compare HEAD \([0-9a-f]{12}\)/);
    expect(text.stdout).toMatch(/this \/ ref\n\s+1\s+[\d.]+ ms .* [\d.]+x/);
  }, 120_000);

  it('refuses a REF that is neither a commit nor a tree of the repository, naming it', async () => {
    const r = await cli('bench', '--compare', 'no-such-ref-4f2a', '--runs', '10');
    expect(r.status).toBe(2);
    expect(r.stderr).toMatch(/'no-such-ref-4f2a' is neither a folder nor a commit/);
    const empty = mkdtempSync(join(tmpdir(), 'rlanimate-not-a-tree-'));
    const folder = await cli('bench', '--compare', empty, '--runs', '10');
    expect(folder.status).toBe(2);
    expect(folder.stderr).toContain(`the folder '${empty}' has no src/agent/pool.ts`);
    const browser = await cli('bench', '--browser', '--compare', 'HEAD');
    expect(browser.status).toBe(2);
    expect(browser.stderr).toMatch(/--compare does not apply to bench --browser/);
  });
});
