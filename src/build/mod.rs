//! Building the initial state: lattice shapes, bonds, and velocity seeding.

mod lattice;
mod velocity;

pub use lattice::{Carving, Keep, Shape, Sites};
pub use velocity::seed_velocities;
