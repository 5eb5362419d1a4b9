//! LAMMPS input decks written from a scene: the data deck (`read_data` of the built state,
//! [`deck`]) and the native deck (LAMMPS builds the bodies itself with `create_atoms`,
//! [`native_deck`]). What LAMMPS writes back is read by [`crate::io::dump`] and compared by
//! [`crate::compare`]; a LAMMPS data file given as a body is read by
//! [`crate::io::lammps_data`].

pub mod deck;
pub mod native_deck;
