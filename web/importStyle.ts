/**
 * A Mixamo pointing or waving clip's style, in the browser: the file is imported onto the
 * canonical rig (the same importer as `rlanimate import`), its style is fitted (fitStyle) on a
 * second set of the agent's models, so the fit never runs on the sessions the pool is stepping,
 * and the style is added to the pool as 'imported: <file>'. Nothing is added unless every step
 * succeeds.
 */
import {
  fitStyle,
  importFile,
  loadModels,
  type AgentModels,
  type AgentPool,
  type Clip,
  type ImportedClip,
  type ModelReader,
  type Rig,
  type StyleFit,
} from '../src/index.ts';

export interface ImportedStyle {
  name: string;
  imported: ImportedClip;
  clip: Clip;
  fit: StyleFit;
}

export interface ImportProgress {
  /** A step of the import has started ('reading', 'fitting'). */
  stage(text: string): void;
  /** Fraction of the fit done, 0 to 1. */
  fraction(done: number): void;
}

/** A macrotask break, so the page draws a frame between rounds of the fit. */
const yieldToPage = () => new Promise<void>((resolve) => setTimeout(resolve, 0));

export class StyleImporter {
  private models: Promise<AgentModels> | null = null;
  private running = false;

  constructor(
    private readonly rig: Rig,
    private readonly read: ModelReader,
  ) {}

  get busy(): boolean {
    return this.running;
  }

  /** Imports `file`, fits its style and adds it to `pool`; rejects with a message for the page. */
  async importStyle(file: File, pool: AgentPool, progress: ImportProgress): Promise<ImportedStyle> {
    if (this.running) throw new Error('a clip is being imported already: wait for it to finish');
    this.running = true;
    try {
      progress.stage(`Importing ${file.name}…`);
      let imported: ImportedClip;
      try {
        imported = await importFile(this.rig, new Uint8Array(await file.arrayBuffer()), file.name);
      } catch (e) {
        throw new Error(`${file.name} could not be imported: ${(e as Error).message}`);
      }
      const clip = imported.clip;
      progress.stage(`Fitting the style of ${file.name}…`);
      progress.fraction(0);
      let fit: StyleFit;
      try {
        this.models ??= loadModels(this.read, this.rig);
        const models = await this.models.catch((e) => {
          this.models = null;
          throw e;
        });
        fit = await fitStyle(models, this.rig, clip, {
          onProgress: (done, total) => {
            progress.fraction(done / total);
            return yieldToPage();
          },
        });
      } catch (e) {
        throw new Error(`the style of ${file.name} could not be fitted: ${(e as Error).message}`);
      }
      const name = freeName(pool, `imported: ${file.name}`);
      pool.addStyle({ name, type: clip.label.type, vector: fit.vector });
      return { name, imported, clip, fit };
    } finally {
      this.running = false;
    }
  }
}

/** `base`, or `base (2)`, `base (3)`…: the first name the pool has no style of. */
function freeName(pool: AgentPool, base: string): string {
  const taken = new Set(pool.styles.map((s) => s.name));
  let name = base;
  for (let k = 2; taken.has(name); k++) name = `${base} (${k})`;
  return name;
}
