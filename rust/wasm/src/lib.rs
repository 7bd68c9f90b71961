//! wasm-bindgen layer over myomorph-core.
