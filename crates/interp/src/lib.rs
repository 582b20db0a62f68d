//! vitrail-interp
