//! The tests of the `lie` command line, one binary (one link of the
//! dependency tree): every command's output and contract, and hostile input.

mod charts;
mod commands;
mod hostile;
mod vehicles;

/// Runs `lie` with `args`: its exit code, stdout and stderr.
fn lie(args: &[&str]) -> (i32, String, String) {
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_lie"))
        .args(args)
        .output()
        .expect("the lie binary runs");
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

/// The path of the example scene `name`.
fn scene(name: &str) -> String {
    format!("{}/../examples/scenes/{name}", env!("CARGO_MANIFEST_DIR"))
}
