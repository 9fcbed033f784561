//! One module per subcommand: its clap arguments and its `run`.

pub mod bench;
pub mod demo;
pub mod identify;
pub mod modal;
pub mod placement;
pub mod run;
pub mod scenarios;
pub mod show;
pub mod simulate;
pub mod static_;
pub mod tune_tf;
