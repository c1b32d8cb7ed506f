import { readFileSync } from 'node:fs';
import { canonicalRig as rig } from './src/rig/index.ts';
import { fuzzImporter } from './src/import/fuzz.ts';
const bytes = new Uint8Array(readFileSync('../shared/mixamo/point/pointing-b3654212.fbx'));
await fuzzImporter(rig, bytes, 1000, 1, (c) => { if (c.ms > 300) console.log('slow', c.index, c.mutation, c.outcome, c.ms.toFixed(0), c.message.slice(0, 100)); process.stderr.write(`${c.index + 1} `); });
