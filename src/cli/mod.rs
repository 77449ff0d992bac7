//! Subcommands that need more than a few lines: they parse user input into the library's
//! types and turn the library's results into files and messages.

pub mod scene;
pub mod study;
