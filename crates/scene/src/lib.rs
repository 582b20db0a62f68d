//! vitrail-scene
