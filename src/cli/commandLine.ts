/** A command line as a user would type it, each argument quoted for a POSIX shell where it needs it. */
export function commandLine(command: string, argv: readonly string[]): string {
  const quote = (a: string) => (/^[\w@%+=:,./-]+$/.test(a) ? a : `'${a.replace(/'/g, `'\\''`)}'`);
  return ['npx', 'rlanimate', command, ...argv.map(quote)].join(' ');
}
