/**
 * The style vectors an agent can gesture in (docs/contract.md, "Condition"): the manifest's
 * learned table, one row per training style, and any the caller adds (a style fitted to an
 * imported clip, agent/fitStyle.ts). A gesture names its style; without one it takes the
 * manifest's default for its type.
 */
export type GestureType = 'point' | 'wave';

export interface StyleEntry {
  name: string;
  type: GestureType;
  vector: ArrayLike<number>;
  /** What the style looks like, for a person to read (agent.json's, from the export). */
  label?: string;
  /**
   * A style that moves like another (agent.json's `shownAs`): a gesture may still name it, but
   * the list of styles offers the other.
   */
  shownAs?: { style: string; distanceCm: number };
}

/** A style as the list offers it: its name, its gesture and what it looks like. */
export interface StyleListing {
  name: string;
  type: GestureType;
  label: string;
}

/** Checks one style: a name, a gesture type and `size` finite numbers. Returns the problem or null. */
export function styleProblem(entry: unknown, size: number): string | null {
  const s = entry as Partial<StyleEntry> | null;
  if (!s || typeof s !== 'object') return 'is not an object';
  if (typeof s.name !== 'string' || s.name.length === 0) return 'has no name';
  if (s.type !== 'point' && s.type !== 'wave')
    return `'${s.name}' has type ${JSON.stringify(s.type)}, not point or wave`;
  const v = s.vector;
  if (!v || typeof v !== 'object' || typeof v.length !== 'number')
    return `'${s.name}' has no vector`;
  if (v.length !== size)
    return `'${s.name}' has a vector of ${v.length} numbers, but the agent's styles have ${size}`;
  for (let k = 0; k < v.length; k++)
    if (typeof v[k] !== 'number' || !Number.isFinite(v[k]))
      return `'${s.name}' has a vector entry ${k} that is not a finite number`;
  return null;
}

export class StyleTable {
  private readonly byName = new Map<
    string,
    { type: GestureType; vector: Float32Array; label: string; listed: boolean }
  >();

  constructor(
    /** Numbers per vector (sizes.style). */
    readonly size: number,
    entries: readonly StyleEntry[],
    private readonly defaults: Partial<Record<GestureType, string>>,
  ) {
    for (const e of entries) this.add(e);
  }

  /** Adds a style (a copy of its vector); a name already taken is an Error. */
  add(entry: StyleEntry): void {
    const problem = styleProblem(entry, this.size);
    if (problem) throw new Error(`style ${problem}`);
    if (this.byName.has(entry.name))
      throw new Error(`a style named '${entry.name}' exists already`);
    this.byName.set(entry.name, {
      type: entry.type,
      vector: Float32Array.from(entry.vector),
      label: typeof entry.label === 'string' && entry.label ? entry.label : entry.name,
      listed: entry.shownAs === undefined,
    });
  }

  /**
   * The styles to offer, in the order they were added: every one but those that move like
   * another (`shownAs`), each with its label.
   */
  list(): StyleListing[] {
    return Array.from(this.byName)
      .filter(([, s]) => s.listed)
      .map(([name, s]) => ({ name, type: s.type, label: s.label }));
  }

  /** Every style's name, listed or not. */
  names(): string[] {
    return [...this.byName.keys()];
  }

  /** The vector of the named style (the type's default when `name` is undefined), checked against the gesture's type. */
  vector(type: GestureType, name?: string): Float32Array {
    const chosen = name ?? this.defaults[type];
    if (chosen === undefined)
      throw new Error(`this agent has no ${type} style (agent.json defaultStyles.${type})`);
    const s = this.byName.get(chosen);
    if (!s)
      throw new Error(
        `unknown style '${chosen}'; the styles are ${Array.from(this.byName)
          .map(([n, e]) => `${n} (${e.type})`)
          .join(', ')}`,
      );
    if (s.type !== type)
      throw new Error(`style '${chosen}' is a ${s.type} style, not a ${type} style`);
    return s.vector;
  }
}
