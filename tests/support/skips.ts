/**
 * Skipping a test that needs what this machine lacks, written once: the reason goes into the
 * skipped suite's or test's name (JUnit keeps no skip note), so the test report names it, and
 * is printed as the file loads. CI (`CI=true` or RLANIMATE_REQUIRE_SHARED=1) skips nothing: the
 * tests run and fail where their data or browser is missing.
 */
import { describe, it } from 'vitest';

export const mustRun = process.env.CI === 'true' || process.env.RLANIMATE_REQUIRE_SHARED === '1';

/** The reason to skip, or null where the test must run. */
export function skipReason(missing: string | null): string | null {
  return mustRun ? null : missing;
}

/** `describe`, skipped with `missing` as its reason where that names something missing. */
export function describeNeeding(missing: string | null, name: string, body: () => void): void {
  const reason = skipReason(missing);
  if (reason === null) describe(name, body);
  else {
    console.warn(`skipping '${name}': ${reason}`);
    describe.skip(`${name} (skipped: ${reason})`, body);
  }
}

/** `it`, skipped with `missing` as its reason where that names something missing. */
export function itNeeding(
  missing: string | null,
  name: string,
  body: () => unknown,
  timeout?: number,
): void {
  const reason = skipReason(missing);
  if (reason === null) it(name, body, timeout);
  else {
    console.warn(`skipping '${name}': ${reason}`);
    it.skip(`${name} (skipped: ${reason})`, body, timeout);
  }
}

/**
 * Why this machine cannot stage a case that needs a folder's permissions to stop a write: root
 * writes through them. A skip no setting lifts, so CI skips it too (`itPossible`).
 */
export const permissionsIgnored: string | null =
  process.getuid?.() === 0 ? "runs as root, whom a folder's permissions do not stop" : null;

/**
 * `it`, skipped with `impossible` as its reason where that names what this machine cannot stage
 * (`permissionsIgnored`); unlike `itNeeding`, CI skips it too: nothing it could provide helps.
 */
export function itPossible(
  impossible: string | null,
  name: string,
  body: () => unknown,
  timeout?: number,
): void {
  if (impossible === null) it(name, body, timeout);
  else {
    console.warn(`skipping '${name}': ${impossible}`);
    it.skip(`${name} (skipped: ${impossible})`, body, timeout);
  }
}
