//! `signrt bench`: a stub so the binary builds; the real subcommand is another engineer's.

#[derive(clap::Args, Debug)]
pub struct BenchArgs {
    pub text: Option<String>,
}

pub fn run(args: BenchArgs, dict: &[u8]) -> Result<(), String> {
    let _ = (args, dict);
    Err("bench: not built yet".into())
}
