//! LAMMPS input decks (see the module below).
