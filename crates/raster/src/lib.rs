//! vitrail-raster
