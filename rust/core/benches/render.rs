//! Criterion benches over the shared scenarios of `bench_scenes` (the same frames
//! `myomorph bench` and the browser time), plus the full clear of a 900×900 frame, which sets
//! the floor of any frame that has to clear everything.

use criterion::{criterion_group, criterion_main, Criterion};
use myomorph_core::{bench_scenario, bench_scenarios, Framebuffer, Renderer};

fn scenarios(c: &mut Criterion) {
    let mut group = c.benchmark_group("render");
    group.sample_size(20);
    for name in bench_scenarios() {
        let scene = bench_scenario(&name).expect("every listed scenario builds");
        let mut renderer = Renderer::new(scene.width, scene.height);
        group.bench_function(&name, |b| {
            b.iter(|| renderer.render(scene.drawables(), &scene.camera, &scene.settings))
        });
    }
    group.finish();
}

fn full_clear(c: &mut Criterion) {
    let mut fb = Framebuffer::new(900, 900);
    let backgrounds = [[0, 0, 0, 255], [1, 1, 1, 255]];
    let mut i = 0;
    // Alternating backgrounds defeats the partial clear, so every iteration clears it all.
    c.bench_function("clear-900x900", |b| {
        b.iter(|| {
            i ^= 1;
            fb.clear(backgrounds[i]);
        })
    });
}

criterion_group!(benches, scenarios, full_clear);
criterion_main!(benches);
