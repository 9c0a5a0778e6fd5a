#![no_main]
libfuzzer_sys::fuzz_target!(|data: &[u8]| grainkit::fuzzing::read_stl_ascii(data));
