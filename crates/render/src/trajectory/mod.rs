//! The robot's trajectory in a world: paper Figs. 6 (convex obstacles), 9 (concave), 10 (the
//! more complex unseen world) and 11 (the hand-coded controller).
//!
//! The picture shows the arena and its walls with x and y in metres, one polygon per obstacle
//! (`class="obstacle"`), the target with its reach radius, the start, the 64 new positions
//! numbered in the order the robot is moved to them (`class="restart"`, filled when a leg
//! started there), the legs of the episode, and how the episode ended: for a hit, the robot
//! where its disc first touches and a red cross at the contact point (`class="hit"`); for a
//! stuck robot, the last steps of the last leg drawn thick (`class="loop"`) so the loop shows.
//! A legend box beside the arena names the world, the controller (wrapped, never cut), the
//! reaches, steps, outcome, fitness and the legs drawn, and keys only what the picture shows.
//!
//! **Legs** are numbered 1..=64 as the figure labels them: leg n is the n-th leg driven,
//! leg 1 from the start and leg n from new position n − 1. [`TrajectoryFigure::legs`] chooses
//! which are drawn ([`LegSet`]); by default all.
//!
//! **Colour tells how a leg ended, a label tells which leg it is.** Each leg is coloured by its
//! outcome — blue for a leg that reached the target, red for the one that hit, orange for the
//! one that got stuck — and carries its number in a tag at its midpoint. With up to 64 legs no
//! set of hues stays apart (ten colours in turn made legs 1, 11, 21, … look alike), while an
//! outcome colour answers the question the figure is for (where did it fail?) at a glance, and
//! the number (with `--legs` to draw only some) lets any one leg be followed.
//!
//! **No robot outlines along the path.** Outlines every so many metres crowded the figure,
//! and their spacing changed from figure to figure with the episode's length; the robot's
//! size shows at the start, at the end and in the reach radius, so they are left out.
//!
//! The world maps to pixels by a [`Frame`]: metres scaled to fit [`ARENA_PX`], y up in the
//! world and down on the canvas.
//!
//! One concept a file: the figure and its drawing (`figure`), the world-to-pixels [`Frame`]
//! (`frame`), and the episode's legs, which are drawn and where a hit touched (`legs`).

mod figure;
mod frame;
mod legs;

pub(crate) use figure::nice_step;
pub use figure::{ARENA_PX, HIT, REACHED, STUCK, TrajectoryFigure};
pub use frame::Frame;
pub use legs::{Leg, LegSet, contact, legs};
