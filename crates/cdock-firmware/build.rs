//! Puts `memory.x` on the linker's search path and embeds the recorded inputs: the file
//! named by `CDOCK_FIRMWARE_INPUTS` (written by `cdock-firmware-host`), or none (the
//! image then reports that it has no inputs and exits with failure).

use std::path::PathBuf;
use std::{env, fs};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let out = PathBuf::from(env::var("OUT_DIR")?);
    fs::copy("memory.x", out.join("memory.x"))?;
    println!("cargo:rustc-link-search={}", out.display());
    println!("cargo:rerun-if-changed=memory.x");
    println!("cargo:rerun-if-env-changed=CDOCK_FIRMWARE_INPUTS");
    let inputs = out.join("inputs.bin");
    match env::var_os("CDOCK_FIRMWARE_INPUTS") {
        Some(path) => {
            let path = PathBuf::from(path);
            println!("cargo:rerun-if-changed={}", path.display());
            fs::copy(&path, &inputs)
                .map_err(|e| format!("CDOCK_FIRMWARE_INPUTS={}: {e}", path.display()))?;
        }
        None => fs::write(&inputs, [])?,
    }
    Ok(())
}
