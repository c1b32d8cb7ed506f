/** The `rlanimate` command line. */
import { UsageError, fileProblem } from './errors.ts';
import { benchCommand, benchUsage } from './benchCommand.ts';
import { datasetCommand, datasetUsage } from './datasetCommand.ts';
import { evalCommand, evalUsage } from './evalCommand.ts';
import { fkCommand, fkUsage } from './fkCommand.ts';
import { fuzzCommand, fuzzUsage } from './fuzzCommand.ts';
import { generateCommand, generateUsage } from './generateCommand.ts';
import { importCommand, importUsage } from './importCommand.ts';
import { metricsCommand, metricsUsage } from './metricsCommand.ts';
import { probeCommand, probeUsage } from './probeCommand.ts';
import { isCommandResult, type CommandResult } from './result.ts';
import { turnsCommand, turnsUsage } from './turnsCommand.ts';

const commands: Record<
  string,
  (argv: string[]) => string | CommandResult | Promise<string | CommandResult>
> = {
  metrics: metricsCommand,
  fk: fkCommand,
  dataset: datasetCommand,
  eval: evalCommand,
  probe: probeCommand,
  bench: benchCommand,
  generate: generateCommand,
  import: importCommand,
  fuzz: fuzzCommand,
  turns: turnsCommand,
};

/** Each command's usage, as `--help` prints it (docs/contract.md, "Command line", lists them). */
export const usages: Record<string, string> = {
  metrics: metricsUsage,
  fk: fkUsage,
  dataset: datasetUsage,
  eval: evalUsage,
  probe: probeUsage,
  bench: benchUsage,
  generate: generateUsage,
  import: importUsage,
  fuzz: fuzzUsage,
  turns: turnsUsage,
};

const usage = [
  'usage:',
  ...Object.values(usages).map((u) => `  ${u}`),
  '  any command: --help (its usage), --debug (a stack trace with an error)',
].join('\n');

/** Where a command's output and its one-line errors go: process.stdout and process.stderr. */
export interface Output {
  write(text: string): unknown;
}

/**
 * `--opt -1` as `--opt=-1`: parseArgs takes a token that starts with a dash for an option, so
 * a negative number after a space would read as an unknown option.
 */
export function joinNegativeNumbers(argv: string[]): string[] {
  const out: string[] = [];
  for (let i = 0; i < argv.length; i++) {
    const a = argv[i],
      next = argv[i + 1];
    if (/^--[a-z-]+$/.test(a) && next !== undefined && /^-(\d|\.\d)/.test(next)) {
      out.push(`${a}=${next}`);
      i++;
    } else out.push(a);
  }
  return out;
}

/** Runs one command; returns the exit code. */
export async function run(
  argv: string[],
  out: Output = process.stdout,
  err: Output = process.stderr,
): Promise<number> {
  const debug = argv.includes('--debug');
  const [name, ...rest] = argv.filter((a) => a !== '--debug');
  if (name === undefined || name === '--help' || name === '-h') {
    out.write(usage + '\n');
    return name === undefined ? 2 : 0;
  }
  const command = commands[name];
  if (!command) {
    err.write(`rlanimate: unknown command '${name}'\n${usage}\n`);
    return 2;
  }
  if (rest.includes('--help') || rest.includes('-h')) {
    out.write(`usage: ${usages[name]}\n`);
    return 0;
  }
  try {
    const result = await command(joinNegativeNumbers(rest));
    if (isCommandResult(result)) {
      for (const note of result.notes ?? []) err.write(`rlanimate ${name}: ${note}\n`);
      out.write(result.output + '\n');
      return result.code;
    }
    out.write(result + '\n');
    return 0;
  } catch (e) {
    const line = (text: string) =>
      err.write(`rlanimate ${name}: ${text.replace(/\s*\n\s*/g, ' ')}\n`);
    if (debug) err.write(`${(e as Error)?.stack ?? String(e)}\n`);
    // parseArgs reports unknown or malformed options with ERR_PARSE_ARGS_* codes.
    const code = (e as NodeJS.ErrnoException)?.code ?? '';
    if (
      e instanceof UsageError ||
      (typeof code === 'string' && code.startsWith('ERR_PARSE_ARGS'))
    ) {
      line((e as Error).message);
      return 2;
    }
    const file = fileProblem(e);
    if (file) {
      line(file);
      return 2;
    }
    line(`${(e as Error)?.message ?? String(e)} (rerun with --debug for a stack trace)`);
    return 1;
  }
}
