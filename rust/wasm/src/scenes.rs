//! The benchmark and reference scenes, rendered in wasm for the browser's benchmark page and the
//! reference-image test. Only in builds with the `scenes` feature: the shipped ones leave them
//! out.

use myomorph_core::Renderer;
use wasm_bindgen::prelude::*;

/// One benchmark scenario of `myomorph_core::bench_scenes`, rendered in wasm and timed by the
/// page (wasm32 has no clock of its own).
#[wasm_bindgen]
pub struct BenchScene {
    scene: myomorph_core::BenchScene,
    renderer: Renderer,
}

#[wasm_bindgen]
impl BenchScene {
    #[wasm_bindgen(constructor)]
    pub fn new(name: &str) -> Result<BenchScene, JsError> {
        let scene = myomorph_core::bench_scenario(name)
            .ok_or_else(|| JsError::new(&format!("unknown scenario `{name}`")))?;
        let renderer = Renderer::new(scene.width, scene.height);
        Ok(BenchScene { scene, renderer })
    }

    #[wasm_bindgen(js_name = renderFrame)]
    pub fn render_frame(&mut self) {
        self.renderer.render(
            self.scene.drawables(),
            &self.scene.camera,
            &self.scene.settings,
        );
    }

    pub fn triangles(&self) -> usize {
        self.scene.triangles()
    }

    pub fn width(&self) -> u32 {
        self.scene.width
    }

    pub fn height(&self) -> u32 {
        self.scene.height
    }

    pub fn shading(&self) -> String {
        self.scene.shading_name().to_string()
    }
}

/// Every benchmark scenario's name, in report order.
#[wasm_bindgen(js_name = benchScenarios)]
pub fn bench_scenarios() -> Vec<String> {
    myomorph_core::bench_scenarios()
}

/// One scene of `myomorph_core::reference_scenes`, rendered in wasm when it is built, so the
/// browser test can compare the wasm frame with the reviewed PNG the native test uses.
#[wasm_bindgen]
pub struct ReferenceScene {
    renderer: Renderer,
}

#[wasm_bindgen]
impl ReferenceScene {
    #[wasm_bindgen(constructor)]
    pub fn new(name: &str) -> Result<ReferenceScene, JsError> {
        let scene = myomorph_core::reference_scene(name)
            .ok_or_else(|| JsError::new(&format!("unknown reference scene `{name}`")))?;
        Ok(ReferenceScene {
            renderer: scene.render(),
        })
    }

    pub fn width(&self) -> u32 {
        self.renderer.framebuffer().width()
    }

    pub fn height(&self) -> u32 {
        self.renderer.framebuffer().height()
    }

    /// Byte offset of the RGBA frame in wasm memory; valid while this scene lives.
    #[wasm_bindgen(js_name = framePtr)]
    pub fn frame_ptr(&self) -> usize {
        self.renderer.framebuffer().color().as_ptr() as usize
    }

    #[wasm_bindgen(js_name = frameLen)]
    pub fn frame_len(&self) -> usize {
        self.renderer.framebuffer().color().len()
    }
}

/// Every reference scene's name, which is also its PNG's file stem under `tests/reference/`.
#[wasm_bindgen(js_name = referenceScenes)]
pub fn reference_scenes() -> Vec<String> {
    myomorph_core::reference_scene_names()
        .into_iter()
        .map(String::from)
        .collect()
}
