//! The browser's door into myomorph-core. It only translates: parameters arrive as JSON, errors
//! leave as strings, and the frame buffer is exposed as a pointer into wasm memory that the page
//! wraps in an `ImageData` without copying. No geometry lives here.
//!
//! Every entry point returns `Result<_, String>` (a thrown JS `Error`) instead of panicking: a
//! panic would poison the module for the rest of the page's life.

use myomorph_core::viewer::{ViewParams, Viewer as CoreViewer};
use wasm_bindgen::prelude::*;

/// Largest canvas side the viewer accepts, in pixels.
const MAX_SIDE: u32 = 8192;

fn check_size(width: u32, height: u32) -> Result<(), String> {
    if width == 0 || height == 0 || width > MAX_SIDE || height > MAX_SIDE {
        return Err(format!("canvas size {width}×{height} must be between 1 and {MAX_SIDE} on each side"));
    }
    Ok(())
}

#[wasm_bindgen]
pub struct Viewer {
    inner: CoreViewer,
}

#[wasm_bindgen]
impl Viewer {
    #[wasm_bindgen(constructor)]
    pub fn new(width: u32, height: u32) -> Result<Viewer, String> {
        check_size(width, height)?;
        Ok(Viewer { inner: CoreViewer::new(width, height) })
    }

    pub fn resize(&mut self, width: u32, height: u32) -> Result<(), String> {
        check_size(width, height)?;
        self.inner.resize(width, height);
        Ok(())
    }

    /// Replaces the view parameters; on error the previous ones stay in force.
    #[wasm_bindgen(js_name = setParams)]
    pub fn set_params(&mut self, json: &str) -> Result<(), String> {
        let params = ViewParams::from_json(json).map_err(|e| e.to_string())?;
        self.inner.set_params(params).map_err(|e| e.to_string())
    }

    pub fn render(&mut self) {
        self.inner.render();
    }

    pub fn width(&self) -> u32 {
        self.inner.renderer().framebuffer().width()
    }

    pub fn height(&self) -> u32 {
        self.inner.renderer().framebuffer().height()
    }

    /// Byte offset of the RGBA frame in wasm memory. Valid until the next `resize`.
    #[wasm_bindgen(js_name = framePtr)]
    pub fn frame_ptr(&self) -> usize {
        self.inner.renderer().framebuffer().color().as_ptr() as usize
    }

    #[wasm_bindgen(js_name = frameLen)]
    pub fn frame_len(&self) -> usize {
        self.inner.renderer().framebuffer().color().len()
    }

    #[wasm_bindgen(js_name = triangleCount)]
    pub fn triangle_count(&self) -> usize {
        self.inner.triangle_count()
    }
}

/// Installs a panic hook that reports to the console, so a bug shows its message instead of
/// "unreachable executed".
#[wasm_bindgen(start)]
pub fn start() {
    std::panic::set_hook(Box::new(|info| {
        web_log(&format!("myomorph panicked: {info}"));
    }));
}

#[wasm_bindgen]
extern "C" {
    #[wasm_bindgen(js_namespace = console, js_name = error)]
    fn web_log(message: &str);
}
