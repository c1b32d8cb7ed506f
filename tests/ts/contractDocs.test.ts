/**
 * docs/contract.md against the code: the encodings' widths in its headings are the runtime's,
 * and its command line section lists every command's usage as `--help` prints it.
 */
import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import { describe, expect, it } from 'vitest';
import { usages } from '../../src/cli/main.ts';
import { ACTION_SIZE } from '../../src/rig/codec.ts';
import { CUE_SIZE } from '../../src/rig/cues.ts';
import { DESCRIPTION_SIZE } from '../../src/rig/description.ts';
import { OBJECTIVE_SIZE } from '../../src/rig/objective.ts';
import { repoRoot } from '../support/helpers.ts';

const contract = readFileSync(join(repoRoot, 'docs/contract.md'), 'utf8');

describe('docs/contract.md', () => {
  it("gives the encodings' widths as the code does", () => {
    const width = (name: string) =>
      new RegExp(`^### ${name} \\(([^)]*)\\)`, 'm').exec(contract)?.[1];
    expect(width('Objective')).toBe(String(OBJECTIVE_SIZE));
    expect(width('Description')).toBe(String(DESCRIPTION_SIZE));
    expect(width('Action')).toBe(String(ACTION_SIZE));
    expect(width('Condition')).toBe(`style + ${ACTION_SIZE} + ${CUE_SIZE}`);
  });

  it('lists every command with the usage its --help prints', () => {
    const section = contract.slice(contract.indexOf('## 8. Command line'));
    const listed = /```text\n([\s\S]*?)```/.exec(section)?.[1] ?? '';
    expect(Object.keys(usages).length).toBeGreaterThanOrEqual(9);
    for (const [name, usage] of Object.entries(usages))
      expect(listed, `${name}'s usage`).toContain(usage);
  });
});
