/**
 * Feeds mutated copies of a real file to the importer: truncations, bit flips, overwritten,
 * zeroed, deleted and duplicated spans, corrupted length fields, NaN floats. Every case must end
 * as an import or as an ImportError (a message that names the problem), within the time limit.
 */
import type { Rig } from '../rig/rig.ts';
import { SeededRandom } from '../data/random.ts';
import { ImportError } from './fbxCheck.ts';
import { importFile } from './importFile.ts';

export const FUZZ_TIME_LIMIT_MS = 5000;

export interface FuzzCase {
  index: number;
  mutation: string;
  outcome: 'imported' | 'rejected' | 'unclear';
  /** The importer's reason (a rejection's line is `FILE: message`), or the error it threw. */
  message: string;
  /** Why the message would not tell a user what is wrong (unclear cases only). */
  unclear?: string;
  ms: number;
}

/**
 * Why a rejection's line would not tell a user what is wrong, or null where it does: it must be
 * one line that names the file and the problem in words, without a stack trace, a JavaScript
 * error from inside, or 'undefined'.
 */
export function unclearBecause(line: string, file: string): string | null {
  if (!line.startsWith(`${file}: `)) return 'it does not name the file';
  if (/[\r\n]/.test(line)) return 'it is more than one line';
  if (/\bat .*:\d+:\d+/.test(line)) return 'it holds a stack trace';
  if (/\b(Type|Reference|Range|Syntax)Error\b|Cannot read propert/.test(line))
    return 'it is a JavaScript error from inside';
  if (/\bundefined\b|\[object Object\]/.test(line)) return "it reads 'undefined'";
  if (!/[a-z]{3,}/i.test(line.slice(file.length + 2))) return 'it names no problem';
  return null;
}

type Mutation = (rng: SeededRandom, b: Uint8Array) => [string, Uint8Array];

const span = (rng: SeededRandom, n: number, max = 4096): [number, number] => {
  const at = rng.int(0, Math.max(0, n - 1));
  return [at, Math.min(n, at + rng.int(1, max))];
};

const mutations: Mutation[] = [
  (rng, b) => {
    const n = rng.int(0, b.length - 1);
    return [`truncate to ${n} bytes`, b.slice(0, n)];
  },
  (rng, b) => {
    const out = b.slice();
    const flips = rng.int(1, 32);
    for (let k = 0; k < flips; k++) out[rng.int(0, out.length - 1)] ^= 1 << rng.int(0, 7);
    return [`flip ${flips} bits`, out];
  },
  (rng, b) => {
    const out = b.slice();
    const [s, e] = span(rng, out.length);
    for (let k = s; k < e; k++) out[k] = rng.int(0, 255);
    return [`random bytes ${s}..${e}`, out];
  },
  (rng, b) => {
    const out = b.slice();
    const [s, e] = span(rng, out.length);
    out.fill(0, s, e);
    return [`zero bytes ${s}..${e}`, out];
  },
  (rng, b) => {
    const [s, e] = span(rng, b.length);
    const out = new Uint8Array(b.length - (e - s));
    out.set(b.subarray(0, s));
    out.set(b.subarray(e), s);
    return [`delete bytes ${s}..${e}`, out];
  },
  (rng, b) => {
    const [s, e] = span(rng, b.length);
    const out = new Uint8Array(b.length + (e - s));
    out.set(b.subarray(0, e));
    out.set(b.subarray(s), e);
    return [`duplicate bytes ${s}..${e}`, out];
  },
  (rng, b) => {
    // A length or offset field gone wild: a random aligned u32 becomes huge.
    const out = b.slice();
    const at = rng.int(0, Math.max(0, out.length - 4)) & ~3;
    new DataView(out.buffer).setUint32(at, rng.int(0x10000, 0x7fffffff), true);
    return [`huge u32 at ${at}`, out];
  },
  (rng, b) => {
    const out = b.slice();
    const count = rng.int(1, 64);
    const view = new DataView(out.buffer);
    for (let k = 0; k < count; k++) {
      const at = rng.int(0, Math.max(0, out.length - 8));
      view.setFloat64(at, rng.next() < 0.5 ? NaN : Infinity, true);
    }
    return [`${count} NaN/Infinity doubles`, out];
  },
];

/** The mutated copies, in order, as the fuzz run makes them. */
export function* mutatedCopies(
  original: Uint8Array,
  cases: number,
  seed: number,
): Generator<[string, Uint8Array]> {
  const rng = new SeededRandom(seed);
  for (let index = 0; index < cases; index++)
    yield mutations[index % mutations.length](rng, original);
}

export interface FuzzOptions {
  /** The file's name, as its rejections name it (`FILE: message`). */
  file?: string;
  onCase?: (c: FuzzCase) => void;
}

/** Runs `cases` mutations of `original`, deterministically from `seed`. */
export async function fuzzImporter(
  rig: Rig,
  original: Uint8Array,
  cases: number,
  seed: number,
  { file = 'fuzzed.fbx', onCase }: FuzzOptions = {},
): Promise<FuzzCase[]> {
  const results: FuzzCase[] = [];
  let index = 0;
  for (const [mutation, bytes] of mutatedCopies(original, cases, seed)) {
    const start = performance.now();
    const c: FuzzCase = { index, mutation, outcome: 'imported', message: '', ms: 0 };
    try {
      await importFile(rig, bytes, file, 'point');
    } catch (e) {
      if (e instanceof ImportError) {
        c.message = e.message;
        const why = unclearBecause(`${file}: ${e.message}`, file);
        c.outcome = why ? 'unclear' : 'rejected';
        if (why) c.unclear = why;
      } else {
        c.outcome = 'unclear';
        c.message = e instanceof Error ? `${e.name}: ${e.message}` : String(e);
        c.unclear = 'the importer threw something other than an ImportError';
      }
    }
    c.ms = performance.now() - start;
    results.push(c);
    onCase?.(c);
    index++;
  }
  return results;
}

/** Counts by outcome and by message (numbers masked), the slowest case and the unclear ones. */
export function summarizeFuzz(results: FuzzCase[]) {
  const messages = new Map<string, number>();
  for (const r of results)
    if (r.outcome === 'rejected') {
      const key = r.message.replace(/\d+(\.\d+)?/g, 'N').slice(0, 140);
      messages.set(key, (messages.get(key) ?? 0) + 1);
    }
  const slowest = results.reduce((a, b) => (b.ms > a.ms ? b : a), results[0]);
  return {
    cases: results.length,
    imported: results.filter((r) => r.outcome === 'imported').length,
    rejected: results.filter((r) => r.outcome === 'rejected').length,
    unclear: results.filter((r) => r.outcome === 'unclear'),
    overTimeLimit: results.filter((r) => r.ms > FUZZ_TIME_LIMIT_MS),
    slowestMs: slowest?.ms ?? 0,
    slowest: slowest?.mutation,
    messages: Object.fromEntries([...messages].sort((a, b) => b[1] - a[1])),
  };
}
