//! One module per subcommand.

pub mod bench;
pub mod gear_cmd;
pub mod mesh_cmd;
pub mod reproduce;
pub mod reproduce_axes;
pub mod resume;
pub mod run_cmd;
