//! The physics: the two force terms, the failure rule and the material parameters.

mod bond;
mod breaking;
mod contact;
mod params;

pub use bond::Bond;
pub use breaking::{bond_rsq, BondPair, BreakRule, Breaking, Nominations};
pub use contact::Contact;
pub use params::Material;
