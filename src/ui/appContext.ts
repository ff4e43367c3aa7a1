import type { DocumentStore } from '../document/store.ts';
import type { Layout } from './layout.ts';
import type { Messages } from './messages.ts';
import type { RenderView } from './renderView.ts';
import type { KeyframeSelection } from './selection.ts';

/**
 * What a feature of the app gets to work with. A feature in its own module fills its slot, e.g.
 * `ctx.slot('playback')` in the timeline (filled by `ui/playback.ts`).
 */
export interface AppContext {
  readonly store: DocumentStore;
  readonly selection: KeyframeSelection;
  readonly view: RenderView;
  readonly messages: Messages;
  readonly layout: Layout;
  /** the empty element a feature fills, by its `data-slot` name */
  slot(name: string): HTMLElement | undefined;
}
