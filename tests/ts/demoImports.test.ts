/**
 * The demo (web/) as one user of the package: every import of its modules that reaches src/ is
 * of an entry (src/index.ts, src/tools.ts, src/node.ts, src/worker.ts), and eslint.config.js fails
 * a deep one, static, re-exported or dynamic.
 */
import { readFileSync, readdirSync } from 'node:fs';
import { join, relative, resolve } from 'node:path';
import { ESLint } from 'eslint';
import { describe, expect, it } from 'vitest';
import { repoRoot } from '../support/helpers.ts';

const ENTRY_FILES = ['src/index.ts', 'src/tools.ts', 'src/node.ts', 'src/worker.ts'];

/** Every .ts file under web/, recursively. */
function webModules(dir = join(repoRoot, 'web')): string[] {
  return readdirSync(dir, { withFileTypes: true }).flatMap((e) =>
    e.isDirectory()
      ? webModules(join(dir, e.name))
      : e.name.endsWith('.ts')
        ? [join(dir, e.name)]
        : [],
  );
}

/** The modules of src/ a file imports, as paths from the repository's root. */
function srcImports(file: string): string[] {
  const code = readFileSync(file, 'utf8');
  return [...code.matchAll(/(?:from|import)\s*\(?\s*'(\.[^']+)'/g)]
    .map((m) => relative(repoRoot, resolve(file, '..', m[1])))
    .filter((p) => p.startsWith('src/'));
}

describe('web/ imports the package through its entries', () => {
  it('reaches src/ only through src/index.ts, src/tools.ts, src/node.ts and src/worker.ts', () => {
    const files = webModules();
    expect(files.length).toBeGreaterThan(10);
    const all = files.flatMap((f) => srcImports(f).map((p) => `${relative(repoRoot, f)} -> ${p}`));
    expect(all.length, 'web/ uses the package').toBeGreaterThan(10);
    expect(all.filter((line) => !ENTRY_FILES.some((e) => line.endsWith(`-> ${e}`)))).toEqual([]);
  });

  it('fails lint on a deep import, a re-export from behind an entry and a dynamic one', async () => {
    const probe = [
      "import { canonicalRig } from '../src/index.ts';",
      "import { score } from '../src/tools.ts';",
      "import type { Rig } from '../src/rig/rig.ts';",
      "export { poseClip } from '../src/three/poseClip.ts';",
      "export const use = (r: Rig) => [r, canonicalRig, score, import('../src/metrics/index.ts')];",
    ].join('\n');
    const [result] = await new ESLint({ cwd: repoRoot }).lintText(probe, {
      filePath: join(repoRoot, 'web/probe.ts'),
    });
    const found = result.messages.map((m) => `${m.line}: ${m.ruleId}`);
    expect(found).toEqual([
      '3: no-restricted-imports',
      '4: no-restricted-imports',
      '5: no-restricted-syntax',
    ]);
  }, 60_000);
});
