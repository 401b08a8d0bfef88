//! spirv-val, SPIRV-Tools' validator: linked in, or the binary.

use std::process::Command;

use crate::target::VulkanEnv;
use crate::tool::khronos::{Tool, room};
use crate::tool::process::run_with_input;

/// `spirv-val --target-env ENV` on a module's bytes: `Ok(Err(output))` when it rejects the
/// module, `Err` when it cannot be run (or crashed, or timed out). Through the
/// [tool cache](crate::tool::cache) either way.
pub fn verdict(tool: &Tool, bytes: &[u8], env: VulkanEnv) -> std::io::Result<Result<(), String>> {
    let (ok, text) = match tool {
        Tool::Linked(_) => {
            let identity = tool.identity();
            let parts: [&[u8]; 4] = [b"spirv-val", &identity, env.name().as_bytes(), bytes];
            let answer = crate::tool::cache::through(&parts, || {
                let answer = luz_khronos::spirv_val(env.name(), bytes, room())
                    .map_err(std::io::Error::other)?;
                Ok(crate::tool::cache::Answer {
                    ok: answer.ok,
                    output: answer.log,
                    data: Vec::new(),
                })
            })?;
            (answer.ok, answer.output)
        }
        Tool::Binary(path) => {
            let mut command = Command::new(path);
            command.args(["--target-env", env.name(), "-"]);
            run_with_input(command, bytes)?
        }
    };
    Ok(if ok {
        Ok(())
    } else {
        Err(text.trim().to_string())
    })
}
