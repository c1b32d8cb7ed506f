import { strictNumber } from './strictNumber.ts';
import { readFileSync } from 'node:fs';
import { UsageError } from './errors.ts';

/** Reads and parses a JSON file, naming the file in any error. */
export function readJsonFile(path: string, what: string): unknown {
  let text: string;
  try {
    text = readFileSync(path, 'utf8');
  } catch (e) {
    throw new UsageError(
      `${what}: cannot read ${path} (${(e as NodeJS.ErrnoException).code ?? String(e)})`,
    );
  }
  if (text.trim() === '') throw new UsageError(`${what}: ${path} is empty`);
  try {
    return JSON.parse(text);
  } catch (e) {
    throw new UsageError(`${what}: ${path} is not valid JSON (${(e as Error).message})`);
  }
}

/** "x,y,z" -> three finite numbers. */
export function parseVector3(text: string, what: string): [number, number, number] {
  const parts = text.split(',').map((s) => strictNumber(s.trim()));
  if (
    parts.length !== 3 ||
    parts.some((v) => !Number.isFinite(v)) ||
    text.split(',').some((s) => s.trim() === '')
  ) {
    throw new UsageError(`${what}: expected three numbers x,y,z, got '${text}'`);
  }
  return [parts[0], parts[1], parts[2]];
}
