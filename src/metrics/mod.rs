//! Crack metrics measured on lattice damage fields (SPEC §3).
