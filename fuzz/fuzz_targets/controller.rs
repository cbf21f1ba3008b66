//! Controller files: any text is refused with a `ControllerError` or gives a PLA whose bits
//! round-trip and whose two evaluators agree.
#![no_main]

use gatebot_core::ehw::pla::{ControllerFile, Pla};
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let Ok((_, pla)) = ControllerFile::parse(text) else {
        return;
    };
    let back = Pla::from_bit_string(
        pla.rows(),
        pla.inputs(),
        pla.outputs(),
        &pla.to_bit_string(),
    );
    assert_eq!(back.as_ref(), Ok(&pla));
    if pla.inputs() <= 10 {
        let table = pla.truth_table();
        for x in 0..1u32 << pla.inputs() {
            assert_eq!(table.output(x), pla.eval_naive(x));
        }
    }
});
