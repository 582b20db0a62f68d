//! The course listings (chapter 5) as library functions, so examples and tests share them.
