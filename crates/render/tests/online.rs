//! What `gatebot online` prints and draws: the time line after the run's lines, and the real
//! legs over time with numbered axes.

use gatebot_core::learn::online::Mode;
use gatebot_render::online::online_time_line;

/// The time line is a line of its own; model-free, which has no model, leaves out the time in
/// the model.
#[test]
fn the_time_line_stands_alone_and_names_the_model_only_where_there_is_one() {
    let based = online_time_line(Mode::ModelBased, 33.94, 0.000_52);
    assert_eq!(
        based,
        "  took 33.9 s, 0.52 ms in the model per real motion\n"
    );
    let free = online_time_line(Mode::ModelFree, 12.14, 0.0);
    assert_eq!(free, "  took 12.1 s\n");
}
