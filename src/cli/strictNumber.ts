/**
 * A command-line number: what Number() reads, except that an empty or blank value is NaN
 * (Number('') is 0, so `--exaggeration=` would silently mean 0). Each option's own check then
 * refuses it by name.
 */
export function strictNumber(text: string | undefined): number {
  return text === undefined || text.trim() === '' ? NaN : Number(text);
}
