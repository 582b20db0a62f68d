//! Math helpers shared by both executors, with their accuracy.
