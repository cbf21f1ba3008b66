//! Berkeley PLA files: any text is refused with a `PlaError` or parses without panicking.
#![no_main]

use gatebot_core::ehw::export::parse_berkeley_pla;
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    if let Ok(text) = std::str::from_utf8(data) {
        let _ = parse_berkeley_pla(text);
    }
});
