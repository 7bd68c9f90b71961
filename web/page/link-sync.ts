// The link follows the state without adding history entries, 150 ms after the last change, so a
// drag writes it once. `data-link-pending` on the body says a write is due (tests wait for it to go).

import { serializeLink } from '../link';
import type { Store } from '../state';

const LINK_DELAY_MS = 150;

export function syncLink(store: Store): void {
  let timer = 0;
  store.subscribe(() => {
    clearTimeout(timer);
    document.body.dataset.linkPending = '';
    timer = window.setTimeout(() => {
      const link = serializeLink(store.state);
      if (link !== window.location.search) history.replaceState(history.state, '', link);
      delete document.body.dataset.linkPending;
    }, LINK_DELAY_MS);
  });
}
