//! Any bytes named `.gltf` reach the GLB reader (with the magic) or the glTF JSON reader, which
//! must answer with objects or an error, never a panic.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let _ = myomorph_core::import_meshes("fuzz.gltf", data);
});
