//! vitrail-gl
