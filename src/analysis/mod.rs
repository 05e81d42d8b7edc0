//! Analysis of hybrid periodic orbits: Poincaré maps and shooting.
