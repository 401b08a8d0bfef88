//! spirv-val, SPIRV-Tools' validator.

use std::path::Path;
use std::process::Command;

use crate::target::VulkanEnv;
use crate::tool::process::run_with_input;

/// `spirv-val --target-env ENV` on a module's bytes: `Ok(Err(output))` when
/// it rejects the module, `Err` when it cannot be run (or crashed, or timed out).
pub fn verdict(tool: &Path, bytes: &[u8], env: VulkanEnv) -> std::io::Result<Result<(), String>> {
    let mut command = Command::new(tool);
    command.args(["--target-env", env.name(), "-"]);
    let (ok, text) = run_with_input(command, bytes)?;
    Ok(if ok {
        Ok(())
    } else {
        Err(text.trim().to_string())
    })
}
