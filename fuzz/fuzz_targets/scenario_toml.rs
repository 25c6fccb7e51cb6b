#![no_main]
// The checks are in icub_sim::harness, shared with the stable corpus replay test.
libfuzzer_sys::fuzz_target!(|data: &[u8]| icub_sim::harness::scenario_toml(data));
