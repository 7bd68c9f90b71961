// Turns anything thrown into the words the page shows. A leaf module, so that the page, the engine
// and the render worker can all import it without importing each other. The wasm viewer throws
// JavaScript Error objects (wasm-bindgen's JsError) or, from older builds, strings; nothing here
// assumes either.

/** The message of an Error, or the text of anything else that was thrown. */
export function errorMessage(error: unknown): string {
  return error instanceof Error ? error.message : String(error);
}
