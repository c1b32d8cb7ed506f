/** defaultModels(): the package's own agent, found from the module's URL rather than the working directory. */
import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import { describe, expect, it } from 'vitest';
import { defaultModels } from '../../src/agent/defaultModels.ts';
import { repoRoot } from '../support/helpers.ts';

describe('defaultModels', () => {
  it('reads agent.json and step.onnx of public/models', async () => {
    const read = defaultModels();
    for (const file of ['agent.json', 'step.onnx']) {
      const bytes = await read(file);
      expect(
        Buffer.from(bytes).equals(readFileSync(join(repoRoot, 'public/models', file))),
        file,
      ).toBe(true);
    }
  });
  it('refuses the files it does not ship, naming them', async () => {
    await expect(defaultModels()('behaviour.onnx')).rejects.toThrow(
      /the default agent ships agent.json and step.onnx, not behaviour.onnx/,
    );
  });
});
