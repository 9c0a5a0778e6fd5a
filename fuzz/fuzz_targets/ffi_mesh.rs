#![no_main]
libfuzzer_sys::fuzz_target!(|data: &[u8]| grainkit::fuzzing::ffi_mesh(data));
