//! Run configs: any text is refused with a one-line `ConfigError` that agrees with what serde
//! and `validate` say on their own, or gives a config that validates, round-trips through
//! TOML to the same value (but for `[reality]`, which is never written back), and is usable:
//! the GA never draws a mutation kind of weight 0, accepts the config and breeds an offspring
//! of the robot's size, and the built-in world builds a task for its model or refuses with an
//! error.
#![no_main]

use gatebot_core::learn::params::ConfigError;
use gatebot_core::learn::evolve::Evolution;
use gatebot_core::learn::ga::{self, Mutation, Purpose};
use gatebot_core::learn::params::RunConfig;
use gatebot_core::ehw::pla::Pla;
use gatebot_core::sim::task::{Controller, Task};
use gatebot_core::sim::world::World;
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let unchecked = toml::from_str::<RunConfig>(text);
    let config = match RunConfig::from_toml(text) {
        Ok(config) => config,
        Err(e) => {
            let line = e.to_string();
            assert!(!line.is_empty() && !line.contains('\n'), "{line:?}");
            match (&e, unchecked) {
                (ConfigError::Toml { place, .. }, Err(_)) => {
                    if let Some((l, c)) = place {
                        assert!(*l >= 1 && *c >= 1 && *l <= text.lines().count() + 1, "{e}");
                    }
                }
                (ConfigError::Param(p), Ok(c)) => {
                    assert!(["model.", "ga.", "train."]
                        .iter()
                        .any(|t| p.field.starts_with(t)));
                    assert_eq!(c.validate().as_ref(), Err(p));
                }
                (e, other) => panic!("{e:?}, but serde alone gives {other:?}"),
            }
            return;
        }
    };
    assert_eq!(unchecked.as_ref(), Ok(&config));
    assert_eq!(config.validate(), Ok(()));

    // `[reality]` is reality's to read and never written back
    let back = toml::to_string(&config).expect("a config serialises");
    let written = RunConfig {
        reality: None,
        ..config
    };
    assert_eq!(RunConfig::from_toml(&back), Ok(written), "{back}");

    let ga = config.ga;
    let parents: Vec<Pla> = (0..2)
        .map(|i| {
            let mut rng = ga::stream(1, 0, i, Purpose::Init);
            ga::random_individual(&mut rng, &ga, Pla::ROBOT_INPUTS, Pla::ROBOT_OUTPUTS)
                .expect("a validated GaParams draws a robot-sized individual")
        })
        .collect();
    let mut rng = ga::stream(1, 1, 0, Purpose::Breed);
    let w = &ga.mutation_weights;
    let (and_array, or_array) = (&Mutation::ALL[2..], &Mutation::ALL[..2]);
    for kinds in [&Mutation::ALL[..], and_array, or_array] {
        for _ in 0..4 {
            let kind = Mutation::choose(&mut rng, w, kinds);
            assert!(
                kinds.contains(&kind) && kind.weight(w) > 0.0,
                "{kind:?} of {w:?}"
            );
        }
    }
    let child = ga::offspring(&parents, &[0.5, 0.25], &mut rng, &ga);
    assert_eq!(child.rows(), ga.rows);
    assert!(Controller::from_pla(&child).is_ok());

    if let Ok(world) = World::builtin("convex", &config.model)
        && let Ok(task) = Task::new(world, config.model)
    {
        assert!(Evolution::new(task, ga, 1).is_ok());
    }
});
