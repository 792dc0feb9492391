//! `signrt-site`: build the browser player's static site, serve it, benchmark it (see
//! `signrt_web::cli`). A host tool: built for wasm32 it does nothing.

#[cfg(not(target_arch = "wasm32"))]
fn main() -> std::process::ExitCode {
    signrt_web::cli::main()
}

#[cfg(target_arch = "wasm32")]
fn main() {}
