//! The no-panic guarantee of `import_meshes`, kept in the ordinary test suite: a few thousand
//! deterministic mutations of the fixtures (bit flips, truncations, insertions, numbers swapped
//! for hostile ones) must each come back as `Ok` or `Err`, never as a panic. The cargo-fuzz
//! targets in rust/core/fuzz search the same space without end; this is its fixed sample.

use std::panic::{catch_unwind, AssertUnwindSafe};

use myomorph_core::import_meshes;

const CASES_PER_SEED: usize = 300;

/// Numbers that break naive offset, count and index arithmetic.
const HOSTILE_NUMBERS: [&str; 12] = [
    "0",
    "-1",
    "1",
    "3",
    "255",
    "65536",
    "4294967295",
    "4294967296",
    "18446744073709551615",
    "1e39",
    "-0",
    "99999999999999999999",
];

const HOSTILE_BYTES: [u8; 14] = [
    0, 0xFF, 0x80, b'-', b'/', b'#', b' ', b'\n', b'0', b'9', b'{', b'"', b'.', b'f',
];

/// SplitMix64: a fixed, dependency-free sequence so every run tries the same cases.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    fn below(&mut self, n: usize) -> usize {
        (self.next() % n.max(1) as u64) as usize
    }
}

fn mutate(bytes: &mut Vec<u8>, rng: &mut Rng) -> String {
    let len = bytes.len();
    let at = rng.below(len + 1);
    match rng.below(6) {
        0 if len > 0 => {
            let bit = rng.below(8);
            bytes[at.min(len - 1)] ^= 1 << bit;
            format!("flip bit {bit} of byte {at}")
        }
        1 if len > 0 => {
            let b = HOSTILE_BYTES[rng.below(HOSTILE_BYTES.len())];
            bytes[at.min(len - 1)] = b;
            format!("set byte {at} to {b:#04x}")
        }
        2 => {
            bytes.truncate(at);
            format!("truncate at {at}")
        }
        3 => {
            let n = 1 + rng.below(16);
            let inserted: Vec<u8> = (0..n)
                .map(|_| HOSTILE_BYTES[rng.below(HOSTILE_BYTES.len())])
                .collect();
            bytes.splice(at..at, inserted);
            format!("insert {n} bytes at {at}")
        }
        4 if len > 0 => {
            let end = (at + 1 + rng.below(64)).min(len);
            let copy = bytes[at.min(end)..end].to_vec();
            let to = rng.below(len + 1);
            bytes.splice(to..to, copy);
            format!("copy {at}..{end} to {to}")
        }
        _ => {
            // Replace the digit run at or after `at` with a hostile number.
            let start = (at..len).find(|&i| bytes[i].is_ascii_digit());
            let Some(start) = start else {
                return "no digits to replace".into();
            };
            let end = (start..len)
                .find(|&i| !bytes[i].is_ascii_digit())
                .unwrap_or(len);
            let number = HOSTILE_NUMBERS[rng.below(HOSTILE_NUMBERS.len())];
            bytes.splice(start..end, number.bytes());
            format!("replace digits {start}..{end} with {number}")
        }
    }
}

fn seeds() -> Vec<(String, Vec<u8>)> {
    let root = format!("{}/../../tests/fixtures", env!("CARGO_MANIFEST_DIR"));
    let mut seeds = Vec::new();
    for folder in ["obj", "gltf"] {
        let dir = format!("{root}/{folder}");
        let mut names: Vec<String> = std::fs::read_dir(&dir)
            .unwrap_or_else(|e| panic!("{dir}: {e}"))
            .map(|entry| entry.unwrap().file_name().to_string_lossy().into_owned())
            .filter(|name| {
                name.ends_with(".obj") || name.ends_with(".gltf") || name.ends_with(".glb")
            })
            .collect();
        names.sort();
        for name in names {
            let bytes = std::fs::read(format!("{dir}/{name}")).unwrap();
            seeds.push((name, bytes));
        }
    }
    seeds
}

#[test]
fn mutated_fixtures_never_panic_the_loader() {
    let seeds = seeds();
    assert!(
        seeds.len() >= 20,
        "expected the OBJ and glTF fixtures, found {} files",
        seeds.len()
    );
    let mut rng = Rng(0x4D59_4F4D_4F52_5048);
    let mut panics = Vec::new();
    let mut outcomes = [0usize; 2];
    for (name, seed) in &seeds {
        for case in 0..CASES_PER_SEED {
            let mut bytes = seed.clone();
            let steps: Vec<String> = (0..1 + rng.below(3))
                .map(|_| mutate(&mut bytes, &mut rng))
                .collect();
            // Every fourth case hides the extension, so detection by content is exercised too.
            let file_name = if case % 4 == 0 {
                "upload"
            } else {
                name.as_str()
            };
            match catch_unwind(AssertUnwindSafe(|| import_meshes(file_name, &bytes))) {
                Ok(result) => outcomes[result.is_ok() as usize] += 1,
                Err(_) => panics.push(format!(
                    "{name} case {case} as '{file_name}': {}",
                    steps.join(", ")
                )),
            }
        }
    }
    assert!(
        panics.is_empty(),
        "{} of {} mutated inputs panicked; first ones:\n{}",
        panics.len(),
        seeds.len() * CASES_PER_SEED,
        panics
            .iter()
            .take(10)
            .cloned()
            .collect::<Vec<_>>()
            .join("\n")
    );
    // Mutations that never parse, or never fail, would test little.
    let [errors, loads] = outcomes;
    assert!(
        errors > 600 && loads > 600,
        "{loads} inputs loaded and {errors} failed; expected both to be common"
    );
}
