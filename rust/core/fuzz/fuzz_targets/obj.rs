//! Any bytes named `.obj` reach the OBJ reader (unless they look like glTF), which must answer
//! with objects or an error, never a panic.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let _ = myomorph_core::import_meshes("fuzz.obj", data);
});
