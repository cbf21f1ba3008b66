//! The write-up's last section: how to make it again, with the command that makes its plan.

use gatebot_core::experiments::plan::Plan;

use crate::document::Block;

/// How to make the document again.
pub(super) fn how_to(doc: &mut Vec<Block>, plan: &Plan) {
    doc.push(Block::Subheading("How to make this again".into()));
    doc.push(Block::Para(format!(
        "`{}` writes `reproduction.json` (every number), `reproduction.md`, \
         `reproduction.html` and `figures/` into its output directory (default \
         `runs/reproduce/`). Every run is kept in `jobs/` as it finishes, so \
         `gatebot reproduce --resume DIR` continues an interrupted reproduction. Results are \
         bit-identical for any thread count.",
        command(plan)
    )));
}

/// The command that makes this plan (without machine paths).
pub(super) fn command(plan: &Plan) -> String {
    let mut c = "gatebot reproduce".to_string();
    if plan.quick {
        c.push_str(" --quick");
    } else if plan.seeds.len() as u64 != Plan::DEFAULT_SEEDS {
        c.push_str(&format!(" --seeds {}", plan.seeds.len()));
    }
    if plan.generations != Plan::default_generations(plan.quick) {
        c.push_str(&format!(" --generations {}", plan.generations));
    }
    let every = if plan.quick {
        1
    } else {
        plan.seeds.len() as u64
    };
    if plan.online_seeds != every {
        c.push_str(&format!(" --online-seeds {}", plan.online_seeds));
    }
    c
}
