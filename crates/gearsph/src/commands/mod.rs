//! One module per subcommand that is not a simulation run.

pub mod gear_cmd;
