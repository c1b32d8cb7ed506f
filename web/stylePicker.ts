/**
 * A picker of the agent's styles for one gesture type: agent.json's styles (named after the
 * Mixamo animation they were learnt from, with the file's hash) shown readably, the manifest's
 * default selected, and styles fitted to imported clips added as they come.
 */
import type { GestureType } from '../src/index.ts';

/** 'angry-point-1-ba5e58bc' -> 'Angry point 1 (ba5e58bc)'; an imported style's name as it is. */
export function readableStyle(name: string): string {
  if (name.startsWith('imported: ')) return name;
  const m = /^(.*?)-([0-9a-f]{8})$/.exec(name);
  const words = (m ? m[1] : name).replace(/[-_]+/g, ' ').trim() || name;
  const title = words.charAt(0).toUpperCase() + words.slice(1);
  return m ? `${title} (${m[2]})` : title;
}

export class StylePicker {
  constructor(
    private readonly select: HTMLSelectElement,
    readonly type: GestureType,
  ) {}

  /** Lists the styles of this picker's type; `clips` gives the training clips behind each. */
  fill(
    styles: readonly { name: string; type: GestureType; label?: string }[],
    defaultName: string | undefined,
    clips: ReadonlyMap<string, number> = new Map(),
  ): void {
    this.select.replaceChildren();
    for (const s of styles) if (s.type === this.type) this.add(s.name, clips.get(s.name), s.label);
    if (defaultName) this.select.value = defaultName;
    this.select.disabled = this.select.options.length === 0;
  }

  /** Adds a style and selects it. */
  addAndSelect(name: string): void {
    this.add(name);
    this.select.value = name;
    this.select.disabled = false;
  }

  /** The chosen style's name; undefined (the agent's default) where there is none to choose. */
  get value(): string | undefined {
    return this.select.value || undefined;
  }

  private add(name: string, clips?: number, label?: string): void {
    const option = document.createElement('option');
    option.value = name;
    // The label says what the style looks like; the Mixamo animation's hash stays beside it,
    // which tells apart styles that read alike.
    const hash = /-([0-9a-f]{8})$/.exec(name)?.[1];
    option.textContent =
      label && label !== name ? (hash ? `${label} (${hash})` : label) : readableStyle(name);
    option.title = clips === undefined ? name : `${name}: ${clips} training clips`;
    this.select.append(option);
  }
}
