// The parts of the model shown, for every part of the page that names them: the selection card,
// the labels, the parts panel, the canvas's description and the embedding API. They arrive with
// each model opened; the part names in the state that the new model lacks are dropped then, and
// for the first model, whose names came from the link, the status says which.

import type { OpenedModel } from '../render-protocol';
import { keepKnownParts, partText, type PartInfo, type PartText } from '../parts';
import type { Language, Store } from '../state';
import type { Status } from './status';

export class ModelParts {
  /** The language the notes are read in: the page's. */
  readonly language: Language;
  readonly #store: Store;
  readonly #status: Status;
  readonly #listeners: (() => void)[] = [];
  #list: readonly PartInfo[] = [];
  #serial = 0;
  /** Whether the part names in the state still are those the link gave. */
  #fromLink = true;

  constructor(store: Store, status: Status, language: Language) {
    this.#store = store;
    this.#status = status;
    this.language = language;
  }

  /** The parts, by id. */
  get list(): readonly PartInfo[] {
    return this.#list;
  }

  /** The serial of the model they belong to (`OpenedModel.serial`), to match frames with. */
  get serial(): number {
    return this.#serial;
  }

  byName(name: string | null): PartInfo | undefined {
    return this.#list.find((part) => part.name === name);
  }

  /** A part's words in the page's language. */
  text(part: Readonly<PartInfo>): PartText {
    return partText(part, this.language);
  }

  /** Calls `listener` whenever a model with other parts opens. */
  onChange(listener: () => void): void {
    this.#listeners.push(listener);
  }

  /** Takes the parts of the model just opened, keeping only the part names in the state it has. */
  opened({ summary, serial }: OpenedModel): void {
    this.#list = summary.parts;
    this.#serial = serial;
    const { patch, dropped } = keepKnownParts(this.#store.state, summary.parts);
    if (this.#fromLink && dropped.length) {
      this.#status.notices(dropped.map(([param, name]) => ({ param, action: 'ignored', detail: `"${name}" is not a part of ${summary.name}` })));
    }
    this.#fromLink = false;
    this.#store.update(patch);
    for (const listener of this.#listeners) listener();
  }
}
