//! Puts `memory.x` on the linker's search path and builds the image's C program: the
//! replay loop `crates/cdock-onboard/c/replay.c` and `c/firmware.c`, compiled by
//! `arm-none-eabi-gcc` (the `cc` crate) against the header `cdock_onboard.h` and the
//! `config.h` and `frames.h` that `cdock-firmware-host` writes, and links the static
//! library of `crates/cdock-onboard` built for the board. Three variables, all set by the
//! runner:
//!
//! - `CDOCK_FIRMWARE_PROGRAM`: the folder holding `config.h` (`cdock export onboard`'s
//!   `CDOCK_CONFIG`), `frames.h` (`CDOCK_FRAMES`, the recorded control instants) and
//!   `demands.h` (`CDOCK_LAYOUTS` and `CDOCK_DEMANDS`, the allocation sample);
//! - `CDOCK_ONBOARD_LIB`: the path of `libcdock_onboard.a` for the board;
//! - `CDOCK_FIRMWARE_CFLAGS`: the board's C flags (`-mcpu=...`, `-mfpu=...`).
//!
//! Without `CDOCK_FIRMWARE_PROGRAM` (`cargo check`, `cargo clippy`) nothing is compiled
//! or linked: the Rust code checks, but an image would not link.

use std::path::PathBuf;
use std::{env, fs};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let out = PathBuf::from(env::var("OUT_DIR")?);
    fs::copy("memory.x", out.join("memory.x"))?;
    println!("cargo:rustc-link-search={}", out.display());
    println!("cargo:rerun-if-changed=memory.x");
    for var in [
        "CDOCK_FIRMWARE_PROGRAM",
        "CDOCK_ONBOARD_LIB",
        "CDOCK_FIRMWARE_CFLAGS",
    ] {
        println!("cargo:rerun-if-env-changed={var}");
    }
    let Some(program) = env::var_os("CDOCK_FIRMWARE_PROGRAM").map(PathBuf::from) else {
        println!(
            "cargo:warning=no C program (CDOCK_FIRMWARE_PROGRAM is not set): enough for cargo check and clippy; an image is built by cargo run --release -p cdock-firmware-host"
        );
        return Ok(());
    };
    let lib = env::var_os("CDOCK_ONBOARD_LIB")
        .map(PathBuf::from)
        .ok_or("CDOCK_ONBOARD_LIB (the path of libcdock_onboard.a for the board) is not set")?;
    let onboard = PathBuf::from("../cdock-onboard");
    let sources = [onboard.join("c/replay.c"), PathBuf::from("c/firmware.c")];
    let headers = [
        onboard.join("c/replay.h"),
        onboard.join("include/cdock_onboard.h"),
        program.join("config.h"),
        program.join("frames.h"),
        program.join("demands.h"),
    ];
    for f in sources.iter().chain(&headers) {
        if !f.is_file() {
            return Err(format!("{}: no such file", f.display()).into());
        }
        println!("cargo:rerun-if-changed={}", f.display());
    }
    let mut build = cc::Build::new();
    build
        .files(&sources)
        .include(onboard.join("include"))
        .include(onboard.join("c"))
        .include(&program)
        .opt_level(2)
        .flag("-std=c11")
        .flag("-ffreestanding")
        .flag("-pedantic")
        .warnings(true)
        .extra_warnings(true)
        .warnings_into_errors(true);
    if let Ok(flags) = env::var("CDOCK_FIRMWARE_CFLAGS") {
        for f in flags.split_whitespace() {
            build.flag(f);
        }
    }
    build.try_compile("cdock_firmware_c")?;

    println!("cargo:rerun-if-changed={}", lib.display());
    let dir = lib.parent().ok_or("CDOCK_ONBOARD_LIB has no folder")?;
    if lib.file_name().and_then(|n| n.to_str()) != Some("libcdock_onboard.a") || !lib.is_file() {
        return Err(format!(
            "CDOCK_ONBOARD_LIB={}: not a libcdock_onboard.a",
            lib.display()
        )
        .into());
    }
    println!("cargo:rustc-link-search=native={}", dir.display());
    println!("cargo:rustc-link-lib=static=cdock_onboard");
    Ok(())
}
