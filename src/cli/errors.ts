import { existsSync, statSync } from 'node:fs';
import { dirname } from 'node:path';

/** A problem with what the user gave the CLI: printed as one line, exit code 2. */
export class UsageError extends Error {
  override name = 'UsageError';
}

/** The first folder on `path`'s way that is a file, or null. */
function fileInTheWay(path: string): string | null {
  for (let p = path; p && p !== dirname(p); p = dirname(p))
    if (existsSync(p)) return statSync(p).isDirectory() ? null : p;
  return null;
}

/**
 * A file system error in words, with its path: what a user can act on. With `writing`, the path
 * the user asked to write, a file in the way of it is named alone (the caller names `writing`).
 */
export function fileProblem(e: unknown, writing?: string): string | null {
  const err = e as NodeJS.ErrnoException;
  if (typeof err?.code !== 'string' || !err.syscall) return null;
  // A writer's temporary sibling (NAME.tmp-PID, src/io/atomicWrite.ts) is named as NAME, the
  // path the user gave.
  const where = (err.path ?? (err as { dest?: string }).dest ?? '').replace(
    /\.(tmp|old)-\d+.*$/,
    '',
  );
  if (err.code === 'ENOTDIR' || (err.syscall === 'mkdir' && err.code === 'EEXIST')) {
    const file = fileInTheWay(writing ?? where);
    if (file === where || (file && writing !== undefined)) return `${file} is a file, not a folder`;
    return file
      ? `${where} cannot be made: ${file} is a file, not a folder`
      : `${where} is not a folder (a file is in the way on its path)`;
  }
  const words: Record<string, string> = {
    EROFS: 'is on a read-only file system',
    EACCES: 'is not writable or readable by you (no permission)',
    EPERM: 'is not writable or readable by you (no permission)',
    EISDIR: 'is a folder, where a file was to be written or read',
    ENOENT: 'does not exist',
    EEXIST: 'already exists',
    ENOSPC: 'cannot be written: the disk is full',
  };
  const what = words[err.code];
  return what ? `${where || 'a path'} ${what}` : null;
}
