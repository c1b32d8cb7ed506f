/** A problem with what the user gave the CLI: printed as one line, exit code 2. */
export class UsageError extends Error {
  override name = 'UsageError';
}

/** A file system error in words, with its path: what a user can act on. */
export function fileProblem(e: unknown): string | null {
  const err = e as NodeJS.ErrnoException;
  if (typeof err?.code !== 'string' || !err.syscall) return null;
  // A writer's temporary sibling (NAME.tmp-PID) is named as the path the user gave.
  const where = (err.path ?? (err as { dest?: string }).dest ?? '').replace(/\.tmp-\d+.*$/, '');
  if (err.syscall === 'mkdir' && (err.code === 'EEXIST' || err.code === 'ENOTDIR'))
    return `${where} is not a folder (a file is in the way on its path)`;
  const words: Record<string, string> = {
    EROFS: 'is on a read-only file system',
    EACCES: 'is not writable or readable by you (no permission)',
    EPERM: 'is not writable or readable by you (no permission)',
    ENOTDIR: 'is not a folder (a file is in the way on its path)',
    EISDIR: 'is a folder, where a file was to be written or read',
    ENOENT: 'does not exist',
    EEXIST: 'already exists',
    ENOSPC: 'cannot be written: the disk is full',
  };
  const what = words[err.code];
  return what ? `${where || 'a path'} ${what}` : null;
}
