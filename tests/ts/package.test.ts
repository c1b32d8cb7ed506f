/**
 * The npm package as an application gets it (npm run build:lib, which scripts/test.sh runs
 * first): typed ES modules in dist/lib that import in Node, keep three and onnxruntime-web
 * external, keep Node's modules out of the browser entry, and type-check an embedding.
 */
import { spawnSync } from 'node:child_process';
import { existsSync, readFileSync } from 'node:fs';
import { join } from 'node:path';
import { pathToFileURL } from 'node:url';
import { describe, expect, it } from 'vitest';
import { repoRoot } from './helpers.ts';

const lib = join(repoRoot, 'dist/lib');

describe('the built package (dist/lib)', () => {
  it('exists (run npm run build:lib)', () => {
    expect(existsSync(join(lib, 'rlanimate.js')), `${lib}/rlanimate.js`).toBe(true);
  });
  it('imports in Node and runs the agent and the importer from the bundle', async () => {
    const pkg = await import(pathToFileURL(join(lib, 'rlanimate.js')).href);
    const node = await import(pathToFileURL(join(lib, 'node.js')).href);
    const pool = await pkg.AgentPool.load(
      node.directoryReader(join(repoRoot, 'tests/fixtures/agent-tiny')),
      pkg.canonicalRig,
    );
    pool.agents[0].wave({ arm: 'left', exaggeration: 0.5, frames: 3 });
    await pool.step();
    expect(pool.agents[0].pose.every(Number.isFinite)).toBe(true);
    expect(typeof pkg.importFile).toBe('function');
    expect(typeof pkg.MixamoBinding).toBe('function');
  });
  it('leaves three and onnxruntime-web to the application and Node modules out of the browser entry', () => {
    const code = readFileSync(join(lib, 'rlanimate.js'), 'utf8');
    expect(code).toMatch(/from "three"/);
    expect(code).toMatch(/from "onnxruntime-web"/);
    expect(code).not.toMatch(/["']node:/);
    expect(code).not.toMatch(/class Matrix4|InferenceSession\s*=/); // not bundled
  });
  it('type-checks an embedding against the declarations', () => {
    const r = spawnSync('npx', ['tsc', '-p', 'tests/package/tsconfig.json'], {
      cwd: repoRoot,
      encoding: 'utf8',
    });
    expect(r.stdout + r.stderr).toBe('');
    expect(r.status).toBe(0);
  }, 60_000);
});
